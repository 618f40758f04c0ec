// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Lattice_cleaving_3::improve_quality(mesh, options): an optional
// quality pass after cleaving that raises the worst dihedral angles and keeps
// the interfaces (doc/quality.md).
//
//   CGAL::Cleaved_mesh_3<K> mesh = CGAL::make_cleaved_mesh_3(domain, criteria);
//   const auto stats = CGAL::Lattice_cleaving_3::improve_quality(mesh);
//
// What it guarantees:
//  - the interface/boundary triangles (indices and materials) are unchanged;
//    vertex smoothing moves coordinates only; the optional flips (on by
//    default, Quality_options::flips) replace tetrahedra inside one material
//    only, so every material keeps its region exactly;
//  - every tetrahedron around a moved vertex is positively oriented by the
//    exact predicate CGAL::orientation (EPICK) after the move;
//  - the smallest dihedral angle of the mesh does not decrease and the
//    largest does not increase;
//  - vertices inside one material move freely, vertices on the box slide in
//    their box face (along their box edge), box corners stay; vertices of a
//    two-material interface slide on the interface (onto its current
//    triangles), triple lines and quadruple points stay;
//  - the volume swept by interface moves is at most
//    max_relative_volume_change times the volume of each material, which
//    bounds both the change of every material volume and the change of the
//    region of every material (its Dice against anything);
//  - deterministic: the same mesh and options give the same bytes.

#ifndef CGAL_LATTICE_CLEAVING_3_IMPROVE_QUALITY_H
#define CGAL_LATTICE_CLEAVING_3_IMPROVE_QUALITY_H

#include <CGAL/Bbox_3.h>
#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/internal/quality_smoothing.h>
#include <CGAL/Lattice_cleaving_3/parameters.h>
#include <CGAL/number_utils.h>

#include <boost/parameter/compose.hpp>

#include <chrono>
#include <cstddef>
#include <limits>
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
  /// 0 keeps every interface vertex in place.
  double max_relative_volume_change = 1e-3;
  /// Let the vertices of two-material interfaces slide on their interface.
  bool move_interface_vertices = true;
  /// Let the vertices on the box faces and edges slide on them.
  bool move_box_vertices = true;
  /// After smoothing, try 2-3 and 3-2 flips on the bad tetrahedra whose
  /// tetrahedra involved all have one material (then smooth again). Flips
  /// change the tetrahedra (not the materials' regions, not the interface
  /// and boundary triangles); false keeps the connectivity as it is.
  bool flips = true;
  /// Work cap: at most this many vertex visits per tetrahedron of the mesh
  /// (at least 1000 visits); 0: no cap. A visit costs about as much as
  /// cleaving 5-10 tetrahedra, so the default keeps the pass near or below
  /// the meshing time on coarse meshes with many bad tetrahedra. The worst
  /// tetrahedra come first, so a capped run has done the most useful work.
  double max_visits_per_tetrahedron = 0.125;
  /// The domain box; default: the bounding box of the mesh points (exact
  /// coordinates: our meshes put boundary vertices exactly on the box).
  std::optional<CGAL::Bbox_3> box;
  /// Filled when not null (also when called through the named parameter).
  Quality_statistics* statistics = nullptr;
};

/// Raises the worst dihedral angles of `mesh` by constrained vertex
/// smoothing (doc/quality.md); keeps connectivity, labels and interface
/// triangles. Throws std::invalid_argument for unusable options.
template <class K>
Quality_statistics improve_quality(Cleaved_mesh_3<K>& mesh, const Quality_options& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  const double lo = options.min_dihedral_target, hi = options.max_dihedral_target;
  if (!(lo > 0 && lo < 90) || !(hi > 90 && hi < 180))
    throw std::invalid_argument(
        "improve_quality: min_dihedral_target must be in (0, 90) and max_dihedral_target in (90, 180)");
  if (!(options.max_visits_per_tetrahedron >= 0))
    throw std::invalid_argument("improve_quality: max_visits_per_tetrahedron must be >= 0");
  if (!(options.max_relative_volume_change >= 0) || !(options.max_relative_volume_change < 1))
    throw std::invalid_argument("improve_quality: max_relative_volume_change must be in [0, 1)");
  if (mesh.materials.size() != mesh.tetrahedra.size())
    throw std::invalid_argument("improve_quality: one material per tetrahedron is needed");
  for (const auto& t : mesh.tetrahedra)
    for (auto v : t)
      if (v >= mesh.points.size()) throw std::invalid_argument("improve_quality: vertex index out of range");

  internal::Smoothing_settings s;
  s.min_target = lo;
  s.max_target = hi;
  s.max_passes = options.max_passes;
  s.max_relative_volume_change = options.max_relative_volume_change;
  s.move_interface_vertices = options.move_interface_vertices;
  s.move_box_vertices = options.move_box_vertices;
  s.flips = options.flips;
  s.max_visits_per_tetrahedron = options.max_visits_per_tetrahedron;
  if (options.box) {
    s.box = *options.box;
  } else if (!mesh.points.empty()) {
    CGAL::Bbox_3 b = mesh.points.front().bbox();
    for (const auto& p : mesh.points) b += p.bbox();
    s.box = b;
  }
  internal::Quality_smoother<K> smoother(mesh, s);
  const internal::Smoothing_result r = smoother.run();

  Quality_statistics q;
  q.dihedral_min_before = r.min_before;
  q.dihedral_max_before = r.max_before;
  q.dihedral_min_after = r.min_after;
  q.dihedral_max_after = r.max_after;
  q.bad_tetrahedra_before = r.bad_before;
  q.bad_tetrahedra_after = r.bad_after;
  q.passes = r.passes;
  q.visits = r.visits;
  q.fixed_visits = r.fixed_visits;
  q.work_limit_reached = r.work_limit_reached;
  q.moves = r.moves;
  q.vertices_moved = r.vertices_moved;
  q.flips = r.flips;
  q.max_relative_volume_change = r.max_relative_volume_change;
  q.max_relative_swept_volume = r.max_relative_swept_volume;
  q.volume_before = r.volume_before;
  q.volume_after = r.volume_after;
  q.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.statistics) *options.statistics = q;
  return q;
}

namespace internal {

inline std::optional<Quality_options> quality_request(bool on) {
  if (!on) return std::nullopt;
  return Quality_options();
}
inline std::optional<Quality_options> quality_request(const Quality_options& o) { return o; }

}  // namespace internal

/// The quality pass asked for by the named parameter
/// `CGAL::parameters::improve_quality` (`= true`, or `= Quality_options{...}`)
/// among the named parameters `np` of make_cleaved_mesh_3; nullopt when it
/// is absent or false.
template <class... NamedParameters>
std::optional<Quality_options> quality_options_from(const NamedParameters&... np) {
  if constexpr (sizeof...(NamedParameters) == 0) {
    return std::nullopt;
  } else {
    const auto args = boost::parameter::compose(np...);
    return internal::quality_request(args[CGAL::parameters::improve_quality | false]);
  }
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IMPROVE_QUALITY_H
