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
#include <CGAL/Lattice_cleaving_3/Quality_options.h>
#include <CGAL/Lattice_cleaving_3/internal/quality_smoothing.h>
#include <CGAL/Lattice_cleaving_3/parameters.h>
#include <CGAL/number_utils.h>

#include <boost/parameter/compose.hpp>

#include <chrono>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Raises the worst dihedral angles of `mesh` by constrained vertex
/// smoothing (doc/quality.md); keeps connectivity, labels and interface
/// triangles. Throws std::invalid_argument for unusable options.
template <class K>
Quality_statistics improve_quality(Cleaved_mesh_3<K>& mesh, const Quality_options& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  check_quality_options(options);
  if (mesh.materials.size() != mesh.tetrahedra.size())
    throw std::invalid_argument("improve_quality: one material per tetrahedron is needed");
  for (const auto& t : mesh.tetrahedra)
    for (auto v : t)
      if (v >= mesh.points.size()) throw std::invalid_argument("improve_quality: vertex index out of range");

  CGAL::Bbox_3 box;
  if (options.box) {
    box = *options.box;
  } else if (!mesh.points.empty()) {
    box = mesh.points.front().bbox();
    for (const auto& p : mesh.points) box += p.bbox();
  }
  Quality_statistics q = internal::Quality_smoother<K>(mesh, options, box).run();
  q.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.statistics) *options.statistics = q;
  return q;
}

namespace internal {

/// The value of an absent improve_quality: the default pass of the mesher.
struct Default_quality_pass {};

inline std::optional<Quality_options> quality_request(bool on) {
  if (!on) return std::nullopt;
  return Quality_options();
}
inline std::optional<Quality_options> quality_request(const Quality_options& o) { return o; }

/// Whether the named parameters give `improve_quality` (else the mesher
/// runs its default pass).
template <class... NamedParameters>
struct Gives_quality_pass {
  using Given = std::decay_t<decltype(boost::parameter::compose(std::declval<const NamedParameters&>()...)
                                          [CGAL::parameters::improve_quality | Default_quality_pass()])>;
  static constexpr bool value = !std::is_same<Given, Default_quality_pass>::value;
};
template <>
struct Gives_quality_pass<> {
  static constexpr bool value = false;
};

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

/// The pass make_cleaved_mesh_3 runs at its end: the one the named
/// parameter `improve_quality` asks for; without it, the sliver pass
/// (sliver_pass_options()) on a graded mesh and none on the uniform
/// lattice, whose angles are the paper's; `improve_quality = false`: none.
template <class... NamedParameters>
std::optional<Quality_options> quality_pass_from(bool graded, const NamedParameters&... np) {
  if constexpr (internal::Gives_quality_pass<NamedParameters...>::value) return quality_options_from(np...);
  if (graded) return sliver_pass_options();
  return std::nullopt;
}

namespace internal {

/// The angle bound the default meshes keep (degrees, issue 9), and the
/// factor of the volume budget of the default pass's second try.
constexpr double default_pass_min_dihedral = 4, default_pass_max_dihedral = 172;
constexpr double default_pass_retry_budget = 10;

/// The mesher's default pass: `options` (sliver_pass_options()), and when it
/// leaves a tetrahedron outside the bound above, once more on its result
/// with `default_pass_retry_budget` times the volume budget. That happens
/// only when a material's budget ran out before its worst sliver was
/// lifted (under a tetrahedron budget, doc/quality.md). The statistics are
/// the first pass's, with both passes' moved vertices and seconds summed (a
/// vertex moved by both counts twice).
template <class K>
Quality_statistics default_quality_pass(Cleaved_mesh_3<K>& mesh, const Quality_options& options) {
  Quality_statistics q = improve_quality(mesh, options);
  if (q.bad_tetrahedra_after == 0 || (q.dihedral_min_after >= default_pass_min_dihedral &&
                                      q.dihedral_max_after <= default_pass_max_dihedral))
    return q;
  Quality_options more = options;
  more.max_relative_volume_change *= default_pass_retry_budget;
  more.volume_budget_floor *= default_pass_retry_budget;
  const Quality_statistics again = improve_quality(mesh, more);
  q.vertices_moved += again.vertices_moved;
  q.seconds += again.seconds;
  return q;
}

}  // namespace internal

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IMPROVE_QUALITY_H
