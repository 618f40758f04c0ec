// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Interface surfaces of CGAL::Cleaved_mesh_3 as OFF files, one per material
// pair. See doc/io_formats.md.

#ifndef CGAL_IO_WRITE_SURFACES_H
#define CGAL_IO_WRITE_SURFACES_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

namespace CGAL {

namespace Lattice_cleaving_3 {
namespace internal {

/// write_interface_surface_OFF() on the threads of the enclosing arena.
template <class K>
bool write_interface_surface_off(std::ostream& os, const Cleaved_mesh_3<K>& mesh, std::int32_t a,
                                 std::int32_t b) {
  constexpr std::int32_t outside = Cleaved_mesh_3<K>::outside_material;
  std::int32_t from = std::min(a, b), into = std::max(a, b);
  if (from == outside) std::swap(from, into);  // boundary: normal from the material to the outside
  std::vector<std::uint32_t> used;
  std::vector<std::array<std::uint32_t, 3>> faces;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& ab = mesh.triangle_materials[i];
    auto f = mesh.triangles[i];
    if (ab[0] == from && ab[1] == into) {
    } else if (ab[0] == into && ab[1] == from) {
      std::swap(f[1], f[2]);
    } else {
      continue;
    }
    faces.push_back(f);
    used.insert(used.end(), f.begin(), f.end());
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  {
    Medit_writer w(os);
    w.text("OFF\n");
    w.integer(used.size());
    w.put(' ');
    w.integer(faces.size());
    w.text(" 0\n");
    w.chunks(used.size(), [&](std::size_t begin, std::size_t end, Text_buffer& out) {
      for (std::size_t i = begin; i < end; ++i) {
        out.point(mesh.points[used[i]]);
        out.put('\n');
      }
    });
    w.chunks(faces.size(), [&](std::size_t begin, std::size_t end, Text_buffer& out) {
      for (std::size_t i = begin; i < end; ++i) {
        out.put('3');
        for (auto v : faces[i]) {
          out.put(' ');
          out.integer(std::lower_bound(used.begin(), used.end(), v) - used.begin());
        }
        out.put('\n');
      }
    });
  }
  return static_cast<bool>(os);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3

namespace IO {

/// The unordered material pairs `{a, b}` (a < b, the outside -1 first) of
/// the mesh's triangles, ascending: one surface per pair.
template <class K>
std::vector<std::array<std::int32_t, 2>> interface_material_pairs(const Cleaved_mesh_3<K>& mesh) {
  return Lattice_cleaving_3::internal::medit_patches(mesh.triangle_materials);
}

/// File name of the surface between materials `a` and `b` (any order):
/// `surface_A_B.off` with `A < B`, or `surface_M_outside.off` on the domain
/// boundary.
inline std::string interface_surface_file_name(std::int32_t a, std::int32_t b) {
  const std::int32_t lo = std::min(a, b), hi = std::max(a, b);
  if (lo == -1) return "surface_" + std::to_string(hi) + "_outside.off";
  return "surface_" + std::to_string(lo) + "_" + std::to_string(hi) + ".off";
}

/// Writes the triangles between materials `a` and `b` (any order; -1 is the
/// outside) as an ASCII OFF surface with its own vertex numbering (vertices
/// in increasing mesh index order). Orientation: every normal points from
/// the smaller label into the larger, and from the material into the
/// outside for a boundary surface (outward). Returns false if the stream fails.
/// Named parameter `CGAL::parameters::threads = n` (0, the default: all
/// hardware threads) formats the numbers on `n` threads; the bytes do not
/// depend on `n`.
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_interface_surface_OFF(std::ostream& os, const Cleaved_mesh_3<K>& mesh, std::int32_t a,
                                 std::int32_t b, const NamedParameters&... np) {
  if (mesh.triangle_materials.size() != mesh.triangles.size()) return false;
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...),
                              [&] { return LI::write_interface_surface_off(os, mesh, a, b); });
}

/// Writes one OFF file per material pair of the mesh's triangles into the
/// directory `dir` (created if missing), named by
/// interface_surface_file_name(), each atomically
/// (Lattice_cleaving_3::IO::write_file_atomically). Returns the paths
/// written. Throws std::runtime_error naming the file or directory on failure.
/// Named parameter `threads` as for write_interface_surface_OFF().
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
std::vector<std::string> write_interface_surfaces(const std::string& dir, const Cleaved_mesh_3<K>& mesh,
                                                  const NamedParameters&... np) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error("cannot create the directory '" + dir + "'" +
                             (ec ? ": " + ec.message() : std::string()));
  std::vector<std::string> written;
  for (const auto& ab : interface_material_pairs(mesh)) {
    const std::string path =
        (std::filesystem::path(dir) / interface_surface_file_name(ab[0], ab[1])).string();
    Lattice_cleaving_3::IO::write_file_atomically(path, [&](std::ostream& os) {
      if (!write_interface_surface_OFF(os, mesh, ab[0], ab[1], np...))
        throw std::runtime_error("cannot write '" + path + "'");
    });
    written.push_back(path);
  }
  return written;
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_SURFACES_H
