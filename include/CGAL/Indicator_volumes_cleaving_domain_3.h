// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Indicator_volumes_cleaving_domain_3<K>: a model of CleavingDomain_3
// given by one scalar volume (indicator function, e.g. a tissue probability
// map) per material, sampled by trilinear interpolation. See
// doc/concepts/CleavingDomain_3.md and doc/io_formats.md.

#ifndef CGAL_INDICATOR_VOLUMES_CLEAVING_DOMAIN_3_H
#define CGAL_INDICATOR_VOLUMES_CLEAVING_DOMAIN_3_H

#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#if defined(__GNUC__) || defined(__clang__)
#define LC3_INDICATOR_NOINLINE __attribute__((noinline))
#elif defined(_MSC_VER)
#define LC3_INDICATOR_NOINLINE __declspec(noinline)
#else
#define LC3_INDICATOR_NOINLINE
#endif

namespace CGAL {

/// Multi-material domain given by `n >= 1` scalar volumes on one voxel grid,
/// volume `m` being the indicator function of material `m`.
///
/// - Materials: index `m` is the `m`-th volume in the order given; its label
///   (`material_label(m)`, the material written to the mesh) is `m + 1`
///   unless a label vector is given.
/// - Geometry (as `Labeled_image_cleaving_domain_3`): voxel `(i,j,k)` is
///   centred at `origin + (i*sx, j*sy, k*sz)`; the box is the physical
///   extent `[origin - s/2, origin + (dims - 1/2) s]`. All volumes must have
///   the same dims, spacing and origin (the error names the two files).
/// - `indicator(m, p)`: trilinear interpolation of volume `m` between the
///   voxel centres; outside the centres' hull (the half-voxel rim of the box
///   and beyond) the coordinates are clamped, i.e. the border values extend.
/// - `material_at(p)`: argmax of the `n` interpolated values with ties to the
///   smallest index, computed with the very same arithmetic as `indicator()`.
/// - Values are stored as `float`, interleaved per voxel (`4 n` bytes per
///   voxel); NaN or infinite values are rejected when the volumes are given.
/// All const members are thread-safe and allocate nothing.
template <class K>
class Indicator_volumes_cleaving_domain_3 {
 public:
  using Geom_traits = K;
  using FT = typename K::FT;
  using Point_3 = typename K::Point_3;
  using Iso_cuboid_3 = typename K::Iso_cuboid_3;
  using Scalar_image = Lattice_cleaving_3::Scalar_image;

  /// Reads one scalar volume per material with
  /// `Lattice_cleaving_3::read_scalar_image` (NRRD, NIfTI-1, INR, MetaImage,
  /// VTK; NIfTI scaling applied), one at a time, so the peak memory is the
  /// interleaved storage plus one volume. Throws `std::runtime_error` naming
  /// the file on read errors, NaN/Inf values and mismatched grids.
  explicit Indicator_volumes_cleaving_domain_3(const std::vector<std::string>& paths, std::vector<int> labels = {}) {
    if (paths.empty()) throw std::invalid_argument("Indicator_volumes_cleaving_domain_3: no indicator volume given");
    n_ = int(paths.size());
    for (std::size_t m = 0; m < paths.size(); ++m) {
      const Scalar_image image = Lattice_cleaving_3::read_scalar_image(paths[m]);
      add(image, paths[m], int(m));
    }
    finish(std::move(labels));
  }

  /// Same, for a braced list of file names: `domain({"c1.nii.gz", "c2.nii.gz"})`.
  Indicator_volumes_cleaving_domain_3(std::initializer_list<std::string> paths, std::vector<int> labels = {})
      : Indicator_volumes_cleaving_domain_3(std::vector<std::string>(paths), std::move(labels)) {}

  /// From volumes in memory; `names[m]` (default "volume m") names volume
  /// `m` in error messages.
  Indicator_volumes_cleaving_domain_3(const std::vector<Scalar_image>& volumes, std::vector<std::string> names,
                                      std::vector<int> labels = {}) {
    if (volumes.empty())
      throw std::invalid_argument("Indicator_volumes_cleaving_domain_3: no indicator volume given");
    n_ = int(volumes.size());
    names.resize(volumes.size());
    for (std::size_t m = 0; m < volumes.size(); ++m) {
      if (names[m].empty()) names[m] = "volume " + std::to_string(m);
      add(volumes[m], names[m], int(m));
    }
    finish(std::move(labels));
  }

  explicit Indicator_volumes_cleaving_domain_3(const std::vector<Scalar_image>& volumes)
      : Indicator_volumes_cleaving_domain_3(volumes, std::vector<std::string>()) {}

  // ------------------------------------------------------------ concept
  int number_of_materials() const { return n_; }
  int material_label(int m) const { return labels_[std::size_t(m)]; }
  const Iso_cuboid_3& bbox() const { return box_; }
  /// Smallest voxel spacing.
  double sampling_step() const { return std::min(spacing_[0], std::min(spacing_[1], spacing_[2])); }

  double indicator(int m, const Point_3& p) const {
    Stencil s;
    stencil(p, s);
    return interpolate(s, m);
  }

  void indicators(const Point_3& p, const int* materials, int n, double* out) const {
    Stencil s;
    stencil(p, s);
    for (int i = 0; i < n; ++i) out[i] = interpolate(s, materials[i]);
  }

  /// Argmax of the indicators at `p`; ties go to the smallest material index.
  int material_at(const Point_3& p) const {
    Stencil s;
    stencil(p, s);
    int best = 0;
    double best_value = interpolate(s, 0);
    for (int m = 1; m < n_; ++m) {
      const double v = interpolate(s, m);
      if (v > best_value) {
        best = m;
        best_value = v;
      }
    }
    return best;
  }

  // ------------------------------------------------------------ extras
  const std::array<std::size_t, 3>& dims() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }
  std::size_t number_of_voxels() const { return dims_[0] * dims_[1] * dims_[2]; }
  /// Value of volume `m` at voxel (i,j,k), as stored.
  float value(int m, std::size_t i, std::size_t j, std::size_t k) const {
    return values_[(i + dims_[0] * (j + dims_[1] * k)) * std::size_t(n_) + std::size_t(m)];
  }
  /// Smallest and largest value of volume `m`.
  std::pair<float, float> value_range(int m) const { return ranges_[std::size_t(m)]; }
  /// Centre of voxel (i,j,k).
  Point_3 voxel_center(std::size_t i, std::size_t j, std::size_t k) const {
    return Point_3(origin_[0] + double(i) * spacing_[0], origin_[1] + double(j) * spacing_[1],
                   origin_[2] + double(k) * spacing_[2]);
  }
  /// Bytes used by the voxel storage.
  std::size_t storage_bytes() const { return values_.size() * sizeof(float); }

 private:
  struct Stencil {
    std::size_t off[8];
    double w[8];
  };

  static std::string dims_text(const std::array<std::size_t, 3>& d) {
    std::ostringstream s;
    s << d[0] << "x" << d[1] << "x" << d[2];
    return s.str();
  }

  void add(const Scalar_image& image, const std::string& name, int m) {
    const std::size_t n = image.dims[0] * image.dims[1] * image.dims[2];
    if (n == 0 || image.values.size() != n)
      throw std::runtime_error(name + ": empty indicator volume or value count differing from its dims");
    if (m == 0) {
      dims_ = image.dims;
      spacing_ = image.spacing;
      origin_ = image.origin;
      first_name_ = name;
      for (int a = 0; a < 3; ++a) {
        if (!(spacing_[std::size_t(a)] > 0.0) || !std::isfinite(spacing_[std::size_t(a)]))
          throw std::runtime_error(name + ": voxel spacing must be positive and finite");
        if (!std::isfinite(origin_[std::size_t(a)])) throw std::runtime_error(name + ": origin is not finite");
      }
      if (n > std::numeric_limits<std::size_t>::max() / std::size_t(n_))
        throw std::length_error(name + ": indicator volumes too large");
      values_.resize(n * std::size_t(n_));
    } else {
      if (image.dims != dims_)
        throw std::runtime_error("indicator volumes '" + first_name_ + "' (" + dims_text(dims_) + " voxels) and '" +
                                 name + "' (" + dims_text(image.dims) +
                                 " voxels) differ in size: all volumes must have the same dims");
      for (int a = 0; a < 3; ++a) {
        const double s = spacing_[std::size_t(a)];
        if (std::abs(image.spacing[std::size_t(a)] - s) > 1e-6 * s ||
            std::abs(image.origin[std::size_t(a)] - origin_[std::size_t(a)]) > 1e-6 * s) {
          std::ostringstream msg;
          msg << "indicator volumes '" << first_name_ << "' (spacing " << spacing_[0] << " " << spacing_[1] << " "
              << spacing_[2] << ", origin " << origin_[0] << " " << origin_[1] << " " << origin_[2] << ") and '"
              << name << "' (spacing " << image.spacing[0] << " " << image.spacing[1] << " " << image.spacing[2]
              << ", origin " << image.origin[0] << " " << image.origin[1] << " " << image.origin[2]
              << ") lie on different voxel grids: all volumes must have the same spacing and origin";
          throw std::runtime_error(msg.str());
        }
      }
    }
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (std::size_t v = 0; v < n; ++v) {
      const float x = image.values[v];
      if (!std::isfinite(x)) {
        std::ostringstream msg;
        const std::size_t i = v % dims_[0], j = (v / dims_[0]) % dims_[1], k = v / (dims_[0] * dims_[1]);
        msg << name << ": voxel (" << i << ", " << j << ", " << k << ") has the value " << (std::isnan(x) ? "NaN" : x > 0 ? "+Inf" : "-Inf")
            << ": indicator volumes must be finite everywhere";
        throw std::runtime_error(msg.str());
      }
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      values_[v * std::size_t(n_) + std::size_t(m)] = x;
    }
    ranges_.push_back({lo, hi});
  }

  void finish(std::vector<int> labels) {
    if (labels.empty())
      for (int m = 0; m < n_; ++m) labels.push_back(m + 1);
    if (labels.size() != std::size_t(n_))
      throw std::invalid_argument("Indicator_volumes_cleaving_domain_3: " + std::to_string(labels.size()) +
                                  " labels for " + std::to_string(n_) + " volumes");
    std::vector<int> sorted = labels;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw std::invalid_argument("Indicator_volumes_cleaving_domain_3: material labels must be distinct");
    labels_ = std::move(labels);
    for (int a = 0; a < 3; ++a) inv_spacing_[std::size_t(a)] = 1.0 / spacing_[std::size_t(a)];
    box_ = Iso_cuboid_3(origin_[0] - 0.5 * spacing_[0], origin_[1] - 0.5 * spacing_[1],
                        origin_[2] - 0.5 * spacing_[2], origin_[0] + (double(dims_[0]) - 0.5) * spacing_[0],
                        origin_[1] + (double(dims_[1]) - 0.5) * spacing_[1],
                        origin_[2] + (double(dims_[2]) - 0.5) * spacing_[2]);
  }

  // Lower voxel index and fraction along one axis; u in voxel units,
  // clamped to [0, dims-1] (NaN maps to 0).
  static void axis(double u, std::size_t n, std::size_t& i0, std::size_t& i1, double& t) {
    const double last = double(n - 1);
    if (!(u > 0.0)) u = 0.0;
    if (u > last) u = last;
    double f = std::floor(u);
    if (f > last - 1.0) f = std::max(0.0, last - 1.0);
    i0 = std::size_t(f);
    i1 = std::min(i0 + 1, n - 1);
    t = u - f;
  }

  void stencil(const Point_3& p, Stencil& s) const {
    std::size_t x0, x1, y0, y1, z0, z1;
    double tx, ty, tz;
    axis((CGAL::to_double(p.x()) - origin_[0]) * inv_spacing_[0], dims_[0], x0, x1, tx);
    axis((CGAL::to_double(p.y()) - origin_[1]) * inv_spacing_[1], dims_[1], y0, y1, ty);
    axis((CGAL::to_double(p.z()) - origin_[2]) * inv_spacing_[2], dims_[2], z0, z1, tz);
    const std::size_t nx = dims_[0], nxy = dims_[0] * dims_[1], n = std::size_t(n_);
    const std::size_t xs[2] = {x0, x1}, ys[2] = {y0 * nx, y1 * nx}, zs[2] = {z0 * nxy, z1 * nxy};
    const double wx[2] = {1.0 - tx, tx}, wy[2] = {1.0 - ty, ty}, wz[2] = {1.0 - tz, tz};
    int q = 0;
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a, ++q) {
          s.off[q] = (xs[a] + ys[b] + zs[c]) * n;
          s.w[q] = wz[c] * wy[b] * wx[a];
        }
  }

  // The one place where indicator values are computed, out of line so that
  // material_at(), indicator() and indicators() run bit-identical arithmetic.
  LC3_INDICATOR_NOINLINE double interpolate(const Stencil& s, int m) const {
    const float* base = values_.data() + m;
    double r = 0.0;
    for (int q = 0; q < 8; ++q) r += s.w[q] * double(base[s.off[q]]);
    return r;
  }

  int n_ = 0;
  std::array<std::size_t, 3> dims_{{0, 0, 0}};
  std::array<double, 3> spacing_{{1, 1, 1}}, origin_{{0, 0, 0}}, inv_spacing_{{1, 1, 1}};
  std::vector<float> values_;
  std::vector<std::pair<float, float>> ranges_;
  std::vector<int> labels_;
  std::string first_name_;
  Iso_cuboid_3 box_;
};

}  // namespace CGAL

#endif  // CGAL_INDICATOR_VOLUMES_CLEAVING_DOMAIN_3_H
