// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The mesh output formats by extension, the files each output path stands
// for, and the encoding options, without the writers themselves (those
// are in write_mesh_files.h), so that option parsing does not compile them.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_MESH_FILE_FORMATS_H
#define CGAL_LATTICE_CLEAVING_3_IO_MESH_FILE_FORMATS_H

#include <CGAL/Lattice_cleaving_3/IO/text_utilities.h>

#include <string>
#include <vector>

namespace CGAL {
namespace IO {

/// How the data arrays of a `.vtu` file are stored: inline text
/// (`format="ascii"`), or appended binary data (`<AppendedData
/// encoding="raw">`, host byte order, `header_type="UInt64"`) either
/// uncompressed or compressed in 1 MiB zlib blocks (`compressor=
/// "vtkZLibDataCompressor"`), as VTK and ParaView write them. `zlib_fast`
/// is the same zlib container with the index arrays (connectivity, offsets,
/// vertex numbers) in stored (uncompressed) deflate blocks and only the
/// arrays that compress cheaply (points, cell types, materials) compressed:
/// half the size of the ASCII file at nearly the speed of raw data (see
/// doc/io_formats.md, section 4.1); any zlib reader reads it.
enum class VTU_encoding { ascii, raw, zlib, zlib_fast };

}  // namespace IO

namespace Lattice_cleaving_3 {
namespace IO {

/// Mesh file formats, chosen by the extension of the output path.
enum class Mesh_file_format {
  medit,         ///< `.mesh`: medit ASCII (write_MEDIT)
  medit_binary,  ///< `.meshb`: medit binary, libMeshb version 3 (write_MESHB)
  vtu,           ///< `.vtu`: VTK XML UnstructuredGrid of the tetrahedra (write_VTU)
  vtm,           ///< `.vtm`: VTK multiblock of two .vtu: tetrahedra and interface triangles
  gmsh,          ///< `.msh`: Gmsh 4.1 (write_GMSH / write_GMSH_binary)
  tetgen,        ///< `.node` or `.ele`: both TetGen files (write_TETGEN_node / _ele)
  unknown
};

/// The format of `path`, by its extension (case-insensitive).
inline Mesh_file_format mesh_file_format(const std::string& path) {
  using internal::ends_with;
  const std::string l = internal::lower(path);
  if (ends_with(l, ".mesh")) return Mesh_file_format::medit;
  if (ends_with(l, ".meshb")) return Mesh_file_format::medit_binary;
  if (ends_with(l, ".vtu")) return Mesh_file_format::vtu;
  if (ends_with(l, ".vtm")) return Mesh_file_format::vtm;
  if (ends_with(l, ".msh")) return Mesh_file_format::gmsh;
  if (ends_with(l, ".node") || ends_with(l, ".ele")) return Mesh_file_format::tetgen;
  return Mesh_file_format::unknown;
}

/// Every file that writing `path` creates, in the order they are written:
/// TetGen `STEM.node`, `STEM.ele`; multiblock `STEM_tetrahedra.vtu`,
/// `STEM_interfaces.vtu`, then `STEM.vtm` (last, so that it only appears
/// when its blocks exist); otherwise `path` itself.
inline std::vector<std::string> mesh_output_files(const std::string& path) {
  const std::string stem = path.substr(0, path.find_last_of('.'));
  switch (mesh_file_format(path)) {
    case Mesh_file_format::tetgen:
      return {stem + ".node", stem + ".ele"};
    case Mesh_file_format::vtm:
      return {stem + "_tetrahedra.vtu", stem + "_interfaces.vtu", path};
    default:
      return {path};
  }
}

/// How the formats that have both encodings (.vtu, .vtm, .msh) are written.
/// `.mesh` is always ASCII and `.meshb` always binary (their extensions
/// say so); TetGen files are ASCII.
struct Mesh_output_options {
  bool ascii = false;  ///< text instead of binary .vtu/.vtm/.msh
  /// Encoding of binary VTU data: raw (default), zlib-compressed (several
  /// times smaller, slower to write) or zlib_fast (index arrays stored).
  CGAL::IO::VTU_encoding vtu_binary = CGAL::IO::VTU_encoding::raw;
  int zlib_level = 1;  ///< 1 (fastest) .. 9 (smallest)
  /// Threads of the writers (0: all hardware threads; the VTU block
  /// compressor then takes at most 8); the bytes written do not depend on it.
  unsigned threads = 0;
};

}  // namespace IO
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_MESH_FILE_FORMATS_H
