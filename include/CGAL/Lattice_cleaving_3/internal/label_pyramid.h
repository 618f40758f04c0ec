// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Label_pyramid: exact answer to "do all voxels of this voxel index box
// (dilated by a margin) have the same label?", for the top-down octree.
//
// Level l >= 2 stores, per aligned block of 2^l voxels per axis, its label
// if the block is uniform and `mixed` otherwise; a parent is uniform iff its
// children are uniform with one label. A query walks down from the level at
// which the box spans at most two blocks per axis: a mixed block inside the
// box answers "no" at once, a uniform block answers for all its voxels, and
// only mixed 4x4x4 blocks cut by the box's boundary are read voxel by voxel
// from the label source. Memory: 4 bytes per 64 voxels (1/14 of a one-byte
// label image, all levels included).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_PYRAMID_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_PYRAMID_H

#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// `Labels` has dims() and voxel_material(i, j, k) (e.g.
/// Labeled_image_cleaving_domain_3 or Voxel_labels); it must outlive the
/// pyramid.
template <class Labels>
class Label_pyramid {
 public:
  static constexpr std::uint32_t mixed = std::numeric_limits<std::uint32_t>::max();
  static constexpr int base_level = 2;

  explicit Label_pyramid(const Labels& labels) : labels_(&labels), dims_(labels.dims()) { build(); }

  /// True iff all voxels (i, j, k) with lo - margin <= (i, j, k) <= hi + margin
  /// (clamped to the image) have one label. `lo` and `hi` are voxel indices,
  /// signed so that boxes may reach outside the image.
  bool is_uniform(const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi,
                  std::int64_t margin = 0) const {
    std::array<std::size_t, 3> q0, q1;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t top = std::int64_t(dims_[std::size_t(a)]) - 1;
      const std::int64_t l = std::min(lo[std::size_t(a)], hi[std::size_t(a)]) - margin;
      const std::int64_t h = std::max(lo[std::size_t(a)], hi[std::size_t(a)]) + margin;
      q0[std::size_t(a)] = std::size_t(std::min(std::max<std::int64_t>(l, 0), top));
      q1[std::size_t(a)] = std::size_t(std::min(std::max<std::int64_t>(h, 0), top));
    }
    int l = base_level;
    while (l < top_level() && !((q1[0] >> l) - (q0[0] >> l) <= 1 && (q1[1] >> l) - (q0[1] >> l) <= 1 &&
                                (q1[2] >> l) - (q0[2] >> l) <= 1))
      ++l;
    std::uint32_t label = mixed;
    for (std::size_t k = q0[2] >> l; k <= q1[2] >> l; ++k)
      for (std::size_t j = q0[1] >> l; j <= q1[1] >> l; ++j)
        for (std::size_t i = q0[0] >> l; i <= q1[0] >> l; ++i)
          if (!visit(l, {i, j, k}, q0, q1, label)) return false;
    return true;
  }

  /// The label of a uniform box, or `mixed`.
  std::uint32_t uniform_label(const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi,
                              std::int64_t margin = 0) const {
    if (!is_uniform(lo, hi, margin)) return mixed;
    std::size_t idx[3];
    for (int a = 0; a < 3; ++a)
      idx[a] = std::size_t(
          std::min(std::max<std::int64_t>(std::min(lo[std::size_t(a)], hi[std::size_t(a)]) - margin, 0),
                   std::int64_t(dims_[std::size_t(a)]) - 1));
    return std::uint32_t(labels_->voxel_material(idx[0], idx[1], idx[2]));
  }

  std::size_t memory_bytes() const {
    std::size_t b = 0;
    for (const auto& l : levels_) b += l.size() * sizeof(std::uint32_t);
    return b;
  }

 private:
  int top_level() const { return base_level + int(levels_.size()) - 1; }

  void build() {
    std::array<std::size_t, 3> u;
    for (int a = 0; a < 3; ++a) u[std::size_t(a)] = (dims_[std::size_t(a)] + 3) / 4;
    std::vector<std::uint32_t> base(u[0] * u[1] * u[2], mixed);
    std::vector<std::uint8_t> seen(base.size(), 0);
    // Planes of blocks in parallel: each reads its own four voxel planes.
    parallel_chunks(u[2], 1, [&](std::size_t K, std::size_t) {
      for (std::size_t k = 4 * K; k < std::min(dims_[2], 4 * K + 4); ++k)
        for (std::size_t j = 0; j < dims_[1]; ++j)
          for (std::size_t i = 0; i < dims_[0]; ++i) {
            const std::size_t b = i / 4 + u[0] * (j / 4 + u[1] * K);
            const std::uint32_t m = std::uint32_t(labels_->voxel_material(i, j, k));
            if (!seen[b]) {
              seen[b] = 1;
              base[b] = m;
            } else if (base[b] != m) {
              base[b] = mixed;
            }
          }
    });
    levels_.push_back(std::move(base));
    level_dims_.push_back(u);
    while (u[0] > 1 || u[1] > 1 || u[2] > 1) {
      const std::array<std::size_t, 3> p = {(u[0] + 1) / 2, (u[1] + 1) / 2, (u[2] + 1) / 2};
      std::vector<std::uint32_t> up(p[0] * p[1] * p[2], mixed);
      std::vector<std::uint8_t> first(up.size(), 1);
      const std::vector<std::uint32_t>& below = levels_.back();
      for (std::size_t k = 0; k < u[2]; ++k)
        for (std::size_t j = 0; j < u[1]; ++j)
          for (std::size_t i = 0; i < u[0]; ++i) {
            const std::size_t b = i / 2 + p[0] * (j / 2 + p[1] * (k / 2));
            const std::uint32_t m = below[i + u[0] * (j + u[1] * k)];
            if (first[b]) {
              first[b] = 0;
              up[b] = m;
            } else if (up[b] != m) {
              up[b] = mixed;
            }
          }
      levels_.push_back(std::move(up));
      level_dims_.push_back(p);
      u = p;
    }
  }

  // Same label so far (`label`, mixed = none seen yet): false as soon as two differ.
  bool visit(int l, const std::array<std::size_t, 3>& b, const std::array<std::size_t, 3>& q0,
             const std::array<std::size_t, 3>& q1, std::uint32_t& label) const {
    const auto& d = level_dims_[std::size_t(l - base_level)];
    if (b[0] >= d[0] || b[1] >= d[1] || b[2] >= d[2]) return true;
    bool inside = true;
    std::array<std::size_t, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[std::size_t(a)] = std::max(b[std::size_t(a)] << l, q0[std::size_t(a)]);
      hi[std::size_t(a)] = std::min(((b[std::size_t(a)] + 1) << l) - 1, q1[std::size_t(a)]);
      if (lo[std::size_t(a)] > hi[std::size_t(a)]) return true;
      const std::size_t end = std::min(((b[std::size_t(a)] + 1) << l) - 1, dims_[std::size_t(a)] - 1);
      if (lo[std::size_t(a)] != b[std::size_t(a)] << l || hi[std::size_t(a)] != end) inside = false;
    }
    const std::uint32_t m = levels_[std::size_t(l - base_level)][b[0] + d[0] * (b[1] + d[1] * b[2])];
    if (m != mixed) return agree(label, m);
    if (inside) return false;  // (blocks are clipped to the image)
    if (l == base_level) {
      for (std::size_t k = lo[2]; k <= hi[2]; ++k)
        for (std::size_t j = lo[1]; j <= hi[1]; ++j)
          for (std::size_t i = lo[0]; i <= hi[0]; ++i)
            if (!agree(label, std::uint32_t(labels_->voxel_material(i, j, k)))) return false;
      return true;
    }
    for (int c = 0; c < 8; ++c)
      if (!visit(l - 1,
                 {2 * b[0] + std::size_t(c & 1), 2 * b[1] + std::size_t((c >> 1) & 1),
                  2 * b[2] + std::size_t((c >> 2) & 1)},
                 q0, q1, label))
        return false;
    return true;
  }

  static bool agree(std::uint32_t& label, std::uint32_t m) {
    if (label == mixed) label = m;
    return label == m;
  }

  const Labels* labels_;
  std::array<std::size_t, 3> dims_;
  std::vector<std::vector<std::uint32_t>> levels_;  // levels_[0] is base_level
  std::vector<std::array<std::size_t, 3>> level_dims_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_PYRAMID_H
