// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Sizing fields for graded meshing: a scalar volume of maximum cell sizes
// (physical units), sampled by trilinear interpolation, usable as
// CGAL::parameters::sizing_field(...).

#ifndef CGAL_LATTICE_CLEAVING_3_SIZING_FIELD_H
#define CGAL_LATTICE_CLEAVING_3_SIZING_FIELD_H

#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// A sizing field from a scalar volume: the value at a point is the
/// trilinear interpolation of the voxel values (voxel (i,j,k) at origin +
/// (i sx, j sy, k sz), clamped to the border outside), read as the largest
/// cell size allowed there. Throws std::invalid_argument when a value is
/// not a positive finite number.
inline std::function<double(double, double, double)> sizing_field_from_image(
    Scalar_image image, const std::string& name = "sizing field") {
  if (image.number_of_voxels() == 0) throw std::invalid_argument(name + ": the volume is empty");
  for (std::size_t v = 0; v < image.values.size(); ++v)
    if (!(image.values[v] > 0) || !std::isfinite(image.values[v])) {
      std::ostringstream s;
      s << name << ": voxel " << v << " has size " << image.values[v]
        << "; sizes must be positive and finite";
      throw std::invalid_argument(s.str());
    }
  auto data = std::make_shared<const Scalar_image>(std::move(image));
  return [data](double x, double y, double z) {
    const Scalar_image& im = *data;
    const double p[3] = {x, y, z};
    std::size_t i0[3], i1[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - im.origin[std::size_t(a)]) / im.spacing[std::size_t(a)];
      const double hi = double(im.dims[std::size_t(a)] - 1);
      const double c = std::min(std::max(u, 0.0), hi);
      const double f = std::floor(c);
      i0[a] = std::size_t(f);
      i1[a] = std::min(i0[a] + 1, im.dims[std::size_t(a)] - 1);
      t[a] = c - f;
    }
    double v = 0;
    for (int c = 0; c < 8; ++c) {
      const std::size_t i = (c & 1) ? i1[0] : i0[0], j = (c & 2) ? i1[1] : i0[1], k = (c & 4) ? i1[2] : i0[2];
      const double w =
          ((c & 1) ? t[0] : 1 - t[0]) * ((c & 2) ? t[1] : 1 - t[1]) * ((c & 4) ? t[2] : 1 - t[2]);
      v += w * double(im(i, j, k));
    }
    return v;
  };
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_SIZING_FIELD_H
