// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// What make_cleaved_mesh_3 did: sizes, counts of each operation, timings.

#ifndef CGAL_LATTICE_CLEAVING_3_CLEAVING_STATISTICS_H
#define CGAL_LATTICE_CLEAVING_3_CLEAVING_STATISTICS_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <ostream>

namespace CGAL {
namespace Lattice_cleaving_3 {

struct Cleaving_statistics {
  std::array<std::uint64_t, 3> lattice_cells{};  // cells per axis
  std::array<double, 3> lattice_spacing{};       // actual cell size per axis
  std::uint64_t lattice_vertices = 0;
  std::uint64_t lattice_tetrahedra = 0;
  std::uint64_t cut_tetrahedra = 0;  // lattice tets with more than one label
  std::uint64_t cuts = 0, triples = 0, quadruples = 0;
  std::uint64_t warps = 0;            // lattice vertices moved (each at most once)
  std::uint64_t shortened_warps = 0;  // warps the guard shortened
  std::uint64_t refused_warps = 0;    // warps the guard refused (snap without moving)
  std::uint64_t vertex_snaps = 0, edge_snaps = 0, face_snaps = 0;
  std::uint64_t face_fallbacks = 0;         // faces whose preferred triple gave a bad fan
  std::uint64_t quad_fallbacks = 0;         // tets whose preferred quadruple gave a bad cone
  std::uint64_t steiner_points = 0;         // tet-local points added when no existing one worked
  std::uint64_t unresolved_tetrahedra = 0;  // lattice tets output with a non-positive tet (should be 0)
  std::size_t band_bytes = 0;               // peak bytes of the explicit band
  unsigned octree_levels = 0;               // coarsest octree level used (0: uniform)
  std::uint64_t fine_cells = 0;             // octree leaves at the finest level (adaptive meshes)
  // Tetrahedron budget (adaptive meshes, criteria max_tetrahedra): the
  // smallest interface cell, the predicted output size at it (0: no budget)
  // and the octree builds the search took.
  double interface_floor = 0;
  std::uint64_t predicted_tetrahedra = 0;
  unsigned budget_predictions = 0;
  // Background mesh per octree level (index = level; uniform: all at 0).
  std::array<std::uint64_t, 16> background_tetrahedra_per_level{};
  std::array<std::uint64_t, 16> background_leaves_per_level{};
  double seconds_labels = 0, seconds_band = 0, seconds_interfaces = 0, seconds_snap_warp = 0,
         seconds_grading = 0, seconds_stencil = 0, seconds_total = 0;
  double seconds_sizing = 0;  // the sizing field from the data (adaptive meshes of voxel domains)
  double seconds_budget = 0;  // the budget search (part of seconds_grading)
  // The quality pass at the end (the default sliver pass of graded meshes,
  // or the one asked for with improve_quality): the vertices it moved, the
  // dihedral angle range before it (degrees; both 0 without a pass) and its
  // time (part of seconds_total).
  std::uint64_t quality_pass_vertices_moved = 0;
  double dihedral_min_before_quality_pass = 0, dihedral_max_before_quality_pass = 0;
  double seconds_quality_pass = 0;

  friend std::ostream& operator<<(std::ostream& os, const Cleaving_statistics& s) {
    os << "lattice " << s.lattice_cells[0] << "x" << s.lattice_cells[1] << "x" << s.lattice_cells[2]
       << " cells, " << s.lattice_vertices << " vertices, " << s.cut_tetrahedra << " cut tets; " << s.cuts
       << " cuts, " << s.triples << " triples, " << s.quadruples << " quadruples; " << s.warps << " warps ("
       << s.shortened_warps << " shortened, " << s.refused_warps << " refused); snaps v/e/f "
       << s.vertex_snaps << "/" << s.edge_snaps << "/" << s.face_snaps << "; fallbacks face/quad/steiner "
       << s.face_fallbacks << "/" << s.quad_fallbacks << "/" << s.steiner_points << "; unresolved "
       << s.unresolved_tetrahedra;
    return os;
  }
};

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_CLEAVING_STATISTICS_H
