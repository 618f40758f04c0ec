// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Gmsh MSH 4.1 (ASCII and binary) output of CGAL::Cleaved_mesh_3: one volume entity and
// physical group per material, one surface entity and physical group per
// interface (unordered material pair). See doc/io_formats.md.

#ifndef CGAL_IO_WRITE_GMSH_H
#define CGAL_IO_WRITE_GMSH_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/binary_output.h>
#include <CGAL/Lattice_cleaving_3/IO/parallel_output.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL {

namespace Lattice_cleaving_3 {
namespace internal {

/// What the ASCII and binary Gmsh writers share: the materials and pairs
/// (ascending), the elements grouped by entity, the bounding boxes and the
/// points as doubles.
template <class K>
struct Gmsh_layout {
  using Material = typename Cleaved_mesh_3<K>::Material;
  using Box = std::array<double, 6>;
  std::vector<Material> labels;
  std::vector<std::array<std::int32_t, 2>> patches;
  std::size_t nm = 0, np = 0;
  std::vector<std::size_t> tet_start, tri_start;
  std::vector<std::uint32_t> tet_of, tri_of;
  std::vector<Box> vbox, sbox;
  std::vector<std::array<double, 3>> P;

  /// False if the mesh arrays have inconsistent sizes.
  bool build(const Cleaved_mesh_3<K>& mesh) {
    if (mesh.materials.size() != mesh.tetrahedra.size() ||
        mesh.triangle_materials.size() != mesh.triangles.size())
      return false;
    labels.assign(mesh.materials.begin(), mesh.materials.end());
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    patches = Lattice_cleaving_3::internal::medit_patches(mesh.triangle_materials);
    nm = labels.size();
    np = patches.size();
    auto material_index = [&](Material m) {
      return std::size_t(std::lower_bound(labels.begin(), labels.end(), m) - labels.begin());
    };
    auto patch_index = [&](const std::array<Material, 2>& ab) {
      const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
      return std::size_t(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin());
    };

    // Elements grouped by entity (counting sort, stable).
    tet_start.assign(nm + 1, 0);
    tri_start.assign(np + 1, 0);
    tet_of.resize(mesh.tetrahedra.size());
    tri_of.resize(mesh.triangles.size());
    // Entity of each element, looked up once; then a stable counting sort
    // in chunks: per-chunk counts (entities are few), their offsets in
    // chunk order, and each chunk scattering its elements in order, so the
    // result is the serial sort's.
    std::vector<std::uint32_t> tet_entity(mesh.tetrahedra.size()), tri_entity(mesh.triangles.size());
    parallel_chunks(tet_entity.size(), output_grain, [&](std::size_t b, std::size_t e) {
      for (std::size_t t = b; t < e; ++t) tet_entity[t] = std::uint32_t(material_index(mesh.materials[t]));
    });
    parallel_chunks(tri_entity.size(), output_grain, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
        tri_entity[i] = std::uint32_t(patch_index(mesh.triangle_materials[i]));
    });
    auto group = [](const std::vector<std::uint32_t>& entity, std::size_t entities,
                    std::vector<std::size_t>& start, std::vector<std::uint32_t>& of) {
      const std::size_t grain = 4 * output_grain, chunks = number_of_chunks(entity.size(), grain);
      std::vector<std::size_t> at(chunks * entities, 0);  // at[c * entities + i]
      parallel_chunks(entity.size(), grain, [&](std::size_t b, std::size_t e) {
        std::size_t* count = at.data() + (b / grain) * entities;
        for (std::size_t k = b; k < e; ++k) ++count[entity[k]];
      });
      std::size_t total = 0;
      for (std::size_t i = 0; i < entities; ++i) {
        start[i] = total;
        for (std::size_t c = 0; c < chunks; ++c) {
          const std::size_t n = at[c * entities + i];
          at[c * entities + i] = total;
          total += n;
        }
      }
      start[entities] = total;
      parallel_chunks(entity.size(), grain, [&](std::size_t b, std::size_t e) {
        std::size_t* fill = at.data() + (b / grain) * entities;
        for (std::size_t k = b; k < e; ++k) of[fill[entity[k]]++] = std::uint32_t(k);
      });
    };
    group(tet_entity, nm, tet_start, tet_of);
    group(tri_entity, np, tri_start, tri_of);
    // Bounding boxes of the entities.
    const double inf = std::numeric_limits<double>::infinity();
    const Box empty = {inf, inf, inf, -inf, -inf, -inf};
    vbox.assign(nm, empty);
    sbox.assign(np, empty);
    P.resize(mesh.points.size());
    parallel_chunks(P.size(), output_grain, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
        P[i] = {CGAL::to_double(mesh.points[i].x()), CGAL::to_double(mesh.points[i].y()),
                CGAL::to_double(mesh.points[i].z())};
    });
    auto grow = [&](Box& b, std::uint32_t v) {
      for (int c = 0; c < 3; ++c) {
        b[std::size_t(c)] = std::min(b[std::size_t(c)], P[v][std::size_t(c)]);
        b[std::size_t(c) + 3] = std::max(b[std::size_t(c) + 3], P[v][std::size_t(c)]);
      }
    };
    // Boxes of the volume entities: per chunk of tetrahedra, then combined
    // in chunk order (the serial loop's result: the first extreme wins).
    {
      const std::size_t grain = 4 * output_grain;
      std::vector<std::vector<Box>> parts(number_of_chunks(mesh.tetrahedra.size(), grain));
      parallel_chunks(mesh.tetrahedra.size(), grain, [&](std::size_t b, std::size_t e) {
        std::vector<Box>& part = parts[b / grain];
        part.assign(nm, empty);
        for (std::size_t t = b; t < e; ++t)
          for (auto v : mesh.tetrahedra[t]) grow(part[tet_entity[t]], v);
      });
      for (const auto& part : parts)
        for (std::size_t i = 0; i < nm; ++i)
          for (int c = 0; c < 3; ++c) {
            vbox[i][std::size_t(c)] = std::min(vbox[i][std::size_t(c)], part[i][std::size_t(c)]);
            vbox[i][std::size_t(c) + 3] = std::max(vbox[i][std::size_t(c) + 3], part[i][std::size_t(c) + 3]);
          }
    }
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      Box& b = sbox[tri_entity[i]];
      for (auto v : mesh.triangles[i]) grow(b, v);
    }
    for (auto* boxes : {&vbox, &sbox})
      for (auto& b : *boxes)
        if (b[0] > b[3]) b = {0, 0, 0, 0, 0, 0};
    return true;
  }
  std::size_t material_index(Material m) const {
    return std::size_t(std::lower_bound(labels.begin(), labels.end(), m) - labels.begin());
  }
  std::size_t patch_index(const std::array<Material, 2>& ab) const {
    const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
    return std::size_t(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin());
  }
};

/// `$MeshFormat` aside, the text sections shared by both encodings:
/// `$Comments` and `$PhysicalNames`.
template <class K>
std::string gmsh_names_sections(const Gmsh_layout<K>& L) {
  using Material = typename Gmsh_layout<K>::Material;
  constexpr Material outside = Cleaved_mesh_3<K>::outside_material;
  auto name_of = [&](Material m) { return m == outside ? std::string("outside") : std::to_string(m); };
  std::string s =
      "$Comments\nWritten by Lattice Cleaving 3. Physical group material_L: tetrahedra of material label "
      "L; interface_A_B / boundary_A: triangles between materials A and B / A and the "
      "outside.\n$EndComments\n$PhysicalNames\n";
  s += std::to_string(L.nm + L.np) + "\n";
  for (std::size_t i = 0; i < L.nm; ++i)
    s += "3 " + std::to_string(i + 1) + " \"material_" + name_of(L.labels[i]) + "\"\n";
  for (std::size_t j = 0; j < L.np; ++j) {
    s += "2 " + std::to_string(L.nm + j + 1);
    if (L.patches[j][0] == outside)
      s += " \"boundary_" + name_of(L.patches[j][1]) + "\"\n";
    else
      s += " \"interface_" + name_of(L.patches[j][0]) + "_" + name_of(L.patches[j][1]) + "\"\n";
  }
  s += "$EndPhysicalNames\n";
  return s;
}

/// write_GMSH() in the calling thread's arena.
template <class K>
bool write_gmsh_ascii(std::ostream& os, const Cleaved_mesh_3<K>& mesh) {
  namespace LI = Lattice_cleaving_3::internal;
  Gmsh_layout<K> L;
  if (!L.build(mesh)) return false;
  const std::size_t nm = L.nm, np = L.np;
  const auto &tet_start = L.tet_start, &tri_start = L.tri_start;
  const auto &tet_of = L.tet_of, &tri_of = L.tri_of;
  const auto &vbox = L.vbox, &sbox = L.sbox;
  const auto& P = L.P;
  using Box = typename Lattice_cleaving_3::internal::Gmsh_layout<K>::Box;
  {
    Lattice_cleaving_3::internal::Medit_writer w(os);
    w.text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    w.text(Lattice_cleaving_3::internal::gmsh_names_sections(L).c_str());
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
      w.chunks(nv, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t i = b; i < e; ++i) {
          out.integer(i + 1);
          out.put('\n');
        }
      });
      w.chunks(nv, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t i = b; i < e; ++i) {
          out.real(P[i][0]);
          out.put(' ');
          out.real(P[i][1]);
          out.put(' ');
          out.real(P[i][2]);
          out.put('\n');
        }
      });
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
    // Element tags run from 1 over the tetrahedra grouped by entity, then
    // the triangles: the tag of the k-th is k + 1.
    const std::uint64_t nt = mesh.tetrahedra.size();
    for (std::size_t i = 0; i < nm; ++i) {
      w.text("3 ");
      w.integer(i + 1);
      w.text(" 4 ");
      w.integer(tet_start[i + 1] - tet_start[i]);
      w.put('\n');
      const std::size_t first = tet_start[i];
      w.chunks(tet_start[i + 1] - first, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t k = first + b; k < first + e; ++k) {
          out.integer(std::uint64_t(k) + 1);
          for (auto v : mesh.tetrahedra[tet_of[k]]) {
            out.put(' ');
            out.integer(std::uint64_t(v) + 1);
          }
          out.put('\n');
        }
      });
    }
    for (std::size_t j = 0; j < np; ++j) {
      w.text("2 ");
      w.integer(j + 1);
      w.text(" 2 ");
      w.integer(tri_start[j + 1] - tri_start[j]);
      w.put('\n');
      const std::size_t first = tri_start[j];
      w.chunks(tri_start[j + 1] - first, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t k = first + b; k < first + e; ++k) {
          out.integer(nt + std::uint64_t(k) + 1);
          for (auto v : mesh.triangles[tri_of[k]]) {
            out.put(' ');
            out.integer(std::uint64_t(v) + 1);
          }
          out.put('\n');
        }
      });
    }
    w.text("$EndElements\n");
  }
  return static_cast<bool>(os);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3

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
///
/// Named parameter `CGAL::parameters::threads = n` (0, the default: all
/// hardware threads) formats the numbers on `n` threads; the bytes do not
/// depend on `n`.
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_GMSH(std::ostream& os, const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...), [&] { return LI::write_gmsh_ascii(os, mesh); });
}

}  // namespace IO

namespace Lattice_cleaving_3 {
namespace internal {

/// write_GMSH_binary() in the calling thread's arena.
template <class K>
bool write_gmsh_binary(std::ostream& os, const Cleaved_mesh_3<K>& mesh) {
  Lattice_cleaving_3::internal::Gmsh_layout<K> L;
  if (!L.build(mesh)) return false;
  const std::size_t nm = L.nm, np = L.np;
  {
    Lattice_cleaving_3::IO::internal::Binary_writer w(os);
    using Size = std::uint64_t;  // size_t of the format
    using Int = std::int32_t;    // int of the format
    w.text("$MeshFormat\n4.1 1 8\n");
    w.put(Int(1));
    w.text("\n$EndMeshFormat\n");
    w.text(Lattice_cleaving_3::internal::gmsh_names_sections(L));
    w.text("$Entities\n");
    w.put(Size(0));
    w.put(Size(0));
    w.put(Size(np));
    w.put(Size(nm));
    for (std::size_t j = 0; j < np; ++j) {
      w.put(Int(j + 1));
      for (double c : L.sbox[j]) w.put(c);
      w.put(Size(1));
      w.put(Int(nm + j + 1));
      w.put(Size(0));  // bounding curves
    }
    for (std::size_t i = 0; i < nm; ++i) {
      w.put(Int(i + 1));
      for (double c : L.vbox[i]) w.put(c);
      w.put(Size(1));
      w.put(Int(i + 1));
      w.put(Size(0));  // bounding surfaces
    }
    w.text("\n$EndEntities\n");
    const std::size_t nv = L.P.size();
    w.text("$Nodes\n");
    w.put(Size(nv > 0 ? 1 : 0));
    w.put(Size(nv));
    w.put(Size(nv > 0 ? 1 : 0));
    w.put(Size(nv));
    if (nv > 0) {
      w.put(Int(3));
      w.put(Int(1));
      w.put(Int(0));
      w.put(Size(nv));
      for (std::size_t i = 0; i < nv; ++i) w.put(Size(i + 1));
      for (const auto& p : L.P) {
        w.put(p[0]);
        w.put(p[1]);
        w.put(p[2]);
      }
    }
    w.text("\n$EndNodes\n");
    const std::size_t ne = mesh.tetrahedra.size() + mesh.triangles.size();
    w.text("$Elements\n");
    w.put(Size(nm + np));
    w.put(Size(ne));
    w.put(Size(ne > 0 ? 1 : 0));
    w.put(Size(ne));
    Size tag = 1;
    for (std::size_t i = 0; i < nm; ++i) {
      w.put(Int(3));
      w.put(Int(i + 1));
      w.put(Int(4));
      w.put(Size(L.tet_start[i + 1] - L.tet_start[i]));
      for (std::size_t k = L.tet_start[i]; k < L.tet_start[i + 1]; ++k) {
        w.put(tag++);
        for (auto v : mesh.tetrahedra[L.tet_of[k]]) w.put(Size(v) + 1);
      }
    }
    for (std::size_t j = 0; j < np; ++j) {
      w.put(Int(2));
      w.put(Int(j + 1));
      w.put(Int(2));
      w.put(Size(L.tri_start[j + 1] - L.tri_start[j]));
      for (std::size_t k = L.tri_start[j]; k < L.tri_start[j + 1]; ++k) {
        w.put(tag++);
        for (auto v : mesh.triangles[L.tri_of[k]]) w.put(Size(v) + 1);
      }
    }
    w.text("\n$EndElements\n");
  }
  return static_cast<bool>(os);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3

namespace IO {

/// Writes `mesh` as a Gmsh MSH 4.1 binary file (`$MeshFormat` `4.1 1 8`,
/// then the int 1 that tells the byte order: the host's): the same sections,
/// groups, entities, tags and element order as the ASCII write_GMSH() above,
/// with the binary layout of the format: `$PhysicalNames` stays text;
/// `$Entities`, `$Nodes` and `$Elements` hold `size_t` (8-byte) counts and
/// tags, `int` (4-byte) entity tags, dimensions and types, and `double`
/// coordinates and boxes. Returns false, writing nothing, if the mesh arrays
/// have inconsistent sizes, and false if the stream fails.
///
/// Named parameter `CGAL::parameters::threads = n` (0, the default: all
/// hardware threads): the threads that group the elements and compute the
/// boxes; the bytes do not depend on `n`.
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_GMSH_binary(std::ostream& os, const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...), [&] { return LI::write_gmsh_binary(os, mesh); });
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_GMSH_H
