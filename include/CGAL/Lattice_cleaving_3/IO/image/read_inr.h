// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Reader of INRIMAGE-4 (.inr, .inr.gz)
// label images and scalar fields, into the Raw_volume of common.h.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_INR_H
#define CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_INR_H

#include <CGAL/Lattice_cleaving_3/IO/image/common.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {
namespace image_io {

inline Raw_volume read_inr(const std::string& path, const std::vector<unsigned char>& file) {
  const bool gz = is_gzip(file.data(), file.size());
  std::vector<unsigned char> head_buf;
  if (gz) head_buf = inflate_data(file.data(), file.size(), 1 << 16, path, false);
  const std::vector<unsigned char>& hb = gz ? head_buf : file;
  const std::string text(reinterpret_cast<const char*>(hb.data()), std::min<std::size_t>(hb.size(), 1 << 16));
  if (text.compare(0, 12, "#INRIMAGE-4#") != 0)
    fail(path, "not an INRIMAGE-4 file (missing '#INRIMAGE-4#{' magic)");
  const std::size_t end = text.find("##}");
  if (end == std::string::npos) fail(path, "malformed INR header (no '##}' terminator)");
  const std::size_t header_size = ((end + 4 + 255) / 256) * 256;
  Raw_volume vol;
  std::size_t xd = 0, yd = 0, zd = 0, vd = 1, bits = 0;
  std::string type, cpu = "decm";
  bool hx = false, hy = false, hz = false;
  std::istringstream in(text.substr(0, end));
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(line.substr(0, eq)), val = trim(line.substr(eq + 1));
    auto need_size = [&](std::size_t& out) {
      if (!parse_size(val, out)) fail(path, "malformed INR header field " + key + "='" + val + "'");
    };
    auto need_double = [&](int a) {
      double x;
      if (!parse_double(val, x)) fail(path, "malformed INR header field " + key + "='" + val + "'");
      if (key[0] == 'V')
        vol.spacing[std::size_t(a)] = x;
      else
        vol.origin[std::size_t(a)] = x;
    };
    if (key == "XDIM") {
      need_size(xd);
      hx = true;
    } else if (key == "YDIM") {
      need_size(yd);
      hy = true;
    } else if (key == "ZDIM") {
      need_size(zd);
      hz = true;
    } else if (key == "VDIM")
      need_size(vd);
    else if (key == "TYPE")
      type = val;
    else if (key == "PIXSIZE") {
      const std::size_t sp = val.find(' ');
      if (!parse_size(val.substr(0, sp), bits))
        fail(path, "malformed INR header field PIXSIZE='" + val + "'");
    } else if (key == "VX")
      need_double(0);
    else if (key == "VY")
      need_double(1);
    else if (key == "VZ")
      need_double(2);
    else if (key == "TX")
      need_double(0);
    else if (key == "TY")
      need_double(1);
    else if (key == "TZ")
      need_double(2);
    else if (key == "CPU")
      cpu = lower(val);
  }
  if (!hx || !hy || !hz) fail(path, "malformed INR header: XDIM, YDIM and ZDIM are required");
  if (vd != 1)
    fail(path, "bad dimension count: INR VDIM is " + std::to_string(vd) + " (vector images unsupported)");
  if (type == "unsigned fixed") {
    if (bits == 8)
      vol.type = Voxel_kind::U8;
    else if (bits == 16)
      vol.type = Voxel_kind::U16;
    else if (bits == 32)
      vol.type = Voxel_kind::U32;
    else
      fail(path, "unsupported INR voxel type: unsigned fixed " + std::to_string(bits) + " bits");
  } else if (type == "signed fixed") {
    if (bits == 8)
      vol.type = Voxel_kind::I8;
    else if (bits == 16)
      vol.type = Voxel_kind::I16;
    else if (bits == 32)
      vol.type = Voxel_kind::I32;
    else
      fail(path, "unsupported INR voxel type: signed fixed " + std::to_string(bits) + " bits");
  } else if (type == "float") {
    if (bits == 32)
      vol.type = Voxel_kind::F32;
    else if (bits == 64)
      vol.type = Voxel_kind::F64;
    else
      fail(path, "unsupported INR voxel type: float " + std::to_string(bits) + " bits");
  } else {
    fail(path, "unsupported INR voxel type '" + type + "'");
  }
  vol.dims = {{xd, yd, zd}};
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  for (int a = 0; a < 3; ++a)
    if (!(vol.spacing[std::size_t(a)] > 0.0) || !std::isfinite(vol.spacing[std::size_t(a)]))
      fail(path, "INR voxel size (VX/VY/VZ) is zero, negative or not finite");
  bool big;
  if (cpu == "decm" || cpu == "alpha" || cpu == "pc")
    big = false;
  else if (cpu == "sun" || cpu == "sgi")
    big = true;
  else
    fail(path, "unknown INR CPU '" + cpu + "' (byte order)");
  vol.bytes = single_file_payload(file, gz, header_size, nbytes, path);
  if (big == host_is_little_endian()) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

}  // namespace image_io
}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_INR_H
