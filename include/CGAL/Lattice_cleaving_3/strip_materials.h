// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// strip_materials(): removes materials (e.g. the background) from a cleaved
// mesh after meshing.

#ifndef CGAL_LATTICE_CLEAVING_3_STRIP_MATERIALS_H
#define CGAL_LATTICE_CLEAVING_3_STRIP_MATERIALS_H

#include <CGAL/Cleaved_mesh_3.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Returns `mesh` without the tetrahedra whose material is in `labels`:
///
/// - tetrahedra of the other materials are kept in their order;
/// - vertices used by no kept tetrahedron are dropped, the others keep their
///   relative order and are renumbered;
/// - triangles between two kept materials, and boundary triangles of kept
///   materials, are kept; a triangle between a kept material `a` and a
///   stripped one becomes a boundary triangle `{a, outside_material}`
///   (turned over if needed, so that its normal points out of `a`);
///   triangles with no kept side are dropped.
///
/// The result is conforming and, for a mesh that had all its interface
/// triangles, again has all of them; its boundary is no longer the box, so
/// check it with `Mesh_check_options::boundary_triangles_close_faces = true`.
/// Labels that do not occur are ignored; stripping every material gives an
/// empty mesh.
template <class K>
Cleaved_mesh_3<K> strip_materials(const Cleaved_mesh_3<K>& mesh, std::vector<std::int32_t> labels) {
  using Mesh = Cleaved_mesh_3<K>;
  using Index = typename Mesh::Index;
  constexpr typename Mesh::Material outside = Mesh::outside_material;
  std::sort(labels.begin(), labels.end());
  auto stripped = [&](std::int32_t m) { return std::binary_search(labels.begin(), labels.end(), m); };
  auto kept = [&](std::int32_t m) { return m != outside && !stripped(m); };

  Mesh out;
  const Index none = std::numeric_limits<Index>::max();
  std::vector<Index> new_index(mesh.points.size(), none);
  std::size_t kept_tets = 0;
  for (std::size_t t = 0; t < mesh.tetrahedra.size() && t < mesh.materials.size(); ++t)
    if (kept(mesh.materials[t])) {
      ++kept_tets;
      for (Index v : mesh.tetrahedra[t]) new_index[v] = 0;
    }
  Index next = 0;
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (new_index[v] != none) {
      new_index[v] = next++;
      out.points.push_back(mesh.points[v]);
    }
  out.tetrahedra.reserve(kept_tets);
  out.materials.reserve(kept_tets);
  for (std::size_t t = 0; t < mesh.tetrahedra.size() && t < mesh.materials.size(); ++t)
    if (kept(mesh.materials[t])) {
      const auto& T = mesh.tetrahedra[t];
      out.tetrahedra.push_back({new_index[T[0]], new_index[T[1]], new_index[T[2]], new_index[T[3]]});
      out.materials.push_back(mesh.materials[t]);
    }
  for (std::size_t i = 0; i < mesh.triangles.size() && i < mesh.triangle_materials.size(); ++i) {
    const auto& ab = mesh.triangle_materials[i];
    const bool ka = kept(ab[0]), kb = kept(ab[1]);
    if (!ka && !kb) continue;
    auto f = mesh.triangles[i];
    typename Mesh::Material_pair pair = ab;
    if (ka && !kb) {
      pair = {ab[0], outside};
    } else if (!ka && kb) {
      std::swap(f[1], f[2]);  // the normal pointed into b: turn it out of b
      pair = {ab[1], outside};
    }
    // A triangle of a kept material uses vertices of kept tetrahedra.
    if (new_index[f[0]] == none || new_index[f[1]] == none || new_index[f[2]] == none) continue;
    out.triangles.push_back({new_index[f[0]], new_index[f[1]], new_index[f[2]]});
    out.triangle_materials.push_back(pair);
  }
  return out;
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_STRIP_MATERIALS_H
