// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Medit (.mesh, ASCII) output of CGAL::Cleaved_mesh_3. The readers
// (read_MEDIT, .mesh and .meshb) are in <CGAL/IO/read_medit.h>, which this
// header includes.
// The file layout and the reference numbers are documented in
// doc/user_manual.md, section "Medit files".

#ifndef CGAL_IO_WRITE_CLEAVED_MESH_3_H
#define CGAL_IO_WRITE_CLEAVED_MESH_3_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/parallel_output.h>
#include <CGAL/Lattice_cleaving_3/mesh_faces.h>
#include <CGAL/number_utils.h>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <istream>
#include <iterator>
#include <limits>
#include <locale>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Buffered, locale-independent text output: numbers go through
/// std::to_chars, which ignores the global and the stream locale.
class Medit_writer {
 public:
  explicit Medit_writer(std::ostream& os) : os_(os), exceptions_(std::uncaught_exceptions()) {
    buffer_.reserve(capacity + 64);
  }
  Medit_writer(const Medit_writer&) = delete;
  Medit_writer& operator=(const Medit_writer&) = delete;
  // Flushes, unless an exception (say, from a stream that throws) is being
  // propagated: then the stream is left as it is and nothing else is thrown.
  ~Medit_writer() noexcept(false) {
    if (std::uncaught_exceptions() == exceptions_) flush();
  }

  void text(const char* s) {
    buffer_.text(s);
    maybe_flush();
  }
  // The numbers are formatted by Text_buffer, as in the parallel chunks.
  template <class Int>
  void integer(Int v) {
    buffer_.integer(v);
  }
  void real(double v) { buffer_.real(v); }
  /// The three coordinates of a point, separated by spaces (no newline).
  template <class Point>
  void point(const Point& p) {
    buffer_.point(p);
    maybe_flush();
  }

  void put(char c) {
    buffer_.put(c);
    maybe_flush();
  }
  void flush() {
    const std::string& s = buffer_.str();
    if (!s.empty()) os_.write(s.data(), static_cast<std::streamsize>(s.size()));
    buffer_.clear();
  }
  /// Text formatted elsewhere (a chunk of write_chunks_in_order()), after
  /// what is buffered.
  void write(const std::string& s) {
    if (s.size() < capacity / 8 && buffer_.size() + s.size() < capacity) {
      buffer_.text(s);
      return;
    }
    flush();  // a large chunk goes to the stream without a copy
    os_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  /// Elements [0, n) formatted by `format(begin, end, Text_buffer&)` in
  /// parallel chunks and written in order (write_chunks_in_order()).
  template <class Format>
  void chunks(std::size_t n, Format&& format) {
    write_chunks_in_order(n, output_grain, std::forward<Format>(format),
                          [this](const std::string& s) { write(s); });
  }

 private:
  static constexpr std::size_t capacity = 1 << 20;
  void maybe_flush() {
    if (buffer_.size() >= capacity) flush();
  }
  std::ostream& os_;
  Text_buffer buffer_;
  int exceptions_;
};

/// Sorted list of the unordered material pairs of the triangles; patch id of
/// a pair = 1 + its position.
template <class Pairs>
std::vector<std::array<std::int32_t, 2>> medit_patches(const Pairs& triangle_materials) {
  std::vector<std::array<std::int32_t, 2>> patches;
  patches.reserve(triangle_materials.size());
  for (const auto& ab : triangle_materials)
    patches.push_back({std::min(ab[0], ab[1]), std::max(ab[0], ab[1])});
  // Equal pairs are indistinguishable: the sorted list is the same for any
  // sort, the parallel one included.
  tbb::parallel_sort(patches.begin(), patches.end());
  patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  return patches;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3

namespace IO {

/// Writes `mesh` as an ASCII medit file (see doc/user_manual.md):
/// `Vertices` (reference 0), `Tetrahedra` (reference = material label),
/// `Triangles` (each interface and boundary triangle once, in the mesh's
/// vertex order; reference = 1-based patch id of the unordered material
/// pair, patches numbered in increasing pair order, the pair table written
/// as `# patch ID = materials A B` comments). Coordinates have
/// `max_digits10` significant digits and do not depend on any locale.
/// Returns false, writing nothing, if the mesh arrays have inconsistent
/// sizes, and false if the stream fails.
///
/// Named parameter: `CGAL::parameters::threads = n` (0, the default: all
/// hardware threads) formats the numbers on `n` threads; the bytes written
/// do not depend on `n` (doc/io_formats.md, section "Threads").
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_MEDIT(std::ostream& os, const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  if (mesh.materials.size() != mesh.tetrahedra.size() ||
      mesh.triangle_materials.size() != mesh.triangles.size())
    return false;
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...), [&] {
    const auto patches = LI::medit_patches(mesh.triangle_materials);
    {
      LI::Medit_writer w(os);
      w.text("MeshVersionFormatted 1\nDimension 3\n");
      w.text("# Written by Lattice Cleaving 3. Tetrahedra ref = material label.\n");
      w.text("# Triangles ref = patch id of the unordered material pair (-1 = outside):\n");
      for (std::size_t i = 0; i < patches.size(); ++i) {
        w.text("# patch ");
        w.integer(i + 1);
        w.text(" = materials ");
        w.integer(patches[i][0]);
        w.put(' ');
        w.integer(patches[i][1]);
        w.put('\n');
      }
      w.text("Vertices\n");
      w.integer(mesh.points.size());
      w.put('\n');
      w.chunks(mesh.points.size(), [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t i = b; i < e; ++i) {
          out.point(mesh.points[i]);
          out.text(" 0\n");
        }
      });
      w.text("Tetrahedra\n");
      w.integer(mesh.tetrahedra.size());
      w.put('\n');
      w.chunks(mesh.tetrahedra.size(), [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t t = b; t < e; ++t) {
          for (auto v : mesh.tetrahedra[t]) {
            out.integer(std::uint64_t(v) + 1);
            out.put(' ');
          }
          out.integer(mesh.materials[t]);
          out.put('\n');
        }
      });
      w.text("Triangles\n");
      w.integer(mesh.triangles.size());
      w.put('\n');
      w.chunks(mesh.triangles.size(), [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t i = b; i < e; ++i) {
          for (auto v : mesh.triangles[i]) {
            out.integer(std::uint64_t(v) + 1);
            out.put(' ');
          }
          const auto& ab = mesh.triangle_materials[i];
          const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
          out.integer(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin() + 1);
          out.put('\n');
        }
      });
      w.text("End\n");
    }
    return static_cast<bool>(os);
  });
}

}  // namespace IO
}  // namespace CGAL

// read_MEDIT() used to be declared here: kept available for existing includes.
#include <CGAL/IO/read_medit.h>

#endif  // CGAL_IO_WRITE_CLEAVED_MESH_3_H
