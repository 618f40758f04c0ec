// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Cleaved_mesh_3<K>: the output of lattice cleaving, a conforming
// multi-material tetrahedral mesh stored in flat arrays.

#ifndef CGAL_CLEAVED_MESH_3_H
#define CGAL_CLEAVED_MESH_3_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {

/// A conforming tetrahedral mesh of a multi-material domain.
///
/// - `points`: vertex coordinates, shared by all incident tetrahedra (no
///   duplicated vertices across material interfaces).
/// - `tetrahedra`: four indices into `points`, positively oriented
///   (`CGAL::orientation(p0, p1, p2, p3) == CGAL::POSITIVE`).
/// - `materials`: one material label per tetrahedron (the domain's label
///   values, e.g. the voxel values of a label image).
/// - `triangles` / `triangle_materials`: the interface triangles. Each is a
///   face between two tetrahedra of different materials, or a face on the
///   domain boundary. `triangle_materials[i] = {a, b}`: the triangle's normal
///   (right-hand rule on its vertex order) points from material `a` into
///   material `b`. On the domain boundary `b == outside_material`.
///
/// Everything is stored in flat arrays (no per-element heap objects): a
/// tetrahedron costs 16 bytes of indices plus 4 bytes of material.
template <class K>
class Cleaved_mesh_3 {
 public:
  using Geom_traits = K;
  using Point_3 = typename K::Point_3;
  using Index = std::uint32_t;
  using Material = std::int32_t;
  using Tetrahedron = std::array<Index, 4>;
  using Triangle = std::array<Index, 3>;
  using Material_pair = std::array<Material, 2>;

  /// Material value used for the outside of the domain on boundary triangles.
  static constexpr Material outside_material = -1;

  std::vector<Point_3> points;
  std::vector<Tetrahedron> tetrahedra;
  std::vector<Material> materials;
  std::vector<Triangle> triangles;
  std::vector<Material_pair> triangle_materials;

  std::size_t number_of_vertices() const { return points.size(); }
  std::size_t number_of_tetrahedra() const { return tetrahedra.size(); }
  std::size_t number_of_triangles() const { return triangles.size(); }

  bool empty() const { return tetrahedra.empty(); }

  void clear() {
    points.clear();
    tetrahedra.clear();
    materials.clear();
    triangles.clear();
    triangle_materials.clear();
  }

  /// Bytes held by the arrays (capacity, not size): the figure behind
  /// "bytes per output tetrahedron" in the benchmarks.
  std::size_t memory_bytes() const {
    return points.capacity() * sizeof(Point_3) + tetrahedra.capacity() * sizeof(Tetrahedron) +
           materials.capacity() * sizeof(Material) + triangles.capacity() * sizeof(Triangle) +
           triangle_materials.capacity() * sizeof(Material_pair);
  }
};

}  // namespace CGAL

#endif  // CGAL_CLEAVED_MESH_3_H
