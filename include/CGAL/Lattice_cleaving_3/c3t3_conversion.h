// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Conversion between Cleaved_mesh_3 and CGAL's
// Mesh_complex_3_in_triangulation_3 (C3T3), so that our meshes go to CGAL's
// tools (output_to_medit, the data structure of Mesh_3's optimisers, ...)
// and Mesh_3's meshes come to ours (check_mesh, the writers).
//
//   C3t3 c3t3;
//   CGAL::Lattice_cleaving_3::to_c3t3(mesh, c3t3);
//   CGAL::Cleaved_mesh_3<K> back =
//   CGAL::Lattice_cleaving_3::from_c3t3<K>(c3t3);

#ifndef CGAL_LATTICE_CLEAVING_3_C3T3_CONVERSION_H
#define CGAL_LATTICE_CLEAVING_3_C3T3_CONVERSION_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>
#include <CGAL/Mesh_3/tet_soup_to_c3t3.h>
#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// A pair of materials, smaller first; `Cleaved_mesh_3<K>::outside_material`
/// (-1) stands for the outside of the mesh (its box facets).
using Material_pair_key = std::pair<std::int32_t, std::int32_t>;

namespace internal {

template <class T> struct Is_std_pair : std::false_type {};
template <class A, class B>
struct Is_std_pair<std::pair<A, B>> : std::true_type {};

/// The surface patch index of each material pair: the pair itself when the
/// index type is a pair (Labeled_mesh_domain_3), else 1, 2, ... in the order
/// of the sorted pairs.
template <class Surface_patch_index>
std::map<Material_pair_key, Surface_patch_index>
patch_indices(const std::set<Material_pair_key> &pairs) {
  std::map<Material_pair_key, Surface_patch_index> table;
  for (const auto &key : pairs) {
    if constexpr (Is_std_pair<Surface_patch_index>::value) {
      table.emplace(key, Surface_patch_index(key.first, key.second));
    } else {
      static_assert(std::is_integral<Surface_patch_index>::value,
                    "to_c3t3: the C3T3's Surface_patch_index must be a "
                    "std::pair or an integer");
      table.emplace(key, Surface_patch_index(table.size() + 1));
    }
  }
  return table;
}

/// The points of `mesh` as the triangulation's points (weighted or not).
template <class Tr, class K>
std::vector<typename Tr::Point>
triangulation_points(const Cleaved_mesh_3<K> &mesh) {
  using Bare_point = typename Tr::Geom_traits::Point_3;
  std::vector<typename Tr::Point> points;
  points.reserve(mesh.points.size());
  for (const auto &p : mesh.points) {
    if constexpr (std::is_same<typename K::Point_3, Bare_point>::value)
      points.push_back(typename Tr::Point(p));
    else
      points.push_back(typename Tr::Point(Bare_point(CGAL::to_double(p.x()),
                                                     CGAL::to_double(p.y()),
                                                     CGAL::to_double(p.z()))));
  }
  return points;
}

/// The tet soup for CGAL's builder: 4 vertex indices and the material. The
/// builder only asserts (debug builds) what is checked here.
template <class Subdomain_index, class K>
std::vector<std::array<int, 5>> tet_soup(const Cleaved_mesh_3<K> &mesh) {
  using Material = typename Cleaved_mesh_3<K>::Material;
  if (mesh.empty())
    throw std::invalid_argument("to_c3t3: the mesh has no tetrahedra");
  if (mesh.points.size() >= std::size_t(INT_MAX))
    throw std::invalid_argument("to_c3t3: too many vertices");
  if (mesh.materials.size() != mesh.tetrahedra.size())
    throw std::invalid_argument(
        "to_c3t3: one material per tetrahedron is needed");
  std::vector<std::array<int, 5>> cells(mesh.tetrahedra.size());
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto &q = mesh.tetrahedra[t];
    for (int i = 0; i < 4; ++i)
      if (q[std::size_t(i)] >= mesh.points.size())
        throw std::invalid_argument("to_c3t3: tetrahedron " +
                                    std::to_string(t) +
                                    " has a vertex index out of range");
    if (CGAL::orientation(mesh.points[q[0]], mesh.points[q[1]],
                          mesh.points[q[2]],
                          mesh.points[q[3]]) != CGAL::POSITIVE)
      throw std::invalid_argument("to_c3t3: tetrahedron " + std::to_string(t) +
                                  " is not positively oriented");
    const Material m = mesh.materials[t];
    if (static_cast<Material>(Subdomain_index(m)) != m)
      throw std::invalid_argument(
          "to_c3t3: material " + std::to_string(m) +
          " does not fit the C3T3's Subdomain_index type");
    for (int i = 0; i < 4; ++i)
      cells[t][std::size_t(i)] = int(q[std::size_t(i)]);
    cells[t][4] = int(m);
  }
  return cells;
}

} // namespace internal

/// Fills `c3t3` (a `CGAL::Mesh_complex_3_in_triangulation_3`, cleared
/// first) with the tetrahedra of `mesh`, built by CGAL's own tet-soup builder
/// (<CGAL/Mesh_3/tet_soup_to_c3t3.h>, the code behind CGAL's medit loader):
///
/// - every tetrahedron becomes a finite cell, with the same vertex order
///   (positively oriented), and its subdomain index is its material label.
///   Mesh_3 reads subdomain index 0 as "not in the complex": the tetrahedra
///   of a material labelled 0 (an image background, say) are cells of the
///   triangulation but not of the complex, as in Mesh_3's own meshes of
///   label images;
/// - every facet between cells of different materials is in the complex,
///   with the surface patch index of its material pair (smaller label
///   first); so are the box facets (a cell of the mesh on one side, the
///   infinite vertex on the other), of every material including 0, with the
///   pair (-1, label), -1 being `outside_material`. A std::pair index
///   (Labeled_mesh_domain_3) is the pair itself; an integer index numbers
///   the pairs 1, 2, ... in sorted order;
/// - vertices of complex facets have dimension 2 (the index of one of their
///   facets), the others dimension 3. Triple lines and corners are not
///   marked as features (dimension 1 and 0): a Mesh_3 optimiser run on the
///   result may move them within their surfaces.
///
/// The triangulation is the mesh itself plus the infinite cells on its
/// boundary faces: combinatorially valid with positively oriented cells
/// (`Triangulation_3::is_valid`), but not a regular (weighted Delaunay)
/// triangulation, so `Regular_triangulation_3::is_valid` (which also tests
/// the power-sphere property) fails and CGAL functions that insert or remove
/// points do not apply to it. Returns the surface patch index of each
/// material pair.
///
/// Throws std::invalid_argument if the mesh is empty, has more than INT_MAX
/// vertices, an index out of range, a tetrahedron that is not positively
/// oriented, a label that the subdomain index type cannot hold, or a face
/// shared by more than two tetrahedra.
template <class K, class C3T3>
std::map<Material_pair_key, typename C3T3::Surface_patch_index>
to_c3t3(const Cleaved_mesh_3<K> &mesh, C3T3 &c3t3) {
  using Tr = typename C3T3::Triangulation;
  using Surface_patch_index = typename C3T3::Surface_patch_index;
  using Mesh = Cleaved_mesh_3<K>;

  const std::vector<std::array<int, 5>> cells =
      internal::tet_soup<typename C3T3::Subdomain_index>(mesh);
  const std::vector<typename Tr::Point> points =
      internal::triangulation_points<Tr>(mesh);
  c3t3.clear();
  Tr &tr = c3t3.triangulation();
  // No border facets for the builder: the facets are classified below from
  // the cells on both sides, which also tells box facets apart.
  const std::map<std::array<int, 3>, Surface_patch_index> no_border_facets;
  std::vector<typename Tr::Vertex_handle> handles;
  if (!CGAL::build_triangulation<Tr, false>(tr, points, cells, no_border_facets,
                                            handles))
    throw std::invalid_argument(
        "to_c3t3: CGAL's tet-soup builder rejected the mesh (a face is shared "
        "by more than two tetrahedra)");

  // Vertices: dimension 3 with the subdomain of one incident cell, or 2 with
  // the patch of one incident complex facet (set in the facet loop).
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c)
    for (int i = 0; i < 4; ++i) {
      c3t3.set_dimension(c->vertex(i), 3);
      c3t3.set_index(c->vertex(i), typename C3T3::Index(c->subdomain_index()));
    }
  // The facets between different materials, and the box facets.
  std::vector<std::pair<typename Tr::Facet, Material_pair_key>> facets;
  std::set<Material_pair_key> pairs;
  for (auto f = tr.finite_facets_begin(); f != tr.finite_facets_end(); ++f) {
    const auto c = f->first, n = c->neighbor(f->second);
    const bool box = tr.is_infinite(c) || tr.is_infinite(n);
    const auto inside = tr.is_infinite(c) ? n : c;
    const std::int32_t a = std::int32_t(inside->subdomain_index());
    const std::int32_t b =
        box ? Mesh::outside_material
            : std::int32_t((inside == c ? n : c)->subdomain_index());
    if (a == b)
      continue;
    facets.emplace_back(*f, Material_pair_key(std::min(a, b), std::max(a, b)));
    pairs.insert(facets.back().second);
  }
  const auto table = internal::patch_indices<Surface_patch_index>(pairs);
  for (const auto &[facet, key] : facets) {
    const Surface_patch_index patch = table.at(key);
    c3t3.add_to_complex(facet, patch);
    for (int i = 1; i < 4; ++i) {
      const auto v = facet.first->vertex((facet.second + i) % 4);
      c3t3.set_dimension(v, 2);
      c3t3.set_index(v, typename C3T3::Index(patch));
    }
  }
  c3t3.rescan_after_load_of_triangulation(); // cell and facet counts
  return table;
}

/// Which cells of a C3T3 `from_c3t3` takes.
enum class C3t3_cells {
  in_complex, ///< the cells of the complex (subdomain index != 0): the mesh
              ///< Mesh_3 made
  all_finite  ///< every finite cell, those outside the complex with material 0
};

namespace internal {
/// K, or the kernel of the triangulation's points when K is void.
template <class K, class C3T3>
using C3t3_kernel = std::conditional_t<
    std::is_void<K>::value,
    typename CGAL::Kernel_traits<
        typename C3T3::Triangulation::Geom_traits::Point_3>::Kernel,
    K>;
} // namespace internal

/// The mesh of the cells of `c3t3`: tetrahedra in the triangulation's vertex
/// order (positively oriented), material = subdomain index, only the vertices
/// they use (numbered in the order of first use). The triangles are computed
/// from the tetrahedra as for every Cleaved_mesh_3: each face between two
/// materials and each face seen by one tetrahedron, oriented out of the
/// first tetrahedron that has it (`add_interface_triangles`), so check_mesh
/// and the writers apply to Mesh_3's meshes directly. `K` defaults to the
/// kernel of the triangulation's points.
template <class K = void, class C3T3>
Cleaved_mesh_3<internal::C3t3_kernel<K, C3T3>>
from_c3t3(const C3T3 &c3t3, C3t3_cells which = C3t3_cells::in_complex) {
  using Tr = typename C3T3::Triangulation;
  using Mesh = Cleaved_mesh_3<internal::C3t3_kernel<K, C3T3>>;
  const Tr &tr = c3t3.triangulation();
  const auto cp = tr.geom_traits().construct_point_3_object();
  Mesh mesh;
  std::unordered_map<const void *, typename Mesh::Index> index;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    const bool in_complex = c3t3.is_in_complex(c);
    if (!in_complex && which == C3t3_cells::in_complex)
      continue;
    typename Mesh::Tetrahedron t;
    for (int i = 0; i < 4; ++i) {
      const auto v = c->vertex(i);
      const auto inserted =
          index.emplace(&*v, typename Mesh::Index(mesh.points.size()));
      if (inserted.second) {
        const auto p = cp(tr.point(v));
        mesh.points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                                 CGAL::to_double(p.z()));
      }
      t[std::size_t(i)] = inserted.first->second;
    }
    mesh.tetrahedra.push_back(t);
    mesh.materials.push_back(
        in_complex ? typename Mesh::Material(c->subdomain_index()) : 0);
  }
  add_interface_triangles(mesh);
  return mesh;
}

} // namespace Lattice_cleaving_3
} // namespace CGAL

#endif // CGAL_LATTICE_CLEAVING_3_C3T3_CONVERSION_H
