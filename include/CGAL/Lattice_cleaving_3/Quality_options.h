// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The options and statistics of the quality pass after cleaving
// (CGAL::Lattice_cleaving_3::improve_quality, <CGAL/Lattice_cleaving_3/improve_quality.h>,
// doc/quality.md). One definition, used by the pass and by its engine
// (internal/quality_smoothing.h).

#ifndef CGAL_LATTICE_CLEAVING_3_QUALITY_OPTIONS_H
#define CGAL_LATTICE_CLEAVING_3_QUALITY_OPTIONS_H

#include <CGAL/Bbox_3.h>

#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// What `improve_quality()` did.
struct Quality_statistics {
  double dihedral_min_before = 0;  ///< degrees, over all tetrahedra
  double dihedral_max_before = 0;
  double dihedral_min_after = 0;
  double dihedral_max_after = 0;
  /// Tetrahedra with an angle outside [min_dihedral_target, max_dihedral_target].
  std::size_t bad_tetrahedra_before = 0;
  std::size_t bad_tetrahedra_after = 0;
  std::size_t passes = 0;           ///< sweeps over the vertices of the bad tetrahedra
  std::size_t visits = 0;           ///< vertex visits over all passes
  std::size_t fixed_visits = 0;     ///< visits of vertices that may not move (corners, triple lines, ...)
  bool work_limit_reached = false;  ///< stopped by max_visits_per_tetrahedron
  std::size_t moves = 0;            ///< accepted vertex moves
  std::size_t vertices_moved = 0;   ///< distinct vertices moved
  std::size_t flips = 0;            ///< accepted 2-3 and 3-2 flips inside one material
  /// Largest |volume after - volume before| / volume before over the materials.
  double max_relative_volume_change = 0;
  /// Largest volume swept by interface moves / volume, over the materials
  /// (the budget that bounds the volume change and the Dice change).
  double max_relative_swept_volume = 0;
  /// Per material: the volume its interface moves may sweep, the larger of
  /// max_relative_volume_change times its volume and the floor
  /// (Quality_options::volume_budget_floor).
  std::map<int, double> volume_budget;
  std::map<int, double> volume_before;  ///< per material
  std::map<int, double> volume_after;
  double seconds = 0;
};

/// Options of `improve_quality()`.
struct Quality_options {
  /// Tetrahedra with a dihedral angle below this (degrees) are improved.
  double min_dihedral_target = 30.0;
  /// Tetrahedra with a dihedral angle above this (degrees) are improved.
  double max_dihedral_target = 130.0;
  /// Sweeps over the vertices of the bad tetrahedra (stops earlier when a
  /// sweep moves nothing).
  unsigned max_passes = 8;
  /// Per material: the volume swept by the interface vertices may be at most
  /// this fraction of the material's volume. Bounds the change of every
  /// material volume (relative) and of every Dice coefficient (about 1.5x).
  /// 0 keeps every interface vertex in place. The default, 0.3%, keeps
  /// both within issue 11's targets (0.5% and a Dice change of 0.005).
  double max_relative_volume_change = 3e-3;
  /// A floor of every material's volume budget, in cubes of the mean edge
  /// length of the material's interface triangles: the budget is the larger
  /// of max_relative_volume_change times the volume and this many local
  /// cells (doc/quality.md: a material of few cells otherwise gets a budget
  /// far below one cell). 0: no floor; no effect when
  /// max_relative_volume_change is 0.
  double volume_budget_floor = 0;
  /// Let the vertices of two-material interfaces slide on their interface.
  bool move_interface_vertices = true;
  /// Let the vertices on the box faces and edges slide on them.
  bool move_box_vertices = true;
  /// Let the vertices of more than one material also move off their
  /// interface: interface and curve vertices leave their surface / curve,
  /// and the vertices that cannot slide (triple lines that are not one
  /// simple curve, quadruple points, non-manifold interfaces, interfaces on
  /// a box edge) move too, in 3D (in their box plane, along their box edge;
  /// box corners stay). Their interface triangles' sweep is charged to the
  /// volume budget as for sliding moves, so the same bounds hold; what
  /// changes is that triple lines and corners of the interfaces may shift
  /// within that budget. Off by default (sliver_pass_options(): on).
  bool move_feature_vertices = false;
  /// Choose among a vertex's candidate moves the one with the largest gain
  /// of the worst angle (counted up to the target) per share of the
  /// remaining volume budget it spends, instead of the largest worst angle:
  /// a small budget is not spent on a large step that gains little. Off by
  /// default (sliver_pass_options(): on).
  bool budget_aware_moves = false;
  /// After smoothing, try 2-3 and 3-2 flips on the bad tetrahedra whose
  /// tetrahedra involved all have one material (then smooth again). Flips
  /// change the tetrahedra (not the materials' regions, not the interface
  /// and boundary triangles); false keeps the connectivity as it is.
  bool flips = true;
  /// Work cap: at most this many vertex visits per tetrahedron of the mesh
  /// (at least 1000 visits); 0: no cap. A visit costs about 100 us, as
  /// much as the adaptive mesher spends on 10-30 tetrahedra, so the default
  /// keeps the pass near or below the meshing time at the default criteria.
  /// The worst tetrahedra come first (targets [15, 165] before tighter
  /// ones), so a capped run has done the most useful work.
  double max_visits_per_tetrahedron = 0.03;
  /// The domain box; default: the bounding box of the mesh points (exact
  /// coordinates: our meshes put boundary vertices exactly on the box).
  std::optional<CGAL::Bbox_3> box;
  /// Filled when not null (also when called through the named parameter).
  Quality_statistics* statistics = nullptr;
};

/// The sliver pass that make_cleaved_mesh_3 runs by default at the end of a
/// graded mesh (doc/quality.md), as Mesh_3 exudes slivers by default. The
/// transition tetrahedra of the octree lie outside the paper's angle
/// argument, and a few of them come out below 4 degrees. The pass works on
/// the tetrahedra with an angle below 8 or above 168 degrees only, so it
/// visits a few dozen vertices; it moves vertices and never flips (the
/// tetrahedra and the vertex count stay). Interface vertices may sweep at
/// most 0.1% of each material's volume, or 0.05 cubed mean interface edges
/// of the material when that is more (a material of few cells); within that
/// budget every vertex of several materials may move (triple lines and
/// quadruple points too), and the budget goes to the moves that gain the
/// most angle for it. make_cleaved_mesh_3 runs it once more with ten times
/// the budget when it leaves a tetrahedron outside [4, 172] degrees.
inline Quality_options sliver_pass_options() {
  Quality_options o;
  o.min_dihedral_target = 8.0;
  o.max_dihedral_target = 168.0;
  o.max_relative_volume_change = 1e-3;
  o.flips = false;
  o.move_feature_vertices = true;
  o.budget_aware_moves = true;
  o.volume_budget_floor = 0.05;
  return o;
}

/// Throws std::invalid_argument when `options` cannot be used.
inline void check_quality_options(const Quality_options& options) {
  const double lo = options.min_dihedral_target, hi = options.max_dihedral_target;
  if (!(lo > 0 && lo < 90) || !(hi > 90 && hi < 180))
    throw std::invalid_argument(
        "improve_quality: min_dihedral_target must be in (0, 90) and max_dihedral_target in (90, 180)");
  if (!(options.max_visits_per_tetrahedron >= 0))
    throw std::invalid_argument("improve_quality: max_visits_per_tetrahedron must be >= 0");
  if (!(options.max_relative_volume_change >= 0) || !(options.max_relative_volume_change < 1))
    throw std::invalid_argument("improve_quality: max_relative_volume_change must be in [0, 1)");
  if (!(options.volume_budget_floor >= 0) || !std::isfinite(options.volume_budget_floor))
    throw std::invalid_argument("improve_quality: volume_budget_floor must be finite and >= 0");
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_QUALITY_OPTIONS_H
