// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Reader of NRRD (.nrrd with attached header, .nhdr with a detached data file; raw, gzip or
// ascii encoding; little or big endian)
// label images and scalar fields, into the Raw_volume of common.h.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_NRRD_H
#define CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_NRRD_H

#include <CGAL/Lattice_cleaving_3/IO/image/common.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {
namespace image_io {

inline Raw_volume read_nrrd(const std::string& path, const std::vector<unsigned char>& file) {
  Raw_volume vol;
  std::size_t pos = 0;
  auto next_line = [&](std::string& line) { return read_header_line(file, pos, line); };
  std::string line;
  if (!next_line(line) || line.size() < 7 || line.compare(0, 4, "NRRD") != 0)
    fail(path, "not a NRRD file (missing 'NRRD000X' magic line)");
  bool have_type = false, have_sizes = false, have_dim = false, big_endian = false, have_endian = false;
  int dimension = 0;
  std::vector<std::size_t> sizes;
  std::vector<std::vector<double>> directions;
  std::vector<double> spacings, origin;
  std::string encoding = "raw", data_file;
  long long line_skip = 0, byte_skip = 0;
  bool header_ended = false;
  std::string type_name;
  while (next_line(line)) {
    if (line.empty()) {
      header_ended = true;
      break;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string::npos) continue;  // key/value pairs
    std::string key, value;
    if (!split_header_field(line, ": ", key, value)) {
      if (line.find(':') != std::string::npos && trim(line.substr(line.find(':') + 1)).empty()) continue;
      fail(path, "malformed NRRD header line '" + line.substr(0, 80) + "' (expected 'field: value')");
    }
    key = lower(key);
    if (key == "type") {
      type_name = value;
      if (!nrrd_type(value, vol.type)) fail(path, "unsupported NRRD voxel type '" + value + "'");
      have_type = true;
    } else if (key == "dimension") {
      std::size_t d;
      if (!parse_size(value, d) || d > 16) fail(path, "malformed NRRD dimension '" + value + "'");
      dimension = int(d);
      have_dim = true;
    } else if (key == "sizes") {
      sizes.clear();
      for (const std::string& w : split_ws(value)) {
        std::size_t s;
        if (!parse_size(w, s)) fail(path, "malformed NRRD sizes '" + value + "'");
        sizes.push_back(s);
      }
      have_sizes = true;
    } else if (key == "endian") {
      const std::string v = lower(value);
      if (v == "big")
        big_endian = true;
      else if (v != "little")
        fail(path, "malformed NRRD endian '" + value + "'");
      have_endian = true;
    } else if (key == "encoding") {
      encoding = lower(value);
    } else if (key == "space directions") {
      directions = parse_vectors(path, key, value);
    } else if (key == "space origin") {
      auto v = parse_vectors(path, key, value);
      if (v.size() != 1 || v[0].size() != 3) fail(path, "NRRD 'space origin' must be one 3-vector");
      origin = v[0];
    } else if (key == "spacings") {
      spacings.clear();
      for (const std::string& w : split_ws(value)) {
        double x;
        if (lower(w) == "nan")
          x = std::numeric_limits<double>::quiet_NaN();
        else if (!parse_double(w, x))
          fail(path, "malformed NRRD spacings '" + value + "'");
        spacings.push_back(x);
      }
    } else if (key == "data file" || key == "datafile") {
      data_file = value;
    } else if (key == "line skip" || key == "lineskip") {
      std::size_t s;
      if (!parse_size(value, s)) fail(path, "malformed NRRD line skip '" + value + "'");
      line_skip = (long long)s;
    } else if (key == "byte skip" || key == "byteskip") {
      if (trim(value) == "-1")
        byte_skip = -1;
      else {
        std::size_t s;
        if (!parse_size(value, s)) fail(path, "malformed NRRD byte skip '" + value + "'");
        byte_skip = (long long)s;
      }
    }
    // other fields (space, kinds, centers, units, ...) are not needed
  }
  if (!have_type) fail(path, "NRRD header has no 'type' field");
  if (!have_dim) fail(path, "NRRD header has no 'dimension' field");
  if (!have_sizes) fail(path, "NRRD header has no 'sizes' field");
  if (dimension != 3) {
    std::ostringstream s;
    s << "bad dimension count: NRRD dimension is " << dimension << ", a 3D image (dimension 3) is required";
    fail(path, s.str());
  }
  if (sizes.size() != 3) fail(path, "NRRD 'sizes' must list 3 sizes for dimension 3");
  for (int a = 0; a < 3; ++a) vol.dims[std::size_t(a)] = sizes[std::size_t(a)];
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  const std::size_t w = voxel_bytes(vol.type);
  if (w > 1 && !have_endian && encoding != "ascii" && encoding != "text" && encoding != "txt")
    fail(path, "NRRD header has no 'endian' field (required for multi-byte voxel types)");

  // Geometry.
  if (!directions.empty()) {
    if (directions.size() != 3) fail(path, "NRRD 'space directions' must list 3 vectors");
    bool rotated = false;
    for (int a = 0; a < 3; ++a) {
      const auto& d = directions[std::size_t(a)];
      if (d.empty()) fail(path, "NRRD 'space directions' is 'none' for a spatial axis");
      double n2 = 0;
      for (std::size_t b = 0; b < d.size(); ++b) {
        n2 += d[b] * d[b];
        if (int(b) != a && d[b] != 0.0) rotated = true;
        if (int(b) == a && d[b] < 0.0) rotated = true;
      }
      vol.spacing[std::size_t(a)] = std::sqrt(n2);
    }
    if (rotated)
      add_warning(vol.warning,
                  "NRRD space directions are not a positive diagonal: rotation/flips ignored, voxel index "
                  "order kept, spacing = direction lengths");
  } else if (!spacings.empty()) {
    if (spacings.size() != 3) fail(path, "NRRD 'spacings' must list 3 values");
    for (int a = 0; a < 3; ++a) {
      const double s = spacings[std::size_t(a)];
      vol.spacing[std::size_t(a)] = std::isfinite(s) ? std::abs(s) : 1.0;
      if (!std::isfinite(s)) add_warning(vol.warning, "NRRD spacing is nan: 1 assumed");
    }
    if (spacings[0] < 0 || spacings[1] < 0 || spacings[2] < 0)
      add_warning(vol.warning, "negative NRRD spacings: absolute value used (axis flip ignored)");
  }
  for (int a = 0; a < 3; ++a)
    if (!(vol.spacing[std::size_t(a)] > 0.0) || !std::isfinite(vol.spacing[std::size_t(a)]))
      fail(path, "NRRD voxel spacing is zero or not finite");
  if (!origin.empty())
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = origin[std::size_t(a)];

  // Data.
  std::vector<unsigned char> detached;
  const std::vector<unsigned char>* src = &file;
  std::size_t off = pos;
  std::string data_name = path;
  if (!data_file.empty()) {
    if (data_file.find('%') != std::string::npos || data_file.compare(0, 4, "LIST") == 0)
      fail(path, "NRRD multi-file data ('data file' with a format or LIST) is not supported");
    data_name = (data_file[0] == '/') ? data_file : directory_of(path) + data_file;
    detached = read_file(data_name);
    src = &detached;
    off = 0;
  } else if (!header_ended) {
    fail(path, "NRRD header has no data (no blank line after the header and no 'data file' field)");
  }
  for (long long l = 0; l < line_skip; ++l) {
    while (off < src->size() && (*src)[off] != '\n') ++off;
    if (off < src->size()) ++off;
  }
  const unsigned char* p = src->data() + std::min(off, src->size());
  std::size_t avail = src->size() - std::min(off, src->size());
  if (encoding == "raw") {
    skip_to_data(data_name, byte_skip, nbytes, p, avail);
    vol.bytes = raw_bytes(data_name, p, avail, nbytes);
  } else if (encoding == "gzip" || encoding == "gz") {
    if (byte_skip < 0) fail(path, "NRRD byte skip -1 is only allowed with raw encoding");
    const std::size_t skip = std::size_t(byte_skip);
    vol.bytes = inflate_data(p, avail, nbytes + skip, data_name, true);
    vol.bytes.erase(vol.bytes.begin(), vol.bytes.begin() + std::ptrdiff_t(skip));
  } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
    vol.bytes = parse_ascii(data_name, p, avail, nbytes / w, vol.type);
    return vol;  // already host order
  } else {
    fail(path, "unsupported NRRD encoding '" + encoding + "' (supported: raw, gzip, ascii)");
  }
  if (w > 1 && big_endian == host_is_little_endian()) swap_bytes(vol.bytes, w);
  return vol;
}

}  // namespace image_io
}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_NRRD_H
