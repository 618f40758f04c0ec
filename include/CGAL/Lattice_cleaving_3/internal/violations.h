// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The violation regions of section 3.4, written in barycentric coordinates.
//
// Every region is an intersection of half-spaces through an "alpha point"
// (the point at fraction alpha of an edge) and the vertices of the opposite
// simplex. With r = alpha / (1 - alpha) for the edge (i, k), the half-space
// of points closer to vertex i than the plane through the alpha point near i
// on edge (i, k) is b_k < r_ik b_i. So, for a point with barycentric
// coordinates b on its simplex:
//   - it violates vertex i   iff b_k < r_ik b_i for every other vertex k;
//   - it violates edge (i,j) iff b_k < r_ik b_i and b_k < r_jk b_j for every
//     vertex k off the edge;
//   - it violates the face opposite l iff b_l < r_il b_i for every i != l.
// For a cut (b = (1-s, s)) the vertex rule is s < alpha, the paper's rule.
// Because alpha < 1/2 each point violates at most one vertex, one edge and
// one face. A point pushed outside its simplex (a negative coordinate)
// violates the corresponding feature, which is what re-projection needs.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_VIOLATIONS_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_VIOLATIONS_H

#include <array>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

inline double alpha_ratio(double alpha) { return alpha / (1 - alpha); }

/// r[i][k] = alpha_ik / (1 - alpha_ik) for the simplex's edges.
template <int N>
using Ratio_matrix = std::array<std::array<double, N>, N>;

template <int N>
int violated_vertex(const std::array<double, N>& b, const Ratio_matrix<N>& r) {
  for (int i = 0; i < N; ++i) {
    if (!(b[std::size_t(i)] > 0)) continue;
    bool all = true;
    for (int k = 0; k < N && all; ++k)
      if (k != i && !(b[std::size_t(k)] < r[std::size_t(i)][std::size_t(k)] * b[std::size_t(i)])) all = false;
    if (all) return i;
  }
  return -1;
}

template <int N>
bool violates_edge(const std::array<double, N>& b, const Ratio_matrix<N>& r, int i, int j) {
  if (!(b[std::size_t(i)] > 0 && b[std::size_t(j)] > 0)) return false;
  for (int k = 0; k < N; ++k) {
    if (k == i || k == j) continue;
    const std::size_t K = std::size_t(k);
    if (!(b[K] < r[std::size_t(i)][K] * b[std::size_t(i)] && b[K] < r[std::size_t(j)][K] * b[std::size_t(j)]))
      return false;
  }
  return true;
}

/// Quadruple point in a tetrahedron: index l of the violated face (the face
/// opposite vertex l), or -1.
inline int violated_face(const std::array<double, 4>& b, const Ratio_matrix<4>& r) {
  for (int l = 0; l < 4; ++l) {
    bool all = true;
    for (int i = 0; i < 4 && all; ++i) {
      if (i == l) continue;
      if (!(b[std::size_t(i)] > 0 &&
            b[std::size_t(l)] < r[std::size_t(i)][std::size_t(l)] * b[std::size_t(i)]))
        all = false;
    }
    if (all) return l;
  }
  return -1;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_VIOLATIONS_H
