// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Native readers for 3D label images (and scalar fields) in NRRD (.nrrd,
// .nhdr), NIfTI-1 (.nii, .nii.gz), INRIMAGE-4 (.inr, .inr.gz), MetaImage
// (.mha, .mhd + .raw/.zraw) and VTK legacy structured points (.vtk).
// Header-only; needs zlib (-lz) for gzip/zlib-compressed data.
//
// Conventions (see doc/label_images.md):
//  - `labels[i + dims[0] * (j + dims[1] * k)]` is voxel (i,j,k): x fastest,
//    the file's own index order (no reordering, no flips).
//  - voxel (i,j,k) is centred at origin + (i*spacing[0], j*spacing[1], k*spacing[2]).
//  - spacing = length of the NRRD space directions (or "spacings"), NIfTI
//    pixdim[1..3], INR VX/VY/VZ, MetaImage ElementSpacing, VTK SPACING;
//    origin = NRRD "space origin", NIfTI sform translation (or qform
//    offset), INR 0 (or TX/TY/TZ when present), MetaImage Offset, VTK ORIGIN.
//  - rotations, axis flips and shears of the direction matrices are ignored;
//    when a file has any, `warning` says so.

//
// This header is the umbrella of the per-format readers in IO/image/
// (common.h, read_nrrd.h, read_nifti.h, read_inr.h, read_metaimage.h,
// read_vtk_legacy.h): it chooses the reader by extension (or content) and
// converts the voxels.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_READ_LABEL_IMAGE_H
#define CGAL_LATTICE_CLEAVING_3_IO_READ_LABEL_IMAGE_H

#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/image/common.h>
#include <CGAL/Lattice_cleaving_3/IO/image/read_inr.h>
#include <CGAL/Lattice_cleaving_3/IO/image/read_metaimage.h>
#include <CGAL/Lattice_cleaving_3/IO/image/read_nifti.h>
#include <CGAL/Lattice_cleaving_3/IO/image/read_nrrd.h>
#include <CGAL/Lattice_cleaving_3/IO/image/read_vtk_legacy.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

namespace internal {
namespace image_io {

inline Raw_volume read_raw_volume(const std::string& path) {
  const std::vector<unsigned char> file = read_file(path);
  const std::string name = lower(path);
  if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return read_nrrd(path, file);
  if (ends_with(name, ".nii") || ends_with(name, ".nii.gz")) return read_nifti(path, file);
  if (ends_with(name, ".inr") || ends_with(name, ".inr.gz")) return read_inr(path, file);
  if (ends_with(name, ".mha") || ends_with(name, ".mhd")) return read_metaimage(path, file);
  if (ends_with(name, ".vtk")) return read_vtk_legacy(path, file);
  // Unknown extension: sniff the content.
  if (file.size() >= 4 && std::memcmp(file.data(), "NRRD", 4) == 0) return read_nrrd(path, file);
  if (file.size() >= 14 &&
      lower(std::string(reinterpret_cast<const char*>(file.data()), 14)) == "# vtk datafile")
    return read_vtk_legacy(path, file);
  {
    const std::string start(reinterpret_cast<const char*>(file.data()),
                            std::min<std::size_t>(file.size(), 64));
    const std::string first = lower(trim(start.substr(0, start.find('='))));
    if (start.find('=') != std::string::npos &&
        (first == "objecttype" || first == "ndims" || first == "comment" || first == "objectsubtype"))
      return read_metaimage(path, file);
  }
  std::vector<unsigned char> head;
  const std::vector<unsigned char>* h = &file;
  if (is_gzip(file.data(), file.size())) {
    try {
      head = inflate_data(file.data(), file.size(), 352, path, false);
    } catch (const std::runtime_error&) {
      head.clear();
    }
    h = &head;
  }
  if (h->size() >= 12 && std::memcmp(h->data(), "#INRIMAGE-4#", 12) == 0) return read_inr(path, file);
  if (h->size() >= 348 && std::memcmp(h->data() + 344, "n+1", 3) == 0) return read_nifti(path, file);
  fail(path,
       "unknown image format (supported: NRRD .nrrd/.nhdr, NIfTI-1 .nii/.nii.gz, INRIMAGE-4 .inr/.inr.gz, "
       "MetaImage .mha/.mhd, VTK legacy structured points .vtk; "
       "other formats can be read with CGAL::Image_3 and converted with label_image_from_Image_3)");
}

template <class T>
inline T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

inline double value_at(const Raw_volume& v, std::size_t i) {
  const unsigned char* p = v.bytes.data() + i * voxel_bytes(v.type);
  switch (v.type) {
    case Voxel_kind::U8:
      return double(*p);
    case Voxel_kind::I8:
      return double(load<std::int8_t>(p));
    case Voxel_kind::U16:
      return double(load<std::uint16_t>(p));
    case Voxel_kind::I16:
      return double(load<std::int16_t>(p));
    case Voxel_kind::U32:
      return double(load<std::uint32_t>(p));
    case Voxel_kind::I32:
      return double(load<std::int32_t>(p));
    case Voxel_kind::U64:
      return double(load<std::uint64_t>(p));
    case Voxel_kind::I64:
      return double(load<std::int64_t>(p));
    case Voxel_kind::F32:
      return double(load<float>(p));
    default:
      return load<double>(p);
  }
}

}  // namespace image_io
}  // namespace internal

/// Reads a 3D label image. Formats: NRRD (.nrrd attached / .nhdr detached
/// header; raw, gzip or ascii encoding; little or big endian), NIfTI-1
/// (.nii, .nii.gz), INRIMAGE-4 (.inr, .inr.gz), MetaImage (.mha, .mhd;
/// raw or zlib, either byte order, binary or ASCII), VTK legacy
/// STRUCTURED_POINTS (.vtk; ASCII or big-endian BINARY). Voxel types: 8/16/32-bit
/// signed or unsigned integers (64-bit if the values fit in int32), and
/// float/double only when every value is an integer. Throws
/// std::runtime_error naming the file and the problem.
inline Label_image read_label_image(const std::string& path) {
  using namespace internal::image_io;
  Raw_volume v = read_raw_volume(path);
  Label_image img;
  img.dims = v.dims;
  img.spacing = v.spacing;
  img.origin = v.origin;
  img.voxel_type = voxel_name(v.type);
  img.warning = v.warning;
  const std::size_t n = v.dims[0] * v.dims[1] * v.dims[2];
  img.labels.resize(n);
  const bool scaled = v.slope != 1.0 || v.inter != 0.0;
  if (!scaled && v.type == Voxel_kind::U8) {
    for (std::size_t i = 0; i < n; ++i) img.labels[i] = std::int32_t(v.bytes[i]);
    return img;
  }
  const bool is_float = v.type == Voxel_kind::F32 || v.type == Voxel_kind::F64;
  for (std::size_t i = 0; i < n; ++i) {
    double x = value_at(v, i);
    if (scaled) x = v.slope * x + v.inter;
    if (!(x == std::floor(x)) || !std::isfinite(x)) {
      if (is_float)
        fail(path, std::string("voxel type ") + voxel_name(v.type) +
                       " with non-integer values: this looks like an indicator field, not a label image "
                       "(read it with read_scalar_image)");
      fail(path,
           "scl_slope/scl_inter scaling gives non-integer values: this looks like an indicator field "
           "(e.g. a probability map), not a label image (read it with read_scalar_image)");
    }
    if (x < double(std::numeric_limits<std::int32_t>::min()) ||
        x > double(std::numeric_limits<std::int32_t>::max()))
      fail(path, "label value " + std::to_string(x) + " does not fit in int32");
    img.labels[i] = std::int32_t(x);
  }
  return img;
}

/// Reads a 3D scalar field (any supported voxel type, converted to float,
/// NIfTI scaling applied), e.g. one indicator function of a multi-field input.
inline Scalar_image read_scalar_image(const std::string& path) {
  using namespace internal::image_io;
  Raw_volume v = read_raw_volume(path);
  Scalar_image img;
  img.dims = v.dims;
  img.spacing = v.spacing;
  img.origin = v.origin;
  img.voxel_type = voxel_name(v.type);
  img.warning = v.warning;
  const std::size_t n = v.dims[0] * v.dims[1] * v.dims[2];
  img.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x = value_at(v, i);
    if (v.slope != 1.0 || v.inter != 0.0) x = v.slope * x + v.inter;
    img.values[i] = float(x);
  }
  return img;
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_READ_LABEL_IMAGE_H
