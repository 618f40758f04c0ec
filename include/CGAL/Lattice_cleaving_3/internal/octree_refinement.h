// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// When the adaptive octree splits a block (Octree_lattice_3, top-down):
//   - the block is larger than the size cap anywhere inside it
//     (max_cell_size, the user's sizing field);
//   - or it is not homogeneous (the domain's material is not constant on
//     it) and it is larger than the interface size inside it: the data's
//     sizing field when there is one, else the finest cell.
// Homogeneity is decided
//   - for label images exactly, from a pyramid of per-block labels
//     (Label_pyramid): the material at a point depends only on the
//     voxels within indicator_support_voxels() of the voxel containing it
//     (else from its smoothing degree, else 2), so a block is homogeneous when all
//     voxels of its dilated voxel box have one label;
//   - for other domains by sampling material_at at the fine lattice points
//     inside the block (streamed, nothing stored; stops at the first
//     difference).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_OCTREE_REFINEMENT_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_OCTREE_REFINEMENT_H

#include <CGAL/Lattice_cleaving_3/internal/Octree_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/geometry.h>
#include <CGAL/Lattice_cleaving_3/internal/label_pyramid.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

template <class D, class = void>
struct Has_voxel_labels : std::false_type {};
template <class D>
struct Has_voxel_labels<D, std::void_t<decltype(std::declval<const D&>().voxel_material(0, 0, 0)),
                                       decltype(std::declval<const D&>().dims())>> : std::true_type {};

template <class D, class = void>
struct Has_indicator_support : std::false_type {};
template <class D>
struct Has_indicator_support<D, std::void_t<decltype(std::declval<const D&>().indicator_support_voxels())>>
    : std::true_type {};

template <class D, class = void>
struct Has_smoothing_degree : std::false_type {};
template <class D>
struct Has_smoothing_degree<D, std::void_t<decltype(std::declval<const D&>().smoothing_degree())>>
    : std::true_type {};

/// Chebyshev radius (voxels) of the voxels the material at a point depends
/// on, around the voxel containing it: what the domain says; else, for the
/// B-spline windows of Labeled_image_cleaving_domain_3, 1 for degrees 1
/// and 2 (the window is the nearest voxel and its neighbours) and 2 for
/// degree 3 (floor - 1 .. floor + 2); else 2.
template <class D>
int indicator_support_voxels(const D& d) {
  if constexpr (Has_indicator_support<D>::value)
    return d.indicator_support_voxels();
  else if constexpr (Has_smoothing_degree<D>::value)
    return d.smoothing_degree() >= 3 ? 2 : 1;
  else
    return 2;
}

/// Sizes compare with this relative tolerance: a block exactly at its size
/// (up to rounding) is not split.
constexpr double size_tolerance = 1 + 1e-12;

struct Refinement_options {
  double min_cell_size = 0;                              // the finest cell (physical units)
  double max_cell_size = 0;                              // 0: no cap
  std::function<double(double, double, double)> sizing;  // user cap (physical units), optional
  // Whether a block of this size over a physical box is larger than the
  // data's sizing field somewhere in it (Sizing_grid::exceeds_min_in_box,
  // with size_tolerance): the largest cell a non-homogeneous
  // block may have; optional (then: min_cell_size).
  std::function<bool(const Vec3&, const Vec3&, double)> larger_than_interface;
};

/// The split predicate of the adaptive octree for one domain.
template <class Domain>
class Octree_refinement {
 public:
  using Point_3 = typename Domain::Point_3;

  Octree_refinement(const Domain& domain, const Vec3& lo, const Vec3& hi, const Vec3& fine_spacing,
                    Refinement_options options)
      : domain_(domain), lo_(lo), hi_(hi), h_(fine_spacing), options_(std::move(options)) {
    hmax_ = std::max({h_[0], h_[1], h_[2]});
    if constexpr (Has_voxel_labels<Domain>::value) {
      pyramid_ = std::make_unique<Label_pyramid<Domain>>(domain);
      margin_ = indicator_support_voxels(domain);
    }
  }

  /// The coarsest level the caps allow anywhere (max_cell_size).
  int max_level() const {
    int l = 0;
    while (l < Octree_lattice_3::max_levels &&
           !(options_.max_cell_size > 0 &&
             double(std::uint64_t(1) << (l + 1)) * hmax_ > options_.max_cell_size * size_tolerance))
      ++l;
    return l;
  }

  bool operator()(const Octree_block& b) {
    const double size = double(std::uint64_t(1) << b.level) * hmax_;
    Vec3 blo, bhi;
    box(b, blo, bhi);
    if (options_.sizing && size > sizing_min(blo, bhi) * size_tolerance) return true;
    // Interfaces: the data's sizing field, else the finest cell; for an
    // implicit domain the user's sizing field, when given, is the size
    // there too (it has no data to measure).
    if (!Has_voxel_labels<Domain>::value && options_.sizing) return false;
    const bool larger = options_.larger_than_interface ? options_.larger_than_interface(blo, bhi, size)
                                                       : size > options_.min_cell_size * size_tolerance;
    if (!larger) return false;
    return !homogeneous(b, blo, bhi);
  }

 private:
  void box(const Octree_block& b, Vec3& blo, Vec3& bhi) const {
    const std::uint32_t c[3] = {b.i, b.j, b.k};
    const double s = double(std::uint64_t(1) << b.level);
    for (std::size_t a = 0; a < 3; ++a) {
      blo[a] = lo_[a] + double(c[a]) * h_[a];
      bhi[a] = std::min(hi_[a], lo_[a] + (double(c[a]) + s) * h_[a]);
    }
  }

  /// The user's sizing field over the block: its minimum over the corners,
  /// the face centres and the centre.
  double sizing_min(const Vec3& blo, const Vec3& bhi) const {
    double m = std::numeric_limits<double>::infinity();
    for (int x = 0; x <= 2; ++x)
      for (int y = 0; y <= 2; ++y)
        for (int z = 0; z <= 2; ++z) {
          if ((x == 1) + (y == 1) + (z == 1) == 2) continue;  // edge midpoints: skip
          m = std::min(
              m, options_.sizing(blo[0] + 0.5 * x * (bhi[0] - blo[0]), blo[1] + 0.5 * y * (bhi[1] - blo[1]),
                                 blo[2] + 0.5 * z * (bhi[2] - blo[2])));
        }
    return m;
  }

  bool homogeneous(const Octree_block& b, const Vec3& blo, const Vec3& bhi) const {
    if constexpr (Has_voxel_labels<Domain>::value) {
      std::array<std::int64_t, 3> vlo, vhi;
      const auto& sp = domain_.spacing();
      const auto& org = domain_.origin();
      for (std::size_t a = 0; a < 3; ++a) {
        vlo[a] = std::int64_t(std::floor((blo[a] - org[a]) / sp[a] + 0.5 - 1e-9));
        vhi[a] = std::int64_t(std::floor((bhi[a] - org[a]) / sp[a] + 0.5 + 1e-9));
      }
      return pyramid_->is_uniform(vlo, vhi, margin_);
    } else {
      // Fine primal points (i..i+s)^3, then the cell centres.
      const std::int64_t s = std::int64_t(1) << b.level;
      const std::int64_t c[3] = {std::int64_t(b.i), std::int64_t(b.j), std::int64_t(b.k)};
      int first = -1;
      auto same = [&](double x, double y, double z) {
        const int m = domain_.material_at(Point_3(x, y, z));
        if (first < 0) first = m;
        return m == first;
      };
      auto coord = [&](std::size_t a, std::int64_t half) {
        const std::int64_t top = 2 * (c[a] + s);
        return half == top ? bhi[a] : lo_[a] + 0.5 * double(half) * h_[a];
      };
      for (int pass = 0; pass < 2; ++pass) {
        const std::int64_t start = pass == 0 ? 0 : 1, stop = pass == 0 ? 2 * s : 2 * s - 1;
        for (std::int64_t z = start; z <= stop; z += 2)
          for (std::int64_t y = start; y <= stop; y += 2)
            for (std::int64_t x = start; x <= stop; x += 2)
              if (!same(coord(0, 2 * c[0] + x), coord(1, 2 * c[1] + y), coord(2, 2 * c[2] + z))) return false;
      }
      return true;
    }
  }

  const Domain& domain_;
  Vec3 lo_, hi_, h_;
  Refinement_options options_;
  double hmax_ = 0;
  int margin_ = 0;
  std::unique_ptr<Label_pyramid<Domain>> pyramid_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_OCTREE_REFINEMENT_H
