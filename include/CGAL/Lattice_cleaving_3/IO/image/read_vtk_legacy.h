// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Reader of VTK legacy structured points (.vtk, ASCII or BINARY)
// label images and scalar fields, into the Raw_volume of common.h.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_VTK_LEGACY_H
#define CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_VTK_LEGACY_H

#include <CGAL/Lattice_cleaving_3/IO/image/common.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {
namespace image_io {

inline bool vtk_type(const std::string& t0, Voxel_kind& k) {
  const std::string t = lower(t0);
  if (t == "unsigned_char" || t == "vtktypeuint8")
    k = Voxel_kind::U8;
  else if (t == "char" || t == "signed_char" || t == "vtktypeint8")
    k = Voxel_kind::I8;
  else if (t == "unsigned_short" || t == "vtktypeuint16")
    k = Voxel_kind::U16;
  else if (t == "short" || t == "vtktypeint16")
    k = Voxel_kind::I16;
  else if (t == "unsigned_int" || t == "vtktypeuint32")
    k = Voxel_kind::U32;
  else if (t == "int" || t == "vtktypeint32")
    k = Voxel_kind::I32;
  else if (t == "vtktypeuint64")
    k = Voxel_kind::U64;
  else if (t == "vtktypeint64" || t == "vtkidtype")
    k = Voxel_kind::I64;
  else if (t == "float" || t == "vtktypefloat32")
    k = Voxel_kind::F32;
  else if (t == "double" || t == "vtktypefloat64")
    k = Voxel_kind::F64;
  else
    return false;
  return true;
}

/// VTK legacy file (.vtk) with DATASET STRUCTURED_POINTS and one scalar
/// array of POINT_DATA, ASCII or BINARY (big-endian, as VTK writes it).
inline Raw_volume read_vtk_legacy(const std::string& path, const std::vector<unsigned char>& file) {
  Raw_volume vol;
  std::size_t pos = 0;
  auto next_line = [&](std::string& line) { return read_header_line(file, pos, line); };
  std::string line;
  if (!next_line(line) || lower(line).compare(0, 14, "# vtk datafile") != 0)
    fail(path, "not a VTK legacy file (missing '# vtk DataFile Version' line)");
  if (!next_line(line)) fail(path, "truncated VTK header (no title line)");
  if (!next_line(line)) fail(path, "truncated VTK header (no ASCII/BINARY line)");
  const std::string mode = lower(trim(line));
  if (mode != "ascii" && mode != "binary")
    fail(path, "malformed VTK header: third line is '" + line.substr(0, 40) + "', expected ASCII or BINARY");
  const bool binary = mode == "binary";
  bool have_dataset = false, have_dims = false, have_scalars = false;
  std::size_t point_data = 0;
  bool have_point_data = false;
  std::vector<std::size_t> dims;
  while (next_line(line)) {
    const std::vector<std::string> w = split_ws(line);
    if (w.empty()) continue;
    const std::string key = lower(w[0]);
    auto three_numbers = [&](std::array<double, 3>& out) {
      double x[3];
      if (w.size() != 4 || !parse_double(w[1], x[0]) || !parse_double(w[2], x[1]) ||
          !parse_double(w[3], x[2]) || !std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        fail(path, "malformed VTK " + w[0] + " line '" + line.substr(0, 60) + "' (expected 3 numbers)");
      for (int a = 0; a < 3; ++a) out[std::size_t(a)] = x[a];
    };
    if (key == "dataset") {
      if (w.size() < 2 || lower(w[1]) != "structured_points")
        fail(path, "unsupported VTK dataset '" + (w.size() > 1 ? w[1] : std::string()) +
                       "' (only STRUCTURED_POINTS images are read)");
      have_dataset = true;
    } else if (key == "dimensions") {
      dims.clear();
      for (std::size_t i = 1; i < w.size(); ++i) {
        std::size_t x;
        if (!parse_size(w[i], x)) fail(path, "malformed VTK DIMENSIONS line '" + line.substr(0, 60) + "'");
        dims.push_back(x);
      }
      if (dims.size() != 3) fail(path, "malformed VTK DIMENSIONS line (expected 3 sizes)");
      have_dims = true;
    } else if (key == "spacing" || key == "aspect_ratio") {
      three_numbers(vol.spacing);
    } else if (key == "origin") {
      three_numbers(vol.origin);
    } else if (key == "point_data") {
      if (w.size() != 2 || !parse_size(w[1], point_data))
        fail(path, "malformed VTK POINT_DATA line '" + line.substr(0, 60) + "'");
      have_point_data = true;
    } else if (key == "cell_data") {
      if (!have_point_data)
        fail(path, "VTK CELL_DATA is not supported (the image values must be POINT_DATA, one per voxel)");
      break;  // cell data after the point data: not needed
    } else if (key == "scalars") {
      if (!have_point_data) fail(path, "VTK SCALARS before POINT_DATA");
      if (w.size() < 3) fail(path, "malformed VTK SCALARS line '" + line.substr(0, 60) + "'");
      if (!vtk_type(w[2], vol.type))
        fail(path, "unsupported VTK scalar type '" + w[2].substr(0, 40) +
                       "' (supported: unsigned_char, char, unsigned_short, short, unsigned_int, int, float, "
                       "double, vtktype(u)int8/16/32/64)");
      std::size_t comps = 1;
      if (w.size() >= 4 && (!parse_size(w[3], comps) || comps != 1))
        fail(path, "VTK SCALARS with " + w[3].substr(0, 20) + " components (only 1 is supported)");
      have_scalars = true;
      // Optional LOOKUP_TABLE line, then the data.
      const std::size_t save = pos;
      std::string next;
      if (next_line(next)) {
        const std::vector<std::string> nw = split_ws(next);
        if (nw.empty() || lower(nw[0]) != "lookup_table") pos = save;
      }
      break;
    } else if (key == "color_scalars" || key == "vectors" || key == "normals" || key == "tensors" ||
               key == "field" || key == "texture_coordinates") {
      fail(path, "unsupported VTK attribute '" + w[0] + "' (the image must be one SCALARS array)");
    } else {
      fail(path, "unknown VTK keyword '" + w[0].substr(0, 40) + "'");
    }
  }
  if (!have_dataset) fail(path, "VTK file has no DATASET STRUCTURED_POINTS line");
  if (!have_dims) fail(path, "VTK file has no DIMENSIONS line");
  if (!have_scalars) fail(path, "VTK file has no SCALARS point data");
  for (int a = 0; a < 3; ++a) vol.dims[std::size_t(a)] = dims[std::size_t(a)];
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  const std::size_t n = nbytes / voxel_bytes(vol.type);
  if (point_data != n) {
    std::ostringstream s;
    s << "VTK POINT_DATA is " << point_data << " but DIMENSIONS " << dims[0] << " " << dims[1] << " "
      << dims[2] << " need " << n << " values";
    fail(path, s.str());
  }
  for (int a = 0; a < 3; ++a) {
    const double x = vol.spacing[std::size_t(a)];
    if (!(x != 0.0)) fail(path, "VTK voxel spacing is zero");
    if (x < 0) add_warning(vol.warning, "negative VTK SPACING: absolute value used");
    vol.spacing[std::size_t(a)] = std::abs(x);
  }
  const unsigned char* p = file.data() + pos;
  const std::size_t avail = file.size() - pos;
  if (!binary) {
    vol.bytes = parse_ascii(path, p, avail, n, vol.type);
    return vol;
  }
  vol.bytes = raw_bytes(path, p, avail, nbytes);
  if (host_is_little_endian()) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

}  // namespace image_io
}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_VTK_LEGACY_H
