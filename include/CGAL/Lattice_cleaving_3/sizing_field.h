// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Sizing fields for graded meshing:
// - data_sizing_grid(domain, options): the cell size per voxel from the
//   local feature size of a label-image or indicator-volume domain
//   (doc/sizing_field.md);
// - sizing_field_from_image(volume): a scalar volume of maximum cell sizes
//   (physical units), sampled by trilinear interpolation, usable as the
//   sizing_field criterion.

#ifndef CGAL_LATTICE_CLEAVING_3_SIZING_FIELD_H
#define CGAL_LATTICE_CLEAVING_3_SIZING_FIELD_H

#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>
#include <CGAL/Lattice_cleaving_3/internal/feature_size.h>
#include <CGAL/Lattice_cleaving_3/internal/sizing_grid.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Cell size per voxel; see internal/sizing_grid.h.
using Sizing_grid = internal::Sizing_grid;
/// feature_scale, min_cell_size (required), max_cell_size, grading_rate, sizing_field.
using Sizing_grid_options = internal::Sizing_grid_options;

namespace internal {
template <class Domain, class = void>
struct Has_voxel_material : std::false_type {};
template <class Domain>
struct Has_voxel_material<Domain, decltype(void(std::declval<const Domain&>().voxel_material(0, 0, 0)))>
    : std::true_type {};
}  // namespace internal

/// Local feature size per voxel (physical units, x fastest) of a domain on
/// a voxel grid: a label image (anything with dims(), spacing() and
/// voxel_material(i, j, k)) or indicator volumes (value(m, i, j, k); the
/// argmax label of each voxel is used). Linear in the voxels, independent
/// of the number of labels; see doc/sizing_field.md.
template <class Domain>
std::vector<float> local_feature_size(const Domain& domain) {
  if constexpr (internal::Has_voxel_material<Domain>::value)
    return internal::local_feature_size(domain);
  else
    return internal::local_feature_size(internal::argmax_labels(domain));
}

/// The data-driven sizing field of a voxel-grid domain: per voxel
/// clamp(min(lfs / feature_scale, sizing_field), min_cell_size,
/// max_cell_size), limited by grading_rate (exactly Lipschitz).
template <class Domain>
Sizing_grid data_sizing_grid(const Domain& domain, const Sizing_grid_options& options) {
  return Sizing_grid(local_feature_size(domain), domain.dims(), domain.spacing(), domain.origin(), options);
}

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
