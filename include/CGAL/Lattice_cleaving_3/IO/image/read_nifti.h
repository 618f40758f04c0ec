// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Reader of NIfTI-1 (.nii, .nii.gz)
// label images and scalar fields, into the Raw_volume of common.h.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_NIFTI_H
#define CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_NIFTI_H

#include <CGAL/Lattice_cleaving_3/IO/image/common.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {
namespace image_io {

inline Raw_volume read_nifti(const std::string& path, const std::vector<unsigned char>& file) {
  const bool gz = is_gzip(file.data(), file.size());
  std::vector<unsigned char> hdr_buf;
  if (gz) hdr_buf = inflate_data(file.data(), file.size(), 348, path, false);
  const std::vector<unsigned char>& h = gz ? hdr_buf : file;
  if (h.size() < 348) {
    std::ostringstream s;
    s << "truncated NIfTI header: expected 348 bytes, got " << h.size();
    fail(path, s.str());
  }
  std::int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, h.data(), 4);
  bool swap = false;
  if (sizeof_hdr != 348) {
    std::int32_t sw =
        std::int32_t((std::uint32_t(sizeof_hdr) >> 24) | ((std::uint32_t(sizeof_hdr) >> 8) & 0xff00u) |
                     ((std::uint32_t(sizeof_hdr) << 8) & 0xff0000u) | (std::uint32_t(sizeof_hdr) << 24));
    if (sw != 348) fail(path, "not a NIfTI-1 file (sizeof_hdr is not 348)");
    swap = true;
  }
  auto rd = [&](std::size_t off, std::size_t n, void* out) {
    unsigned char b[8];
    std::memcpy(b, h.data() + off, n);
    if (swap) std::reverse(b, b + n);
    std::memcpy(out, b, n);
  };
  auto i16 = [&](std::size_t off) {
    std::int16_t v;
    rd(off, 2, &v);
    return v;
  };
  auto f32 = [&](std::size_t off) {
    float v;
    rd(off, 4, &v);
    return double(v);
  };
  // Geometry fields are float32 in NIfTI-1: read them as the shortest
  // decimal that rounds to the stored float (0.2f -> 0.2, not
  // 0.20000000298), i.e. the value the writer most likely meant, so that a
  // NIfTI file and a NRRD copy (decimal text) give the same geometry.
  auto f32_decimal = [&](std::size_t off) {
    float v;
    rd(off, 4, &v);
    return float_as_decimal(v);
  };
  const std::string magic(reinterpret_cast<const char*>(h.data()) + 344, 3);
  if (magic == "ni1")
    fail(path, "NIfTI-1 header/image pairs (.hdr/.img) are not supported; use a single .nii file");
  if (magic != "n+1") fail(path, "not a single-file NIfTI-1 image (magic is not 'n+1')");
  Raw_volume vol;
  const int ndim = i16(40);
  if (ndim < 1 || ndim > 7) fail(path, "bad dimension count: NIfTI dim[0] is " + std::to_string(ndim));
  std::int16_t dim[8];
  for (int a = 0; a < 8; ++a) dim[a] = i16(40 + 2 * std::size_t(a));
  if (ndim < 3)
    fail(path, "bad dimension count: NIfTI image has " + std::to_string(ndim) + " dimensions, 3 required");
  for (int a = 4; a <= ndim; ++a)
    if (dim[a] != 1)
      fail(path, "bad dimension count: NIfTI image has " + std::to_string(ndim) + " dimensions with dim[" +
                     std::to_string(a) + "] = " + std::to_string(dim[a]) +
                     " (time series / vector images are not label images)");
  for (int a = 0; a < 3; ++a) {
    if (dim[a + 1] <= 0)
      fail(path, "zero image dimension (NIfTI dim[" + std::to_string(a + 1) +
                     "] = " + std::to_string(dim[a + 1]) + ")");
    vol.dims[std::size_t(a)] = std::size_t(dim[a + 1]);
  }
  const int datatype = i16(70);
  switch (datatype) {
    case 2:
      vol.type = Voxel_kind::U8;
      break;
    case 4:
      vol.type = Voxel_kind::I16;
      break;
    case 8:
      vol.type = Voxel_kind::I32;
      break;
    case 16:
      vol.type = Voxel_kind::F32;
      break;
    case 64:
      vol.type = Voxel_kind::F64;
      break;
    case 256:
      vol.type = Voxel_kind::I8;
      break;
    case 512:
      vol.type = Voxel_kind::U16;
      break;
    case 768:
      vol.type = Voxel_kind::U32;
      break;
    case 1024:
      vol.type = Voxel_kind::I64;
      break;
    case 1280:
      vol.type = Voxel_kind::U64;
      break;
    default:
      fail(path,
           "unsupported NIfTI datatype " + std::to_string(datatype) +
               " (supported: uint8, int8, int16, uint16, int32, uint32, int64, uint64, float32, float64)");
  }
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  for (int a = 0; a < 3; ++a) {
    const double s = f32_decimal(80 + 4 * std::size_t(a));
    if (std::isfinite(s) && s != 0.0) {
      vol.spacing[std::size_t(a)] = std::abs(s);
      if (s < 0) add_warning(vol.warning, "negative NIfTI pixdim: absolute value used");
    } else {
      vol.spacing[std::size_t(a)] = 1.0;
      add_warning(vol.warning, "NIfTI pixdim is zero or not finite: spacing 1 assumed");
    }
  }
  const double vox_offset_f = f32(108);
  if (!(vox_offset_f >= 0.0) || vox_offset_f > 1e12) fail(path, "malformed NIfTI vox_offset");
  const std::size_t vox_offset = std::max<std::size_t>(352, std::size_t(vox_offset_f));
  const double slope = f32(112), inter = f32(116);
  if (std::isfinite(slope) && slope != 0.0 && std::isfinite(inter) && (slope != 1.0 || inter != 0.0)) {
    vol.slope = slope;
    vol.inter = inter;
  }
  const int qform_code = i16(252), sform_code = i16(254);
  if (sform_code > 0) {
    double m[3][4];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) m[r][c] = f32_decimal(280 + 16 * std::size_t(r) + 4 * std::size_t(c));
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = m[a][3];
    bool rot = false;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if ((r != c && m[r][c] != 0.0) || (r == c && m[r][c] <= 0.0)) rot = true;
    if (rot)
      add_warning(
          vol.warning,
          "NIfTI sform has a rotation or axis flip: ignored (voxel index order kept, spacing = pixdim, "
          "origin = sform translation)");
  } else if (qform_code > 0) {
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = f32_decimal(268 + 4 * std::size_t(a));
    const double b = f32(256), c = f32(260), d = f32(264), qfac = f32(76);
    if (b != 0.0 || c != 0.0 || d != 0.0 || qfac < 0.0)
      add_warning(
          vol.warning,
          "NIfTI qform has a rotation or axis flip: ignored (voxel index order kept, spacing = pixdim, "
          "origin = qform offset)");
  }
  if (vox_offset > std::numeric_limits<std::size_t>::max() - nbytes) fail(path, "malformed NIfTI vox_offset");
  vol.bytes = single_file_payload(file, gz, vox_offset, nbytes, path);
  if (swap) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

}  // namespace image_io
}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_NIFTI_H
