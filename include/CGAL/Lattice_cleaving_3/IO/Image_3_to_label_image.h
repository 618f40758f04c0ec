// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Conversion CGAL::Image_3 -> Label_image. Including this header pulls in
// CGAL ImageIO (CGAL/Image_3.h); the rest of the package does not need it.
// Define CGAL_USE_ZLIB (or link CGAL::CGAL_ImageIO) to read .inr.gz with
// CGAL::Image_3::read.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_IMAGE_3_TO_LABEL_IMAGE_H
#define CGAL_LATTICE_CLEAVING_3_IO_IMAGE_3_TO_LABEL_IMAGE_H

#include <CGAL/Image_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Copies a scalar CGAL::Image_3 into a Label_image. Voxel (i,j,k) of the
/// Image_3 is at world point (i*vx + tx, j*vy + ty, k*vz + tz): that is the
/// voxel centre, so spacing = (vx,vy,vz) and origin = (tx,ty,tz). Integer
/// voxel types of 8, 16 or 32 bits are accepted; float/double only when all
/// values are integers. Throws std::invalid_argument otherwise.
inline Label_image label_image_from_Image_3(const CGAL::Image_3& image) {
  const _image* im = image.image();
  if (im == nullptr || image.data() == nullptr) throw std::invalid_argument("label_image_from_Image_3: empty Image_3");
  if (im->vdim != 1)
    throw std::invalid_argument("label_image_from_Image_3: vector image (vdim = " + std::to_string(im->vdim) +
                                "): a scalar label image is required");
  Label_image out;
  out.dims = {{std::size_t(image.xdim()), std::size_t(image.ydim()), std::size_t(image.zdim())}};
  out.spacing = {{image.vx(), image.vy(), image.vz()}};
  out.origin = {{double(image.tx()), double(image.ty()), double(image.tz())}};
  const std::size_t n = out.dims[0] * out.dims[1] * out.dims[2];
  if (n == 0) throw std::invalid_argument("label_image_from_Image_3: zero image dimension");
  out.labels.resize(n);
  const unsigned char* p = static_cast<const unsigned char*>(image.data());
  const std::size_t w = im->wdim;
  auto fetch = [&](std::size_t i) -> double {
    const unsigned char* q = p + i * w;
    if (im->wordKind == WK_FLOAT) {
      if (w == 4) { float v; std::memcpy(&v, q, 4); return double(v); }
      double v; std::memcpy(&v, q, 8); return v;
    }
    const bool s = im->sign == SGN_SIGNED;
    switch (w) {
      case 1: return s ? double(std::int8_t(*q)) : double(*q);
      case 2: { std::uint16_t u; std::memcpy(&u, q, 2); return s ? double(std::int16_t(u)) : double(u); }
      default: { std::uint32_t u; std::memcpy(&u, q, 4); return s ? double(std::int32_t(u)) : double(u); }
    }
  };
  if (im->wordKind == WK_FLOAT) {
    if (w != 4 && w != 8) throw std::invalid_argument("label_image_from_Image_3: unsupported float word size");
    out.voxel_type = w == 4 ? "float" : "double";
  } else if (im->wordKind == WK_FIXED) {
    if (w != 1 && w != 2 && w != 4)
      throw std::invalid_argument("label_image_from_Image_3: unsupported integer word size " + std::to_string(w));
    out.voxel_type = std::string(im->sign == SGN_SIGNED ? "int" : "uint") + std::to_string(8 * w);
  } else {
    throw std::invalid_argument("label_image_from_Image_3: unknown voxel word kind");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double v = fetch(i);
    if (!(v == std::floor(v)) || v < double(std::numeric_limits<std::int32_t>::min()) ||
        v > double(std::numeric_limits<std::int32_t>::max()))
      throw std::invalid_argument("label_image_from_Image_3: voxel type " + out.voxel_type +
                                  " with non-integer values: this looks like an indicator field, not a label image");
    out.labels[i] = std::int32_t(v);
  }
  return out;
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_IMAGE_3_TO_LABEL_IMAGE_H
