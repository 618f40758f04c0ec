// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Element quality measures: dihedral angles of tetrahedra and a
// one-degree histogram of them.

#ifndef CGAL_LATTICE_CLEAVING_3_QUALITY_H
#define CGAL_LATTICE_CLEAVING_3_QUALITY_H

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// A point as three doubles; the quality code works on these so that any
/// kernel's points can be measured after one `CGAL::to_double` per coordinate.
using Double_point_3 = std::array<double, 3>;

/// The edges of a tetrahedron `(p0, p1, p2, p3)` in the order used by
/// `dihedral_angles()`: edge `e` joins vertices `tetrahedron_edges[e][0]` and
/// `tetrahedron_edges[e][1]`; the other two vertices are the opposite pair.
constexpr std::array<std::array<int, 4>, 6> tetrahedron_edges = {{
    {0, 1, 2, 3},
    {0, 2, 1, 3},
    {0, 3, 1, 2},
    {1, 2, 0, 3},
    {1, 3, 0, 2},
    {2, 3, 0, 1},
}};

namespace internal {

inline Double_point_3 sub(const Double_point_3& a, const Double_point_3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Double_point_3 cross(const Double_point_3& a, const Double_point_3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Double_point_3& a, const Double_point_3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class Point>
Double_point_3 to_double_point(const Point& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

}  // namespace internal

/// Interior dihedral angle, in degrees, at the edge `(pi, pj)` of the
/// tetrahedron whose other two vertices are `pk` and `pl`.
///
/// This is the formula every tool in our benchmarks uses (see
/// doc/mesh_checker.md): with `e = pj - pi`, `nk = e x (pk - pi)` and
/// `nl = e x (pl - pi)`, the angle is `atan2(|nk x nl|, nk . nl)`. The
/// `atan2` form stays accurate near 0 and 180 degrees where `acos` of a
/// normalised dot product loses all its digits. A degenerate tetrahedron gives
/// 0 or 180 (or 0 when a normal vanishes), never NaN.
inline double dihedral_angle(const Double_point_3& pi, const Double_point_3& pj, const Double_point_3& pk,
                             const Double_point_3& pl) {
  using namespace internal;
  const Double_point_3 e = sub(pj, pi);
  const Double_point_3 nk = cross(e, sub(pk, pi));
  const Double_point_3 nl = cross(e, sub(pl, pi));
  const Double_point_3 c = cross(nk, nl);
  const double s = std::sqrt(dot(c, c));
  constexpr double to_degrees = 180.0 / 3.14159265358979323846;
  return std::atan2(s, dot(nk, nl)) * to_degrees;
}

/// The six dihedral angles (degrees) of the tetrahedron `(p0, p1, p2, p3)`,
/// in the edge order of `tetrahedron_edges`. Independent of the orientation.
inline std::array<double, 6> dihedral_angles(const Double_point_3& p0, const Double_point_3& p1,
                                             const Double_point_3& p2, const Double_point_3& p3) {
  const std::array<const Double_point_3*, 4> p = {&p0, &p1, &p2, &p3};
  std::array<double, 6> angles{};
  for (std::size_t e = 0; e < 6; ++e) {
    const auto& v = tetrahedron_edges[e];
    angles[e] = dihedral_angle(*p[v[0]], *p[v[1]], *p[v[2]], *p[v[3]]);
  }
  return angles;
}

/// Overload for kernel points (`K::Point_3` of any CGAL kernel).
template <class Point_3>
std::array<double, 6> dihedral_angles(const Point_3& p0, const Point_3& p1, const Point_3& p2,
                                      const Point_3& p3) {
  using internal::to_double_point;
  return dihedral_angles(to_double_point(p0), to_double_point(p1), to_double_point(p2), to_double_point(p3));
}

/// Smallest and largest dihedral angle of a tetrahedron, in degrees.
struct Dihedral_angle_range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
};

template <class Point_3>
Dihedral_angle_range min_max_dihedral_angles(const Point_3& p0, const Point_3& p1, const Point_3& p2,
                                             const Point_3& p3) {
  const std::array<double, 6> a = dihedral_angles(p0, p1, p2, p3);
  const auto mm = std::minmax_element(a.begin(), a.end());
  return {*mm.first, *mm.second};
}

/// Histogram of dihedral angles with 180 bins of one degree: bin `b` counts
/// angles in `[b, b+1)`; 180 exactly goes into the last bin. NaN is ignored
/// (it cannot come out of `dihedral_angle()`).
class Dihedral_angle_histogram {
 public:
  static constexpr std::size_t number_of_bins = 180;

  void add(double degrees) {
    if (!(degrees == degrees)) return;
    const double clamped = std::min(std::max(degrees, 0.0), 179.5);
    ++bins_[static_cast<std::size_t>(clamped)];
  }

  void add(const Dihedral_angle_histogram& other) {
    for (std::size_t b = 0; b < number_of_bins; ++b) bins_[b] += other.bins_[b];
  }

  std::uint64_t operator[](std::size_t bin) const { return bins_[bin]; }
  const std::array<std::uint64_t, number_of_bins>& bins() const { return bins_; }

  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (std::uint64_t c : bins_) t += c;
    return t;
  }

 private:
  std::array<std::uint64_t, number_of_bins> bins_{};
};

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_QUALITY_H
