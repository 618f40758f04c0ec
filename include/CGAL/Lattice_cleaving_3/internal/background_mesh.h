// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// What the cleaving stages need from a background mesh (the concept
// BackgroundMesh_3, doc/concepts/BackgroundMesh_3.md), and the vocabulary
// its models share: vertex and tetrahedron ids, edge classes and their
// violation thresholds. Models: BCC_lattice_3 (uniform, implicit) and
// Octree_lattice_3 (adaptive, explicit).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_BACKGROUND_MESH_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_BACKGROUND_MESH_H

#include <CGAL/Lattice_cleaving_3/internal/geometry.h>

#include <array>
#include <cstdint>
#include <cstdlib>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

using Vertex_id = std::uint64_t;
using Tet_id = std::uint64_t;

/// Direction class of a background edge, from the number of coordinates in
/// which its ends differ: axis-parallel, face diagonal, body diagonal. The
/// BCC edges are axis edges (primal-primal, dual-dual: "long") and body
/// diagonals (primal-dual: "short"); box clipping adds face diagonals
/// (primal to boundary-face centre) and the octree's transition
/// tetrahedra add more of them (doc/algorithm.md, section 5).
enum class Edge_class : std::uint8_t { AXIS = 0, FACE_DIAGONAL = 1, BODY_DIAGONAL = 2 };

/// Class of the edge between two points given in integer (half-cell)
/// coordinates.
inline Edge_class edge_class_of(const std::array<std::int64_t, 3>& a, const std::array<std::int64_t, 3>& b) {
  int differ = 0;
  for (int i = 0; i < 3; ++i) differ += a[std::size_t(i)] != b[std::size_t(i)];
  return differ <= 1 ? Edge_class::AXIS : differ == 2 ? Edge_class::FACE_DIAGONAL : Edge_class::BODY_DIAGONAL;
}

/// Violation threshold (fraction alpha of the edge length, section 3.4) of
/// each edge class. The paper's two values: alpha_long on the axis edges,
/// alpha_short on the diagonals (both kinds; doc/algorithm.md argues why).
struct Violation_alphas {
  double axis, face_diagonal, body_diagonal;
  Violation_alphas(double alpha_short, double alpha_long)
      : axis(alpha_long), face_diagonal(alpha_short), body_diagonal(alpha_short) {}
  double of(Edge_class c) const {
    return c == Edge_class::AXIS ? axis : c == Edge_class::FACE_DIAGONAL ? face_diagonal : body_diagonal;
  }
};

/// No local face of a tetrahedron lies on the box.
constexpr int no_box_face = -1;

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_BACKGROUND_MESH_H
