// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Placing interface points (section 3.2): cuts on edges where the indicator
// functions of the two end labels are equal, triples on faces where those of
// the three labels are equal, quadruples in tetrahedra for four labels.
//
// Cuts use the domain as an oracle: a bracketed root search (Illinois
// regula falsi) of f_a - f_b along the edge. Triples and quadruples solve the
// linear system of the indicator values at the simplex vertices, as in the
// paper, and are projected back into the simplex by clamping negative
// barycentric coordinates; a point pushed onto the boundary of its simplex
// is then violating and snaps in the phases of section 3.8.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_INTERFACE_POINTS_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_INTERFACE_POINTS_H

#include <CGAL/Lattice_cleaving_3/internal/geometry.h>

#include <array>
#include <cmath>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

template <class Domain>
class Interface_oracle {
 public:
  using Point_3 = typename Domain::Point_3;

  explicit Interface_oracle(const Domain& d) : domain_(d) {}

  static Point_3 to_point(const Vec3& p) { return Point_3(p[0], p[1], p[2]); }

  double difference(const Vec3& p, int a, int b) const {
    const int m[2] = {a, b};
    double v[2];
    domain_.indicators(to_point(p), m, 2, v);
    return v[0] - v[1];
  }

  /// Parameter s in [0,1] of the point p0 + s (p1 - p0) where material a (the
  /// label at p0) and b (at p1) have equal indicators. When the end values do
  /// not bracket a root (after warping, an end may have moved past the
  /// interface) the cut falls off the edge on that side: 0 or 1.
  double cut_parameter(const Vec3& p0, const Vec3& p1, int a, int b) const {
    const Vec3 d = p1 - p0;
    auto g = [&](double s) { return difference(p0 + s * d, a, b); };
    double lo = 0, hi = 1;
    double glo = g(0);
    if (!(glo > 0)) return 0;
    double ghi = g(1);
    if (!(ghi < 0)) return 1;
    int side = 0;
    double s = 0.5;
    for (int it = 0; it < 40; ++it) {
      s = (lo * ghi - hi * glo) / (ghi - glo);
      if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
      const double gs = g(s);
      if (gs == 0 || hi - lo < 1e-7) return s;
      if (gs > 0) {
        lo = s;
        glo = gs;
        if (side == 1) ghi *= 0.5;
        side = 1;
      } else {
        hi = s;
        ghi = gs;
        if (side == -1) glo *= 0.5;
        side = -1;
      }
      if (hi - lo < 1e-7) break;
    }
    return s;
  }

  /// Barycentric coordinates of the point of the simplex (N = 3: triangle,
  /// N = 4: tetrahedron) where the indicators of the N vertex labels are
  /// equal, from the linear interpolation of the vertex values. Returns
  /// false when the system is singular.
  template <int N>
  bool junction(const std::array<Vec3, N>& p, const std::array<int, N>& labels,
                std::array<double, N>& bary) const {
    double f[N][N];  // f[i][j]: indicator of labels[j] at vertex i
    for (int i = 0; i < N; ++i) domain_.indicators(to_point(p[std::size_t(i)]), labels.data(), N, f[i]);
    // Rows: (f_0 - f_j)(vertex i) for j = 1..N-1, then the partition of unity.
    double m[N][N + 1];
    for (int j = 1; j < N; ++j) {
      for (int i = 0; i < N; ++i) m[j - 1][i] = f[i][0] - f[i][j];
      m[j - 1][N] = 0;
    }
    for (int i = 0; i < N; ++i) m[N - 1][i] = 1;
    m[N - 1][N] = 1;
    // Gaussian elimination with partial pivoting.
    for (int c = 0; c < N; ++c) {
      int piv = c;
      for (int r = c + 1; r < N; ++r)
        if (std::abs(m[r][c]) > std::abs(m[piv][c])) piv = r;
      if (!(std::abs(m[piv][c]) > 1e-300)) return false;
      if (piv != c)
        for (int k = 0; k <= N; ++k) std::swap(m[c][k], m[piv][k]);
      for (int r = 0; r < N; ++r) {
        if (r == c) continue;
        const double q = m[r][c] / m[c][c];
        for (int k = c; k <= N; ++k) m[r][k] -= q * m[c][k];
      }
    }
    for (int i = 0; i < N; ++i) {
      bary[std::size_t(i)] = m[i][N] / m[i][i];
      if (!std::isfinite(bary[std::size_t(i)])) return false;
    }
    return true;
  }

 private:
  const Domain& domain_;
};

/// Projects barycentric coordinates back into the simplex: negative
/// coordinates are clamped and the rest renormalised.
template <std::size_t N>
void clamp_barycentric(std::array<double, N>& b) {
  double sum = 0;
  for (double& x : b) {
    if (!(x > 0)) x = 0;
    sum += x;
  }
  if (!(sum > 0)) {
    for (double& x : b) x = 1.0 / double(N);
    return;
  }
  for (double& x : b) x /= sum;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_INTERFACE_POINTS_H
