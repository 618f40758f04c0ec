// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Plain image structs shared by the readers and the image domain. No
// dependencies beyond the standard library.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_LABEL_IMAGE_H
#define CGAL_LATTICE_CLEAVING_3_IO_LABEL_IMAGE_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// A 3D label image, x fastest.
struct Label_image {
  std::array<std::size_t, 3> dims{{0, 0, 0}};
  std::array<double, 3> spacing{{1.0, 1.0, 1.0}};
  std::array<double, 3> origin{{0.0, 0.0, 0.0}};
  std::vector<std::int32_t> labels;  ///< labels[i + dims[0]*(j + dims[1]*k)]
  std::string voxel_type;            ///< voxel type in the file: "uint8", "int16", "float", ...
  std::string warning;               ///< non-fatal remarks (ignored rotations, ...); empty if none

  std::size_t number_of_voxels() const { return dims[0] * dims[1] * dims[2]; }
  std::int32_t operator()(std::size_t i, std::size_t j, std::size_t k) const {
    return labels[i + dims[0] * (j + dims[1] * k)];
  }
};

/// A 3D scalar field (e.g. one indicator function), x fastest, same geometry
/// conventions as Label_image. NIfTI scl_slope/scl_inter are applied.
struct Scalar_image {
  std::array<std::size_t, 3> dims{{0, 0, 0}};
  std::array<double, 3> spacing{{1.0, 1.0, 1.0}};
  std::array<double, 3> origin{{0.0, 0.0, 0.0}};
  std::vector<float> values;
  std::string voxel_type;
  std::string warning;

  std::size_t number_of_voxels() const { return dims[0] * dims[1] * dims[2]; }
  float operator()(std::size_t i, std::size_t j, std::size_t k) const {
    return values[i + dims[0] * (j + dims[1] * k)];
  }
};

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_LABEL_IMAGE_H
