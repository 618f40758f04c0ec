// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// One place that maps an output path to its format and files and writes
// them: used by `cleave3 -o` and by the Python package's Mesh.write(), so
// that both give the same bytes. See doc/io_formats.md, section 4.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_WRITE_MESH_FILES_H
#define CGAL_LATTICE_CLEAVING_3_IO_WRITE_MESH_FILES_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_VTU.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/IO/write_gmsh.h>
#include <CGAL/IO/write_meshb.h>
#include <CGAL/IO/write_tetgen.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/IO/mesh_file_formats.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace IO {

/// Writes `mesh` to `path` in the format of its extension and returns the
/// files written (mesh_output_files(path)). Each file goes through
/// `write_file(file, writer)`, which must call `writer(std::ostream&)`
/// (false: the writer failed) and is responsible for atomicity; the other
/// overload uses write_file_atomically(). Throws std::invalid_argument on
/// an unknown extension and std::runtime_error naming the file when a
/// writer fails.
template <class K, class WriteFile>
std::vector<std::string> write_mesh_files(const std::string& path, const Cleaved_mesh_3<K>& mesh,
                                          const Mesh_output_options& options, WriteFile&& write_file) {
  using CGAL::IO::VTU_encoding;
  const auto files = mesh_output_files(path);
  auto write = [&](const std::string& file, const std::function<bool(std::ostream&)>& writer) {
    write_file(file, writer);
  };
  const VTU_encoding vtu = options.ascii ? VTU_encoding::ascii : options.vtu_binary;
  // The threads of every writer (0: all hardware threads); the VTU block
  // compressor's own threads, at most 8 by default.
  const auto all = CGAL::parameters::threads = options.threads;
  const unsigned threads =
      options.threads > 0 ? options.threads : std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  switch (mesh_file_format(path)) {
    case Mesh_file_format::medit:
      write(path, [&](std::ostream& os) { return CGAL::IO::write_MEDIT(os, mesh, all); });
      break;
    case Mesh_file_format::medit_binary:
      write(path, [&](std::ostream& os) { return CGAL::IO::write_MESHB(os, mesh, all); });
      break;
    case Mesh_file_format::vtu:
      write(path, [&](std::ostream& os) {
        return CGAL::IO::write_VTU(os, mesh, vtu, options.zlib_level, threads);
      });
      break;
    case Mesh_file_format::vtm: {
      write(files[0], [&](std::ostream& os) {
        return CGAL::IO::write_VTU(os, mesh, vtu, options.zlib_level, threads);
      });
      write(files[1], [&](std::ostream& os) {
        return CGAL::IO::write_VTU_interfaces(os, mesh, vtu, options.zlib_level, threads);
      });
      namespace fs = std::filesystem;
      const std::vector<std::pair<std::string, std::string>> blocks = {
          {"tetrahedra", fs::path(files[0]).filename().string()},
          {"interfaces", fs::path(files[1]).filename().string()}};
      write(files[2], [&](std::ostream& os) { return CGAL::IO::write_VTM(os, blocks); });
      break;
    }
    case Mesh_file_format::gmsh:
      write(path, [&](std::ostream& os) {
        return options.ascii ? CGAL::IO::write_GMSH(os, mesh, all)
                             : CGAL::IO::write_GMSH_binary(os, mesh, all);
      });
      break;
    case Mesh_file_format::tetgen:
      write(files[0], [&](std::ostream& os) { return CGAL::IO::write_TETGEN_node(os, mesh, all); });
      write(files[1], [&](std::ostream& os) { return CGAL::IO::write_TETGEN_ele(os, mesh, all); });
      break;
    default:
      throw std::invalid_argument("unknown output format '" + path +
                                  "' (use .mesh, .meshb, .vtu, .vtm, .msh, .node or .ele)");
  }
  return files;
}

template <class K>
std::vector<std::string> write_mesh_files(const std::string& path, const Cleaved_mesh_3<K>& mesh,
                                          const Mesh_output_options& options = Mesh_output_options()) {
  return write_mesh_files(path, mesh, options,
                          [](const std::string& file, const std::function<bool(std::ostream&)>& writer) {
                            write_file_atomically(file, [&](std::ostream& os) {
                              if (!writer(os))
                                throw std::runtime_error("cannot write '" + file + "' (writer failed)");
                            });
                          });
}

}  // namespace IO
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_WRITE_MESH_FILES_H
