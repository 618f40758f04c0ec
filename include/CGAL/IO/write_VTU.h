// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// VTK XML unstructured grid (.vtu) output of CGAL::Cleaved_mesh_3: ASCII,
// or appended binary data (raw or zlib-compressed); the tetrahedra, and the
// interface triangles in a second grid, tied together by a multiblock .vtm.
// Readable by ParaView, VTK and meshio. See doc/io_formats.md.

#ifndef CGAL_IO_WRITE_VTU_H
#define CGAL_IO_WRITE_VTU_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/binary_output.h>
#include <CGAL/Lattice_cleaving_3/IO/mesh_file_formats.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <exception>
#include <limits>
#include <ostream>
#include <string>
#include <thread>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// One DataArray of a VTU piece: its section (`Points`, `Cells`,
/// `PointData`, `CellData`), VTK type, name, components, number of values,
/// `emit(sink)`, which gives the values one by one to `sink.put()`, and
/// whether it holds indices (stored uncompressed by VTU_encoding::zlib_fast).
template <class Emit>
struct Vtu_array {
  const char* section;
  const char* type;
  std::string name;
  int components;
  std::uint64_t values;
  Emit emit;
  bool indices;
};

template <class T>
constexpr const char* vtk_type_name() {
  if (std::is_same<T, double>::value) return "Float64";
  if (std::is_same<T, std::int64_t>::value) return "Int64";
  if (std::is_same<T, std::int32_t>::value) return "Int32";
  if (std::is_same<T, std::uint8_t>::value) return "UInt8";
  return "unknown";
}

template <class T, class Emit>
Vtu_array<Emit> vtu_array(const char* section, std::string name, int components, std::uint64_t values,
                          Emit emit, bool indices = false) {
  return {section, vtk_type_name<T>(), std::move(name), components, values, std::move(emit), indices};
}

/// The `offsets` (index type `I`, stored uncompressed by zlib_fast) and
/// `types` (UInt8) arrays of `cells` cells of `nodes` nodes each, all of VTK
/// cell type `cell_type` (10 tetrahedron, 5 triangle).
template <class I>
auto vtu_cell_offsets_and_types(std::uint64_t cells, std::uint64_t nodes, std::uint8_t cell_type) {
  auto offsets = vtu_array<I>(
      "Cells", "offsets", 1, cells,
      [cells, nodes](auto& s) {
        for (std::uint64_t c = 0; c < cells; ++c) s.put(I(nodes * (c + 1)));
      },
      true);
  auto types = vtu_array<std::uint8_t>("Cells", "types", 1, cells, [cells, cell_type](auto& s) {
    for (std::uint64_t c = 0; c < cells; ++c) s.put(cell_type);
  });
  return std::make_pair(std::move(offsets), std::move(types));
}

inline std::size_t vtk_type_size(const char* type) {
  const std::string t = type;
  return t == "Float64" || t == "Int64" ? 8 : t == "Int32" ? 4 : 1;
}

/// The values of one data array, for its inline ASCII text: doubles, or
/// integers (UInt8 as a number).
class Vtu_value_collector {
 public:
  struct Value {
    bool is_real;
    double real;
    long long integer;
  };
  void reserve(std::uint64_t n) { values_.reserve(std::size_t(n)); }
  void put(double v) { values_.push_back({true, v, 0}); }
  void put(std::uint8_t v) { values_.push_back({false, 0.0, static_cast<long long>(unsigned(v))}); }
  template <class Int>
  void put(Int v) {
    static_assert(std::is_integral<Int>::value, "numbers only");
    values_.push_back({false, 0.0, static_cast<long long>(v)});
  }
  const std::vector<Value>& values() const { return values_; }

 private:
  std::vector<Value> values_;
};

/// The ASCII text of `values`: numbers separated by spaces, `per_line` per
/// line, a newline after the last; in parallel chunks written in order.
inline void write_vtu_ascii_values(Medit_writer& w, const Vtu_value_collector& collected,
                                   std::uint64_t per_line) {
  const auto& v = collected.values();
  const std::size_t n = v.size();
  w.chunks(n, [&](std::size_t b, std::size_t e, Text_buffer& out) {
    for (std::size_t k = b; k < e; ++k) {
      if (v[k].is_real)
        out.real(v[k].real);
      else
        out.integer(v[k].integer);
      out.put((k + 1) % per_line == 0 ? '\n' : ' ');
    }
  });
  if (n % per_line != 0) w.put('\n');
}

/// Writes one VTK XML UnstructuredGrid piece made of `arrays` (grouped by
/// section in the order given): inline ASCII, or appended raw or
/// zlib-compressed binary data (`header_type="UInt64"`, host byte order);
/// zlib_fast stores the arrays marked `indices` in uncompressed zlib blocks.
template <class... Emit>
bool write_vtu_piece(std::ostream& os, const std::string& comment, std::uint64_t points, std::uint64_t cells,
                     const std::string& cell_scalars, CGAL::IO::VTU_encoding encoding, int level,
                     unsigned threads, Vtu_array<Emit>&... arrays) {
  using CGAL::IO::VTU_encoding;
  using Lattice_cleaving_3::IO::internal::Binary_writer;
  using Lattice_cleaving_3::IO::internal::Stored_zlib_block_writer;
  using Lattice_cleaving_3::IO::internal::Zlib_block_compressor;
  const int format = encoding == VTU_encoding::ascii ? 0 : encoding == VTU_encoding::raw ? 1 : 2;
  constexpr std::size_t n = sizeof...(Emit);
  const char* sections[n] = {arrays.section...};
  const bool stored[n] = {(encoding == VTU_encoding::zlib_fast && arrays.indices)...};
  const std::uint64_t bytes[n] = {arrays.values * vtk_type_size(arrays.type)...};
  // zlib_fast: the largest compressed array is appended last (its offset is
  // the sum of the others' sizes; VTK and meshio find every array by its
  // offset); with threads, a second thread compresses it while the others
  // are written. The layout, hence the bytes, do not depend on the number
  // of threads (one thread compresses it after the others).
  std::size_t deferred = n;  // none
  if (encoding == VTU_encoding::zlib_fast) {
    std::uint64_t largest = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!stored[i] && bytes[i] > largest) {
        largest = bytes[i];
        deferred = i;
      }
  }
  // zlib: the other compressed arrays are compressed first, since the
  // header gives the offsets (a stored array's size follows from its length).
  std::vector<std::vector<unsigned char>> blobs(n);
  // The deferred array is compressed by a worker from the start, alongside
  // the compression of the others and the writing; its emit() reads only
  // the data of that array, which nothing else touches meanwhile. Joined on
  // every path.
  struct Joiner {
    std::thread thread;
    ~Joiner() {
      if (thread.joinable()) thread.join();
    }
  } worker;
  std::exception_ptr worker_error;
  if (format == 2 && deferred < n && threads > 1) {
    std::size_t index = 0;
    auto launch = [&](auto& a) {
      if (index++ != deferred) return;
      worker.thread = std::thread([&a, &blobs, &worker_error, deferred, level] {
        try {
          Zlib_block_compressor z(level, std::size_t(1) << 20, 1);
          a.emit(z);
          blobs[deferred] = z.finish();
        } catch (...) {
          worker_error = std::current_exception();
        }
      });
    };
    (launch(arrays), ...);
  }
  std::uint64_t offsets[n] = {0};
  if (format == 2) {
    std::uint64_t size[n] = {0};
    std::size_t index = 0;
    auto compress = [&](auto& a) {
      const std::size_t i = index++;
      if (stored[i]) {
        size[i] = Stored_zlib_block_writer::encoded_size(bytes[i]);
      } else if (i != deferred) {
        Zlib_block_compressor z(level, std::size_t(1) << 20, threads);
        a.emit(z);
        blobs[i] = z.finish();
        size[i] = blobs[i].size();
      }
    };
    (compress(arrays), ...);
    std::uint64_t at = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (i != deferred) {
        offsets[i] = at;
        at += size[i];
      }
    if (deferred < n) offsets[deferred] = at;
  } else if (format == 1) {
    for (std::size_t i = 0; i + 1 < n; ++i) offsets[i + 1] = offsets[i] + 8 + bytes[i];
  }
  const bool little = Lattice_cleaving_3::IO::internal::host_is_little_endian();
  {
    Medit_writer w(os);
    w.text("<?xml version=\"1.0\"?>\n<!-- ");
    w.text(comment.c_str());
    w.text(" -->\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"");
    w.text(format == 0 || little ? "LittleEndian" : "BigEndian");
    w.text("\" header_type=\"UInt64\"");
    if (format == 2) w.text(" compressor=\"vtkZLibDataCompressor\"");
    w.text(">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"");
    w.integer(points);
    w.text("\" NumberOfCells=\"");
    w.integer(cells);
    w.text("\">\n");
    std::size_t index = 0;
    auto element = [&](auto& a) {
      const std::size_t i = index++;
      if (i == 0 || std::string(sections[i - 1]) != a.section) {
        w.text("      <");
        w.text(a.section);
        if (std::string(a.section) == "CellData" && !cell_scalars.empty()) {
          w.text(" Scalars=\"");
          w.text(cell_scalars.c_str());
          w.put('"');
        }
        w.text(">\n");
      }
      w.text("        <DataArray type=\"");
      w.text(a.type);
      w.text("\" Name=\"");
      w.text(a.name.c_str());
      w.put('"');
      if (a.components != 1) {
        w.text(" NumberOfComponents=\"");
        w.integer(a.components);
        w.put('"');
      }
      if (format == 0) {
        w.text(" format=\"ascii\">\n");
        // The values are collected, then formatted in parallel chunks written
        // in order: the same text for any number of threads.
        Vtu_value_collector values;
        values.reserve(a.values);
        a.emit(values);
        write_vtu_ascii_values(w, values, a.components == 1 ? 16 : std::uint64_t(a.components));
        w.text("        </DataArray>\n");
      } else {
        w.text(" format=\"appended\" offset=\"");
        w.integer(offsets[i]);
        w.text("\"/>\n");
      }
      if (i + 1 == n || std::string(sections[i + 1]) != a.section) {
        w.text("      </");
        w.text(a.section);
        w.text(">\n");
      }
    };
    (element(arrays), ...);
    w.text("    </Piece>\n  </UnstructuredGrid>\n");
    if (format != 0) w.text("  <AppendedData encoding=\"raw\">\n   _");
    w.flush();
  }
  if (format == 2) {
    Binary_writer b(os);
    std::size_t index = 0;
    auto append = [&](auto& a) {
      const std::size_t i = index++;
      if (i == deferred) return;
      if (!stored[i]) {
        b.bytes(blobs[i].data(), blobs[i].size());
        std::vector<unsigned char>().swap(blobs[i]);
        return;
      }
      Stored_zlib_block_writer z(b, bytes[i]);
      a.emit(z);
      z.finish();
    };
    (append(arrays), ...);
    if (worker.thread.joinable()) {
      worker.thread.join();
    } else if (deferred < n) {
      std::size_t index = 0;
      auto compress_deferred = [&](auto& a) {
        if (index++ != deferred) return;
        Zlib_block_compressor z(level, std::size_t(1) << 20, 1);
        a.emit(z);
        blobs[deferred] = z.finish();
      };
      (compress_deferred(arrays), ...);
    }
    if (worker_error) std::rethrow_exception(worker_error);
    if (deferred < n) b.bytes(blobs[deferred].data(), blobs[deferred].size());
  } else if (format == 1) {
    Binary_writer b(os);
    auto raw = [&](auto& a) {
      b.put(std::uint64_t(a.values * vtk_type_size(a.type)));
      a.emit(b);
    };
    (raw(arrays), ...);
  }
  if (format != 0) os << "\n  </AppendedData>\n";
  os << "</VTKFile>\n";
  return static_cast<bool>(os);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3

namespace IO {

/// Writes `mesh` as a VTK XML UnstructuredGrid with `format="ascii"` data
/// arrays: `Points` (Float64, 17 significant digits), the tetrahedra
/// (VTK_TETRA = 10, Int64 connectivity and offsets, in the mesh's positive
/// vertex order, which is also VTK's), and the cell data array
/// `material` (Int32, the material label of each tetrahedron). Interface
/// triangles are not written (see write_interface_surfaces()).
/// Locale-independent. Returns false, writing nothing, if the mesh arrays
/// have inconsistent sizes, and false if the stream fails. Named parameter
/// `CGAL::parameters::threads = n` (0, the default: all hardware threads)
/// formats the numbers on `n` threads; the bytes do not depend on `n`.
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_VTU(std::ostream& os, const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  if (mesh.materials.size() != mesh.tetrahedra.size()) return false;
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...), [&] {
    {
      LI::Medit_writer w(os);
      const std::size_t nt = mesh.tetrahedra.size();
      w.text("<?xml version=\"1.0\"?>\n");
      w.text("<!-- Written by Lattice Cleaving 3. CellData \"material\" = material label. -->\n");
      w.text(
          "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
          "header_type=\"UInt64\">\n");
      w.text("  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"");
      w.integer(mesh.points.size());
      w.text("\" NumberOfCells=\"");
      w.integer(nt);
      w.text("\">\n      <Points>\n");
      w.text(
          "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
          "format=\"ascii\">\n");
      w.chunks(mesh.points.size(), [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t i = b; i < e; ++i) {
          out.point(mesh.points[i]);
          out.put('\n');
        }
      });
      w.text("        </DataArray>\n      </Points>\n      <Cells>\n");
      w.text("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
      w.chunks(nt, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t i = b; i < e; ++i) {
          const auto& t = mesh.tetrahedra[i];
          out.integer(t[0]);
          out.put(' ');
          out.integer(t[1]);
          out.put(' ');
          out.integer(t[2]);
          out.put(' ');
          out.integer(t[3]);
          out.put('\n');
        }
      });
      w.text("        </DataArray>\n");
      w.text("        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
      w.chunks(nt, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t t = b; t < e; ++t) {
          out.integer(std::uint64_t(4) * (t + 1));
          out.put((t % 16 == 15 || t + 1 == nt) ? '\n' : ' ');
        }
      });
      w.text("        </DataArray>\n");
      w.text("        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
      w.chunks(nt, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t t = b; t < e; ++t) out.text((t % 32 == 31 || t + 1 == nt) ? "10\n" : "10 ");
      });
      w.text("        </DataArray>\n      </Cells>\n");
      w.text("      <CellData Scalars=\"material\">\n");
      w.text("        <DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n");
      w.chunks(nt, [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t t = b; t < e; ++t) {
          out.integer(mesh.materials[t]);
          out.put((t % 16 == 15 || t + 1 == nt) ? '\n' : ' ');
        }
      });
      w.text("        </DataArray>\n      </CellData>\n");
      w.text("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    }
    return static_cast<bool>(os);
  });
}

// VTU_encoding (ascii, raw, zlib, zlib_fast): <CGAL/Lattice_cleaving_3/IO/mesh_file_formats.h>.

/// Writes `mesh` as a VTK XML UnstructuredGrid with the given encoding:
/// `VTU_encoding::ascii` is write_VTU(os, mesh) above. The binary encodings
/// hold the same arrays with the narrowest exact types: `Points` Float64,
/// `connectivity` and `offsets` Int32 (Int64 only when an index or offset
/// exceeds 2^31 - 1), `types` UInt8 (10), CellData `material` Int32.
/// `zlib_level` (1 fastest .. 9 smallest) applies to `VTU_encoding::zlib`,
/// whose 1 MiB blocks are compressed by `threads` threads (the bytes do not
/// depend on it), and to the arrays `VTU_encoding::zlib_fast` compresses
/// (Points, types, material; connectivity and offsets are stored; the
/// Points are appended last, and with `threads > 1` compressed by a worker
/// thread while the rest is written).
/// Returns false, writing nothing, if the mesh arrays have inconsistent
/// sizes, and false if the stream fails.
template <class K>
bool write_VTU(std::ostream& os, const Cleaved_mesh_3<K>& mesh, VTU_encoding encoding, int zlib_level = 1,
               unsigned threads = 1) {
  if (encoding == VTU_encoding::ascii) return write_VTU(os, mesh, CGAL::parameters::threads = threads);
  if (mesh.materials.size() != mesh.tetrahedra.size()) return false;
  namespace LI = Lattice_cleaving_3::internal;
  const std::uint64_t nv = mesh.points.size(), nt = mesh.tetrahedra.size();
  const std::uint64_t int32_max = std::uint64_t(std::numeric_limits<std::int32_t>::max());
  const bool wide = nv > int32_max || 4 * nt > int32_max;
  auto go = [&](auto index_type) {
    using I = decltype(index_type);
    auto points = LI::vtu_array<double>("Points", "Points", 3, 3 * nv, [&](auto& s) {
      for (const auto& p : mesh.points) {
        s.put(double(CGAL::to_double(p.x())));
        s.put(double(CGAL::to_double(p.y())));
        s.put(double(CGAL::to_double(p.z())));
      }
    });
    auto connectivity = LI::vtu_array<I>(
        "Cells", "connectivity", 1, 4 * nt,
        [&](auto& s) {
          for (const auto& t : mesh.tetrahedra)
            for (auto v : t) s.put(I(v));
        },
        true);
    auto [offsets, types] = LI::vtu_cell_offsets_and_types<I>(nt, 4, 10);  // VTK_TETRA
    auto material = LI::vtu_array<std::int32_t>("CellData", "material", 1, nt, [&](auto& s) {
      for (auto m : mesh.materials) s.put(std::int32_t(m));
    });
    return LI::write_vtu_piece(os, "Written by Lattice Cleaving 3. CellData \"material\" = material label.",
                               nv, nt, "material", encoding, zlib_level, threads, points, connectivity,
                               offsets, types, material);
  };
  return wide ? go(std::int64_t()) : go(std::int32_t());
}

/// Writes the interface and boundary triangles of `mesh` as a VTK XML
/// UnstructuredGrid of triangles (VTK_TRIANGLE = 5), in the given encoding:
/// `Points` are the mesh vertices the triangles use (increasing mesh index
/// order), PointData `vertex` their 0-based index in the mesh (and in the
/// tetrahedra's .vtu); each triangle in the mesh's vertex order, so its
/// normal points from `a` into `b` of CellData `materials` (Int32, 2
/// components: the stored pair `a b`, -1 = outside), and CellData
/// `interface` (Int32), the 1-based patch id of the unordered pair, numbered
/// as the medit triangle references. Returns false, writing nothing, if the
/// triangle arrays have inconsistent sizes, and false if the stream fails.
template <class K>
bool write_VTU_interfaces(std::ostream& os, const Cleaved_mesh_3<K>& mesh,
                          VTU_encoding encoding = VTU_encoding::ascii, int zlib_level = 1,
                          unsigned threads = 1) {
  if (mesh.triangle_materials.size() != mesh.triangles.size()) return false;
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(threads, [&] {
    const auto patches = LI::medit_patches(mesh.triangle_materials);
    const std::uint64_t nf = mesh.triangles.size();
    std::vector<std::uint32_t> used;
    used.reserve(3 * mesh.triangles.size());
    for (const auto& f : mesh.triangles) used.insert(used.end(), f.begin(), f.end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    for (auto v : used)
      if (v >= mesh.points.size()) return false;
    std::vector<std::uint32_t> local(used.empty() ? 0 : std::size_t(used.back()) + 1, 0);
    for (std::size_t i = 0; i < used.size(); ++i) local[used[i]] = std::uint32_t(i);
    const std::uint64_t nv = used.size();
    const std::uint64_t int32_max = std::uint64_t(std::numeric_limits<std::int32_t>::max());
    const bool wide = mesh.points.size() > int32_max || 3 * nf > int32_max;
    auto go = [&](auto index_type) {
      using I = decltype(index_type);
      auto points = LI::vtu_array<double>("Points", "Points", 3, 3 * nv, [&](auto& s) {
        for (auto v : used) {
          const auto& p = mesh.points[v];
          s.put(double(CGAL::to_double(p.x())));
          s.put(double(CGAL::to_double(p.y())));
          s.put(double(CGAL::to_double(p.z())));
        }
      });
      auto vertex = LI::vtu_array<I>(
          "PointData", "vertex", 1, nv,
          [&](auto& s) {
            for (auto v : used) s.put(I(v));
          },
          true);
      auto connectivity = LI::vtu_array<I>(
          "Cells", "connectivity", 1, 3 * nf,
          [&](auto& s) {
            for (const auto& f : mesh.triangles)
              for (auto v : f) s.put(I(local[v]));
          },
          true);
      auto [offsets, types] = LI::vtu_cell_offsets_and_types<I>(nf, 3, 5);  // VTK_TRIANGLE
      auto materials = LI::vtu_array<std::int32_t>("CellData", "materials", 2, 2 * nf, [&](auto& s) {
        for (const auto& ab : mesh.triangle_materials) {
          s.put(std::int32_t(ab[0]));
          s.put(std::int32_t(ab[1]));
        }
      });
      auto interface_id = LI::vtu_array<std::int32_t>("CellData", "interface", 1, nf, [&](auto& s) {
        for (const auto& ab : mesh.triangle_materials) {
          const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
          s.put(std::int32_t(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin() + 1));
        }
      });
      return LI::write_vtu_piece(
          os,
          "Written by Lattice Cleaving 3. Interface triangles: CellData \"materials\" = "
          "the materials a b on both sides (normal from a into b, -1 = outside), "
          "\"interface\" = patch id of the pair as in the medit file, PointData \"vertex\" = "
          "0-based vertex index in the tetrahedral mesh.",
          nv, nf, "interface", encoding, zlib_level, threads, points, vertex, connectivity, offsets, types,
          materials, interface_id);
    };
    return wide ? go(std::int64_t()) : go(std::int32_t());
  });
}

/// Writes a VTK XML multiblock file (`.vtm`) whose blocks are the given
/// `(name, file)` pairs, `file` relative to the .vtm's directory (as VTK
/// resolves it). Returns false if the stream fails.
inline bool write_VTM(std::ostream& os, const std::vector<std::pair<std::string, std::string>>& blocks) {
  auto escape = [](const std::string& in) {
    std::string out;
    for (char c : in) {
      if (c == '&')
        out += "&amp;";
      else if (c == '"')
        out += "&quot;";
      else if (c == '<')
        out += "&lt;";
      else if (c == '>')
        out += "&gt;";
      else
        out += c;
    }
    return out;
  };
  os << "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n  <vtkMultiBlockDataSet>\n";
  for (std::size_t i = 0; i < blocks.size(); ++i)
    os << "    <DataSet index=\"" << i << "\" name=\"" << escape(blocks[i].first) << "\" file=\""
       << escape(blocks[i].second) << "\"/>\n";
  os << "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
  return static_cast<bool>(os);
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_VTU_H
