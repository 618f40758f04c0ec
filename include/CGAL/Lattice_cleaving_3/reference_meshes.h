// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Known-good meshes for testing checkers, writers and readers: a Kuhn
// (Freudenthal) subdivision of a box into 6 tetrahedra per grid cube, with
// two materials and their interface triangles.

#ifndef CGAL_LATTICE_CLEAVING_3_REFERENCE_MESHES_H
#define CGAL_LATTICE_CLEAVING_3_REFERENCE_MESHES_H

#include <CGAL/Bbox_3.h>
#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/mesh_faces.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Adds the interface and boundary triangles of `mesh` (replacing any):
/// every face between tetrahedra of different materials, and every face
/// seen by one tetrahedron, oriented outward from the first tetrahedron that
/// has it (tetrahedra must be positively oriented), with the material pair
/// `{material of that tetrahedron, material on the other side}`.
template <class K>
void add_interface_triangles(Cleaved_mesh_3<K>& mesh) {
  using Mesh = Cleaved_mesh_3<K>;
  mesh.triangles.clear();
  mesh.triangle_materials.clear();
  const std::vector<typename Mesh::Triangle> none;
  internal::for_each_face_group(
      mesh.points.size(), mesh.tetrahedra, none, [](std::size_t) { return false; },
      [](std::size_t) { return false; },
      [&](const internal::Face_entry* g, std::size_t n) {
        const auto a = mesh.materials[g[0].index];
        const auto b = n >= 2 ? mesh.materials[g[1].index] : Mesh::outside_material;
        if (n >= 2 && a == b) return;
        mesh.triangles.push_back(internal::tetrahedron_face(mesh.tetrahedra[g[0].index], g[0].local));
        mesh.triangle_materials.push_back({a, b});
      });
}

/// The box `box` cut into `n x n x n` cubes, each cube into the 6
/// tetrahedra of the Kuhn subdivision (all sharing the cube's main diagonal),
/// so neighbouring cubes match face to face. Cubes whose centre has
/// `x < (box.xmin() + box.xmax()) / 2` get material `material_low`, the
/// others `material_high`; with `n` even the interface is the plane
/// x = mid. `(n+1)^3` vertices, `6 n^3` positive tetrahedra, `12 n^2`
/// boundary triangles, `2 n^2` interface triangles (n even).
template <class K>
Cleaved_mesh_3<K> make_kuhn_box_mesh(int n, const CGAL::Bbox_3& box = CGAL::Bbox_3(0, 0, 0, 1, 1, 1),
                                     int material_low = 0, int material_high = 1) {
  using Mesh = Cleaved_mesh_3<K>;
  using Index = typename Mesh::Index;
  if (n < 1) throw std::invalid_argument("make_kuhn_box_mesh: n must be at least 1");
  Mesh mesh;
  const int m = n + 1;
  auto coordinate = [n](double lo, double hi, int i) {
    // Exact at both ends (even a -0.0 bound), so boundary vertices lie
    // exactly on the box.
    return i == 0 ? lo : i == n ? hi : lo + (hi - lo) * i / n;
  };
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
        mesh.points.emplace_back(coordinate(box.xmin(), box.xmax(), i), coordinate(box.ymin(), box.ymax(), j),
                                 coordinate(box.zmin(), box.zmax(), k));
  auto vertex = [m](int i, int j, int k) { return static_cast<Index>(i + m * (j + m * k)); };

  // The 6 paths from corner (0,0,0) to (1,1,1) along the axes; permutations
  // of odd parity give negatively oriented tetrahedra, fixed by a swap.
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  const double mid = (box.xmin() + box.xmax()) / 2;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double cx =
            (coordinate(box.xmin(), box.xmax(), i) + coordinate(box.xmin(), box.xmax(), i + 1)) / 2;
        const int material = cx < mid ? material_low : material_high;
        for (int p = 0; p < 6; ++p) {
          int c[3] = {i, j, k};
          typename Mesh::Tetrahedron t;
          t[0] = vertex(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[perms[p][s]];
            t[s + 1] = vertex(c[0], c[1], c[2]);
          }
          // The identity path (x, y, z) gives det(e_x, e_y, e_z) > 0.
          if (p >= 3) std::swap(t[2], t[3]);
          mesh.tetrahedra.push_back(t);
          mesh.materials.push_back(material);
        }
      }
  add_interface_triangles(mesh);
  return mesh;
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_REFERENCE_MESHES_H
