// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Gmsh MSH 4.1 (ASCII) output of CGAL::Cleaved_mesh_3: one volume entity and
// physical group per material, one surface entity and physical group per
// interface (unordered material pair). See doc/io_formats.md.

#ifndef CGAL_IO_WRITE_GMSH_H
#define CGAL_IO_WRITE_GMSH_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace CGAL {
namespace IO {

/// Writes `mesh` as a Gmsh MSH 4.1 ASCII file:
///
/// - `$PhysicalNames`: for material label `L` (ascending order, position
///   `i` from 0) the 3D group of tag `i + 1` named `material_L`; for the
///   unordered material pairs of the triangles (ascending order, position
///   `j`), the 2D group of tag `M + j + 1` (M = number of materials) named
///   `interface_A_B` (`A < B`) or `boundary_A` when one side is the
///   outside. Tags are unique across dimensions.
/// - `$Entities`: one volume entity (tag `i + 1`, physical tag `i + 1`) per
///   material and one surface entity (tag `j + 1`, physical tag `M + j + 1`)
///   per pair, with their bounding boxes; no points or curves.
/// - `$Nodes`: one block holding every vertex (tags 1..n), classified on
///   volume entity 1.
/// - `$Elements`: per volume entity its tetrahedra (type 4, tags from 1, in
///   mesh order within a material), then per surface entity its triangles
///   (type 2, in the mesh's vertex order: normal from `a` to `b` of the
///   triangle's stored pair).
///
/// Locale-independent. Returns false, writing nothing, if the mesh arrays
/// have inconsistent sizes, and false if the stream fails.
template <class K>
bool write_GMSH(std::ostream& os, const Cleaved_mesh_3<K>& mesh) {
  using Material = typename Cleaved_mesh_3<K>::Material;
  constexpr Material outside = Cleaved_mesh_3<K>::outside_material;
  if (mesh.materials.size() != mesh.tetrahedra.size() ||
      mesh.triangle_materials.size() != mesh.triangles.size())
    return false;
  std::vector<Material> labels(mesh.materials.begin(), mesh.materials.end());
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  const auto patches = Lattice_cleaving_3::internal::medit_patches(mesh.triangle_materials);
  const std::size_t nm = labels.size(), np = patches.size();
  auto material_index = [&](Material m) {
    return std::size_t(std::lower_bound(labels.begin(), labels.end(), m) - labels.begin());
  };
  auto patch_index = [&](const std::array<Material, 2>& ab) {
    const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
    return std::size_t(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin());
  };

  // Elements grouped by entity (counting sort, stable).
  std::vector<std::size_t> tet_start(nm + 1, 0), tri_start(np + 1, 0);
  std::vector<std::uint32_t> tet_of(mesh.tetrahedra.size()), tri_of(mesh.triangles.size());
  for (Material m : mesh.materials) ++tet_start[material_index(m) + 1];
  for (const auto& ab : mesh.triangle_materials) ++tri_start[patch_index(ab) + 1];
  for (std::size_t i = 0; i < nm; ++i) tet_start[i + 1] += tet_start[i];
  for (std::size_t j = 0; j < np; ++j) tri_start[j + 1] += tri_start[j];
  {
    std::vector<std::size_t> fill(tet_start.begin(), tet_start.end() - 1);
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t)
      tet_of[fill[material_index(mesh.materials[t])]++] = std::uint32_t(t);
    std::vector<std::size_t> fill2(tri_start.begin(), tri_start.end() - 1);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      tri_of[fill2[patch_index(mesh.triangle_materials[i])]++] = std::uint32_t(i);
  }
  // Bounding boxes of the entities.
  using Box = std::array<double, 6>;
  const double inf = std::numeric_limits<double>::infinity();
  const Box empty = {inf, inf, inf, -inf, -inf, -inf};
  std::vector<Box> vbox(nm, empty), sbox(np, empty);
  std::vector<std::array<double, 3>> P(mesh.points.size());
  for (std::size_t i = 0; i < P.size(); ++i)
    P[i] = {CGAL::to_double(mesh.points[i].x()), CGAL::to_double(mesh.points[i].y()),
            CGAL::to_double(mesh.points[i].z())};
  auto grow = [&](Box& b, std::uint32_t v) {
    for (int c = 0; c < 3; ++c) {
      b[std::size_t(c)] = std::min(b[std::size_t(c)], P[v][std::size_t(c)]);
      b[std::size_t(c) + 3] = std::max(b[std::size_t(c) + 3], P[v][std::size_t(c)]);
    }
  };
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t)
    for (auto v : mesh.tetrahedra[t]) grow(vbox[material_index(mesh.materials[t])], v);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    for (auto v : mesh.triangles[i]) grow(sbox[patch_index(mesh.triangle_materials[i])], v);
  for (auto* boxes : {&vbox, &sbox})
    for (auto& b : *boxes)
      if (b[0] > b[3]) b = {0, 0, 0, 0, 0, 0};

  {
    Lattice_cleaving_3::internal::Medit_writer w(os);
    auto name_of = [&](Material m) { return m == outside ? std::string("outside") : std::to_string(m); };
    w.text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    w.text(
        "$Comments\nWritten by Lattice Cleaving 3. Physical group material_L: tetrahedra of material label "
        "L; "
        "interface_A_B / boundary_A: triangles between materials A and B / A and the "
        "outside.\n$EndComments\n");
    w.text("$PhysicalNames\n");
    w.integer(nm + np);
    w.put('\n');
    for (std::size_t i = 0; i < nm; ++i) {
      w.text("3 ");
      w.integer(i + 1);
      w.text(" \"material_");
      w.text(name_of(labels[i]).c_str());
      w.text("\"\n");
    }
    for (std::size_t j = 0; j < np; ++j) {
      w.text("2 ");
      w.integer(nm + j + 1);
      if (patches[j][0] == outside) {
        w.text(" \"boundary_");
        w.text(name_of(patches[j][1]).c_str());
      } else {
        w.text(" \"interface_");
        w.text(name_of(patches[j][0]).c_str());
        w.put('_');
        w.text(name_of(patches[j][1]).c_str());
      }
      w.text("\"\n");
    }
    w.text("$EndPhysicalNames\n");
    w.text("$Entities\n0 0 ");
    w.integer(np);
    w.put(' ');
    w.integer(nm);
    w.put('\n');
    auto box = [&](const Box& b) {
      for (int c = 0; c < 6; ++c) {
        w.put(' ');
        w.real(b[std::size_t(c)]);
      }
    };
    for (std::size_t j = 0; j < np; ++j) {
      w.integer(j + 1);
      box(sbox[j]);
      w.text(" 1 ");
      w.integer(nm + j + 1);
      w.text(" 0\n");
    }
    for (std::size_t i = 0; i < nm; ++i) {
      w.integer(i + 1);
      box(vbox[i]);
      w.text(" 1 ");
      w.integer(i + 1);
      w.text(" 0\n");
    }
    w.text("$EndEntities\n");
    const std::size_t nv = mesh.points.size();
    w.text("$Nodes\n");
    w.integer(nv > 0 ? 1 : 0);
    w.put(' ');
    w.integer(nv);
    w.put(' ');
    w.integer(nv > 0 ? 1 : 0);
    w.put(' ');
    w.integer(nv);
    w.put('\n');
    if (nv > 0) {
      w.text("3 1 0 ");
      w.integer(nv);
      w.put('\n');
      for (std::size_t i = 0; i < nv; ++i) {
        w.integer(i + 1);
        w.put('\n');
      }
      for (const auto& p : P) {
        w.real(p[0]);
        w.put(' ');
        w.real(p[1]);
        w.put(' ');
        w.real(p[2]);
        w.put('\n');
      }
    }
    w.text("$EndNodes\n");
    const std::size_t ne = mesh.tetrahedra.size() + mesh.triangles.size();
    w.text("$Elements\n");
    w.integer(nm + np);
    w.put(' ');
    w.integer(ne);
    w.put(' ');
    w.integer(ne > 0 ? 1 : 0);
    w.put(' ');
    w.integer(ne);
    w.put('\n');
    std::uint64_t tag = 1;
    for (std::size_t i = 0; i < nm; ++i) {
      w.text("3 ");
      w.integer(i + 1);
      w.text(" 4 ");
      w.integer(tet_start[i + 1] - tet_start[i]);
      w.put('\n');
      for (std::size_t k = tet_start[i]; k < tet_start[i + 1]; ++k) {
        w.integer(tag++);
        for (auto v : mesh.tetrahedra[tet_of[k]]) {
          w.put(' ');
          w.integer(std::uint64_t(v) + 1);
        }
        w.put('\n');
      }
    }
    for (std::size_t j = 0; j < np; ++j) {
      w.text("2 ");
      w.integer(j + 1);
      w.text(" 2 ");
      w.integer(tri_start[j + 1] - tri_start[j]);
      w.put('\n');
      for (std::size_t k = tri_start[j]; k < tri_start[j + 1]; ++k) {
        w.integer(tag++);
        for (auto v : mesh.triangles[tri_of[k]]) {
          w.put(' ');
          w.integer(std::uint64_t(v) + 1);
        }
        w.put('\n');
      }
    }
    w.text("$EndElements\n");
  }
  return static_cast<bool>(os);
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_GMSH_H
