// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Medit binary (.meshb, the libMeshb / GMF format) output of
// CGAL::Cleaved_mesh_3: the same sections and references as the ASCII
// write_MEDIT(). See doc/io_formats.md.

#ifndef CGAL_IO_WRITE_MESHB_H
#define CGAL_IO_WRITE_MESHB_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/binary_output.h>
#include <CGAL/Lattice_cleaving_3/IO/parallel_output.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <type_traits>

namespace CGAL {
namespace IO {

/// Writes `mesh` as a binary medit file (libMeshb's GMF format, file
/// version `version`, 2 or 3):
///
/// - the words `1` (int32, tells readers the byte order: the host's) and
///   `version` (int32);
/// - keywords `Dimension` (3), `Vertices` (x y z float64, ref int32 = 0),
///   `Tetrahedra` (four 1-based int32 vertex indices, ref = material label),
///   `Triangles` (three indices, ref = the 1-based patch id of the unordered
///   material pair, exactly as write_MEDIT() numbers them: pairs sorted
///   ascending), `End`. Each keyword is its int32 code (3, 4, 8, 6, 54)
///   followed by the absolute file offset of the next keyword (int32 in
///   version 2, int64 in version 3; 0 after `End`) and, for element
///   keywords, the int32 number of entries.
///
/// Version 3 (the default) differs from version 2 only by its 64-bit
/// offsets, so its files may exceed 2 GiB; version 2 is for old readers and
/// fails (returns false, nothing written) when the file would reach 2 GiB.
/// Both keep float64 coordinates (version 1 would round them to float32 and
/// could flip tetrahedra). The patch table of the ASCII file's comments has
/// no place in the binary format: the pairs follow from the tetrahedra on
/// both sides of each triangle (read_MEDIT() recomputes them so).
///
/// Returns false, writing nothing, if the mesh arrays have inconsistent
/// sizes, `version` is not 2 or 3, or a count does not fit in int32; false
/// if the stream fails.
///
/// Named parameter `CGAL::parameters::threads = n` (0, the default: all
/// hardware threads) converts the numbers on `n` threads; the bytes do not
/// depend on `n`.
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_MESHB(std::ostream& os, const Cleaved_mesh_3<K>& mesh, int version, const NamedParameters&... np) {
  if (mesh.materials.size() != mesh.tetrahedra.size() ||
      mesh.triangle_materials.size() != mesh.triangles.size())
    return false;
  if (version != 2 && version != 3) return false;
  const std::uint64_t int32_max = std::uint64_t(std::numeric_limits<std::int32_t>::max());
  const std::uint64_t nv = mesh.points.size(), nt = mesh.tetrahedra.size(), nf = mesh.triangles.size();
  if (nv > int32_max || nt > int32_max || nf > int32_max) return false;

  const std::uint64_t pos_size = version >= 3 ? 8 : 4;
  const std::uint64_t keyword = 4 + pos_size;  // code + next position
  // Offsets of the keywords, from the sizes (nothing is seeked).
  const std::uint64_t dimension_at = 8;
  const std::uint64_t vertices_at = dimension_at + keyword + 4;
  const std::uint64_t tetrahedra_at = vertices_at + keyword + 4 + nv * (3 * 8 + 4);
  const std::uint64_t triangles_at = tetrahedra_at + keyword + 4 + nt * (5 * 4);
  const std::uint64_t end_at = triangles_at + keyword + 4 + nf * (4 * 4);
  const std::uint64_t file_size = end_at + keyword;
  if (version == 2 && file_size > int32_max) return false;

  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...), [&] {
    const auto patches = LI::medit_patches(mesh.triangle_materials);
    {
      Lattice_cleaving_3::IO::internal::Binary_writer w(os);
      auto chunks = [&](std::size_t n, auto&& format) {
        LI::write_chunks_in_order(n, 4 * LI::output_grain, format,
                                  [&](const std::string& bytes) { w.bytes(bytes.data(), bytes.size()); });
      };
      auto header = [&](std::int32_t code, std::uint64_t next) {
        w.put(code);
        if (version >= 3)
          w.put(std::int64_t(next));
        else
          w.put(std::int32_t(next));
      };
      w.put(std::int32_t(1));
      w.put(std::int32_t(version));
      header(3, vertices_at);  // Dimension
      w.put(std::int32_t(3));
      header(4, tetrahedra_at);  // Vertices
      w.put(std::int32_t(nv));
      chunks(nv, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        char* p = out.extend((e - b) * (3 * 8 + 4));
        for (std::size_t i = b; i < e; ++i) {
          const auto& q = mesh.points[i];
          p = LI::put_raw(p, double(CGAL::to_double(q.x())));
          p = LI::put_raw(p, double(CGAL::to_double(q.y())));
          p = LI::put_raw(p, double(CGAL::to_double(q.z())));
          p = LI::put_raw(p, std::int32_t(0));
        }
      });
      header(8, triangles_at);  // Tetrahedra
      w.put(std::int32_t(nt));
      chunks(nt, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        char* p = out.extend((e - b) * 5 * 4);
        for (std::size_t t = b; t < e; ++t) {
          for (auto v : mesh.tetrahedra[t]) p = LI::put_raw(p, std::int32_t(v + 1));
          p = LI::put_raw(p, std::int32_t(mesh.materials[t]));
        }
      });
      header(6, end_at);  // Triangles
      w.put(std::int32_t(nf));
      chunks(nf, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        char* p = out.extend((e - b) * 4 * 4);
        for (std::size_t i = b; i < e; ++i) {
          for (auto v : mesh.triangles[i]) p = LI::put_raw(p, std::int32_t(v + 1));
          const auto& ab = mesh.triangle_materials[i];
          const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
          p = LI::put_raw(
              p, std::int32_t(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin() + 1));
        }
      });
      header(54, 0);  // End
      CGAL_assertion(w.position() == file_size);
    }
    return static_cast<bool>(os);
  });
}

/// write_MESHB(os, mesh, 3, np...): version 3.
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_MESHB(std::ostream& os, const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  return write_MESHB(os, mesh, 3, np...);
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_MESHB_H
