// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The geometry every stage shares: 3D vectors of doubles, the exact
// orientation predicates (Exact_predicates_inexact_constructions_kernel
// filters: exact signs on double inputs) and the angle measures used to rank
// tetrahedra and triangles. One header, so that all stages decide
// orientation the same way.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_GEOMETRY_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_GEOMETRY_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

using Vec3 = std::array<double, 3>;

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double vdot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 vcross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double squared_length(const Vec3& a) { return vdot(a, a); }

using Exact_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

inline Exact_kernel::Point_3 exact_point(const Vec3& p) { return Exact_kernel::Point_3(p[0], p[1], p[2]); }

/// Exact sign of the orientation of (a, b, c, d).
inline CGAL::Orientation orientation_3(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return CGAL::orientation(exact_point(a), exact_point(b), exact_point(c), exact_point(d));
}

/// Exact 2D orientation of three points projected along axis `drop`.
inline CGAL::Orientation orientation_2(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  const int u = (drop + 1) % 3, w = (drop + 2) % 3;
  using P2 = Exact_kernel::Point_2;
  return CGAL::orientation(P2(a[std::size_t(u)], a[std::size_t(w)]), P2(b[std::size_t(u)], b[std::size_t(w)]),
                           P2(c[std::size_t(u)], c[std::size_t(w)]));
}

/// Smallest sin^2 of the six dihedral angles of a tetrahedron:
/// min(theta, 180 - theta) is monotone in |sin theta|, so this ranks
/// tetrahedra by their worst dihedral angle without atan2 or sqrt.
inline double min_sin2_dihedral(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  const Vec3* p[4] = {&p0, &p1, &p2, &p3};
  static const int edges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                  {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  double worst = 1;
  for (const auto& e : edges) {
    const Vec3 d = *p[e[1]] - *p[e[0]];
    const Vec3 nk = vcross(d, *p[e[2]] - *p[e[0]]), nl = vcross(d, *p[e[3]] - *p[e[0]]);
    const double den = squared_length(nk) * squared_length(nl);
    const double s2 = den > 0 ? squared_length(vcross(nk, nl)) / den : 0.0;
    worst = std::min(worst, s2);
  }
  return worst;
}

/// Smallest sin^2 of the three angles of a triangle (0 when degenerate).
inline double min_sin2_angle(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3* p[3] = {&p0, &p1, &p2};
  double worst = 1;
  for (int k = 0; k < 3; ++k) {
    const Vec3 a = *p[(k + 1) % 3] - *p[k], b = *p[(k + 2) % 3] - *p[k];
    const double den = squared_length(a) * squared_length(b);
    worst = std::min(worst, den > 0 ? squared_length(vcross(a, b)) / den : 0.0);
  }
  return worst;
}

inline double sin2_of_degrees(double deg) {
  const double s = std::sin(deg * 3.14159265358979323846 / 180);
  return s * s;
}

inline double degrees_of_sin2(double s2) {
  return std::asin(std::sqrt(std::min(1.0, std::max(0.0, s2)))) * 180 / 3.14159265358979323846;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_GEOMETRY_H
