// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Sizing_grid: the largest cell size allowed at each voxel (physical
// units), from the local feature size (doc/sizing_field.md):
//
//   target(v) = clamp(min(lfs(v) / feature_scale, user(v)), min_cell_size, max_cell_size)
//   size(v)   = min_u target(u) + grading_rate * d(u, v)
//
// so size(v) <= size(u) + grading_rate * |v - u| for every pair of voxel
// centres, exactly. d is the 26-neighbour chamfer metric (steps of
// physical length |s|, weighted |s| / c) computed by one forward and one
// backward raster sweep (exact for a chamfer metric, linear time). c is
// the largest ratio of the chamfer norm to the Euclidean norm, so d <= the
// Euclidean distance and the limit holds; in return the effective rate lies
// between grading_rate / c and grading_rate (c = 1.128 for cubic voxels).
// Sizes are integers in units of a power-of-two quantum (min_cell_size /
// 4096 or finer), so the sweeps are exact integer arithmetic and the
// inequality holds bit for bit, not up to rounding.
//
// A voxel's value holds in its whole voxel: at(p) is the value of the voxel
// containing p (border voxels extend outside the image), and min_in_box is
// the exact minimum of at() over a box, answered by a min pyramid over
// 2^l blocks (1/7 of the level-0 memory).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_SIZING_GRID_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_SIZING_GRID_H

#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

struct Sizing_grid_options {
  double feature_scale = 1.0;
  double min_cell_size = 0;  // required, > 0
  double max_cell_size = std::numeric_limits<double>::infinity();
  double grading_rate = std::numeric_limits<double>::infinity();  // inf: no limit
  std::function<double(double, double, double)> sizing_field;     // optional cap, physical units
  // The tetrahedron budget's per-label floors (doc/grading.md, rules 5-6),
  // between fine_cell_size and min_cell_size, both optional:
  // - thin labels: at a voxel whose label has floor shift k
  //   (label_floors.h: chosen from the labels' mean thickness), the floor
  //   is min_cell_size / 2^k;
  // - small labels: the floor is halved until the voxel's label (or, for
  //   labels of fewer than min_steering_voxels voxels, the label's largest
  //   component; label_sizes(): that voxel count, times voxel_volume)
  //   holds two cells of it in volume: at a coarser floor it could vanish
  //   between vertices.
  //   Halving, not a jump to fine_cell_size, keeps the floors growing with
  //   min_cell_size, so the budget's predictions fall as it grows.
  const Default_init_vector<std::uint8_t>* label_floor_shift = nullptr;
  const Default_init_vector<std::uint32_t>* label_sizes = nullptr;
  double voxel_volume = 0;
  double fine_cell_size = 0;
};

/// Largest ratio of the 26-neighbour chamfer norm (step s costs |s|) to the
/// Euclidean norm: 1 / (distance from the origin to the nearest facet of
/// the convex hull of the 26 unit step directions).
inline double chamfer_ratio(const std::array<double, 3>& spacing) {
  std::vector<Vec3> p;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Vec3 s = {dx * spacing[0], dy * spacing[1], dz * spacing[2]};
        p.push_back((1.0 / std::sqrt(squared_length(s))) * s);
      }
  double ratio = 1.0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b)
      for (std::size_t c = b + 1; c < p.size(); ++c) {
        Vec3 n = vcross(p[b] - p[a], p[c] - p[a]);
        const double len = std::sqrt(squared_length(n));
        if (len < 1e-9) continue;
        n = (1.0 / len) * n;
        double h = vdot(n, p[a]);
        if (h < 0) {
          n = -1.0 * n;
          h = -h;
        }
        if (h < 1e-9) continue;
        bool supporting = true;
        for (const Vec3& q : p)
          if (vdot(n, q) > h + 1e-12) {
            supporting = false;
            break;
          }
        if (supporting) ratio = std::max(ratio, 1.0 / h);
      }
  return ratio;
}

class Sizing_grid {
  // Written in full by parallel loops: no zero fill.
  using Values = Default_init_vector<std::uint32_t>;

 public:
  Sizing_grid() = default;

  /// `lfs`: local feature size per voxel (x fastest, physical units, +inf
  /// allowed), e.g. from local_feature_size().
  Sizing_grid(const std::vector<float>& lfs, const std::array<std::size_t, 3>& dims,
              const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
              const Sizing_grid_options& options)
      : Sizing_grid(lfs, dims, spacing, origin, options, Sizing_grid()) {}

  /// The same, built in the storage of `recycled`, a grid no longer
  /// needed: the budget search builds one grid per size prediction
  /// (make_cleaved_mesh_3.h), and on a large image the first-touch page
  /// faults of fresh storage were a fifth of its time. Same values.
  Sizing_grid(const std::vector<float>& lfs, const std::array<std::size_t, 3>& dims,
              const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
              const Sizing_grid_options& options, Sizing_grid&& recycled)
      : dims_(dims), spacing_(spacing), origin_(origin), size_(std::move(recycled.size_)) {
    check(lfs.size(), options);
    choose_quantum(options);
    fill_targets(lfs, options);
    if (options.grading_rate < std::numeric_limits<double>::infinity()) limit_grading(options.grading_rate);
    build_pyramid(std::move(recycled.levels_));
  }

  /// Cell size at voxel (i, j, k).
  double voxel_size(std::size_t i, std::size_t j, std::size_t k) const {
    return double(size_[i + dims_[0] * (j + dims_[1] * k)]) * quantum_;
  }
  /// Cell size at p: the value of the voxel containing p.
  double at(double x, double y, double z) const {
    const double p[3] = {x, y, z};
    std::size_t idx[3];
    for (int a = 0; a < 3; ++a) idx[a] = voxel_index(p[a], a, 0.0);
    return voxel_size(idx[0], idx[1], idx[2]);
  }
  /// Exact minimum of at() over the box [lo, hi]: the minimum over the
  /// voxels whose closed extent meets the box.
  double min_in_box(const Vec3& lo, const Vec3& hi) const {
    std::array<std::size_t, 3> b0, b1;
    for (int a = 0; a < 3; ++a) {
      b0[std::size_t(a)] = voxel_index(std::min(lo[std::size_t(a)], hi[std::size_t(a)]), a, -0.5);
      b1[std::size_t(a)] = voxel_index(std::max(lo[std::size_t(a)], hi[std::size_t(a)]), a, +0.5);
    }
    return double(min_in_index_box(b0, b1)) * quantum_;
  }
  /// Exact minimum over the voxels (i, j, k) with b0 <= (i, j, k) <= b1 (clamped).
  std::uint32_t min_in_index_box(std::array<std::size_t, 3> b0, std::array<std::size_t, 3> b1) const {
    std::uint64_t best = std::numeric_limits<std::uint32_t>::max();
    visit_index_box(b0, b1, [&](int l, const std::array<std::size_t, 3>& b, const auto& q0, const auto& q1) {
      return lower(l, b, q0, q1, best, false);
    });
    return std::uint32_t(best);
  }

  /// Whether size > min_in_box(lo, hi) * tolerance (tolerance > 0), the
  /// same comparison bit for bit, without the exact minimum: the search
  /// skips every block whose minimum cannot decide it and stops at the
  /// first voxel that does. The octree asks this of every block it may
  /// split (octree_refinement.h); most blocks are far below or far above
  /// their size, where the minimum itself would be searched to the voxel.
  bool exceeds_min_in_box(const Vec3& lo, const Vec3& hi, double size, double tolerance) const {
    // The comparison is monotone in the voxel value v: it holds exactly for
    // v < t. Estimate t, then settle it with the comparison itself.
    constexpr std::uint64_t top = std::uint64_t(1) << 32;
    auto holds = [&](std::uint64_t v) { return size > double(v) * quantum_ * tolerance; };
    const double estimate = size / (quantum_ * tolerance);
    std::uint64_t t = !(estimate > 0)           ? 0
                      : estimate >= double(top) ? top
                                                : std::uint64_t(std::ceil(estimate));
    while (t > 0 && !holds(t - 1)) --t;
    while (t < top && holds(t)) ++t;
    if (t == 0) return false;
    std::array<std::size_t, 3> b0, b1;
    for (int a = 0; a < 3; ++a) {
      b0[std::size_t(a)] = voxel_index(std::min(lo[std::size_t(a)], hi[std::size_t(a)]), a, -0.5);
      b1[std::size_t(a)] = voxel_index(std::max(lo[std::size_t(a)], hi[std::size_t(a)]), a, +0.5);
    }
    return visit_index_box(b0, b1,
                           [&](int l, const std::array<std::size_t, 3>& b, const auto& q0, const auto& q1) {
                             return lower(l, b, q0, q1, t, true);
                           });
  }

  const std::array<std::size_t, 3>& dims() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }
  /// Sizes are multiples of this power of two.
  double quantum() const { return quantum_; }
  /// The chamfer-to-Euclidean ratio c of the grading limit (1 if none).
  double chamfer_factor() const { return chamfer_factor_; }
  double min_size() const { return double(levels_.back()[0]) * quantum_; }
  /// Bytes held (level 0 and the pyramid).
  std::size_t memory_bytes() const {
    std::size_t b = size_.size() * 4;
    for (const auto& l : levels_) b += l.size() * 4;
    return b;
  }

 private:
  void check(std::size_t n, const Sizing_grid_options& o) const {
    if (n == 0 || n != dims_[0] * dims_[1] * dims_[2])
      throw std::invalid_argument("Sizing_grid: the feature size does not have one value per voxel");
    if (!(o.min_cell_size > 0) || !std::isfinite(o.min_cell_size))
      throw std::invalid_argument("Sizing_grid: min_cell_size must be positive and finite");
    if (!(o.max_cell_size >= o.min_cell_size))
      throw std::invalid_argument("Sizing_grid: max_cell_size must be at least min_cell_size");
    if (!(o.feature_scale > 0) || !std::isfinite(o.feature_scale))
      throw std::invalid_argument("Sizing_grid: feature_scale must be positive and finite");
    if (!(o.grading_rate >= 0)) throw std::invalid_argument("Sizing_grid: grading_rate must be non-negative");
  }

  // No cell needs to be larger than the image: the effective maximum is at
  // most the box diagonal, so sizes fit 32 bits with a quantum of at most
  // min_cell_size / 4096.
  void choose_quantum(const Sizing_grid_options& o) {
    double diagonal = 0;
    for (int a = 0; a < 3; ++a) {
      const double e = double(dims_[std::size_t(a)]) * spacing_[std::size_t(a)];
      diagonal += e * e;
    }
    max_ = std::max(o.min_cell_size, std::min(o.max_cell_size, std::sqrt(diagonal)));
    int e = int(std::floor(std::log2(smallest_cell(o) / 4096.0)));
    if (max_ / std::ldexp(1.0, e) >= 2147483648.0) e = int(std::ceil(std::log2(max_ / 2147483648.0)));
    quantum_ = std::ldexp(1.0, e);
  }

  static double smallest_cell(const Sizing_grid_options& o) {
    return (o.label_sizes || o.label_floor_shift) && o.fine_cell_size > 0
               ? std::min(o.min_cell_size, o.fine_cell_size)
               : o.min_cell_size;
  }

  // The floor at voxel v, in quanta: min_cell_size, lowered for thin and
  // small labels (Sizing_grid_options) down to fine_cell_size.
  std::uint32_t floor_at(std::size_t v, std::uint32_t lo, std::uint32_t lo_fine,
                         const Sizing_grid_options& o) const {
    std::uint32_t f = lo;
    if (o.label_floor_shift) f = std::max(lo_fine, f >> std::min(31, int((*o.label_floor_shift)[v])));
    if (o.label_sizes) {
      // Halve (octree levels again) until the label holds two cells.
      const double volume = double((*o.label_sizes)[v]) * o.voxel_volume;
      // x * x * x, not std::pow (a tenth of the budget search): both are
      // exact wherever 2 x^3 can be as small as a label's volume.
      auto cube = [](double x) { return x * x * x; };
      while (f > lo_fine && 2 * cube(double(f) * quantum_) > volume) f = std::max(lo_fine, f >> 1);
    }
    return f;
  }

  void fill_targets(const std::vector<float>& lfs, const Sizing_grid_options& o) {
    const std::uint32_t lo = std::uint32_t(std::ceil(o.min_cell_size / quantum_));
    const std::uint32_t lo_fine = std::uint32_t(std::ceil(smallest_cell(o) / quantum_));
    if ((o.label_sizes && o.label_sizes->size() != lfs.size()) ||
        (o.label_floor_shift && o.label_floor_shift->size() != lfs.size()))
      throw std::invalid_argument("Sizing_grid: the label sizes do not have one value per voxel");
    const std::uint32_t hi = top_ = std::max(lo, std::uint32_t(std::floor(max_ / quantum_)));
    size_.resize(lfs.size());
    // Planes in parallel: the sizing field must answer concurrent calls.
    parallel_chunks(dims_[2], 1, [&](std::size_t k, std::size_t) {
      std::size_t v = dims_[0] * dims_[1] * k;
      for (std::size_t j = 0; j < dims_[1]; ++j)
        for (std::size_t i = 0; i < dims_[0]; ++i, ++v) {
          double t = double(lfs[v]) / o.feature_scale;
          if (o.sizing_field) {
            const double u =
                o.sizing_field(origin_[0] + double(i) * spacing_[0], origin_[1] + double(j) * spacing_[1],
                               origin_[2] + double(k) * spacing_[2]);
            if (std::isnan(u)) {
              std::ostringstream s;
              s << "Sizing_grid: the sizing field is NaN at voxel (" << i << ", " << j << ", " << k << ")";
              throw std::invalid_argument(s.str());
            }
            t = std::min(t, u);
          }
          const double q = std::floor(t / quantum_);  // NaN lfs counts as +inf
          const std::uint32_t floor = floor_at(v, lo, lo_fine, o);
          size_[v] = !(q < double(hi)) ? hi : (q > double(floor) ? std::uint32_t(q) : floor);
        }
    });
  }

  // Two raster sweeps of the 26-neighbour chamfer metric (min-plus closure).
  void limit_grading(double rate) {
    chamfer_factor_ = chamfer_ratio(spacing_) * (1 + 1e-9);
    struct Step {
      std::ptrdiff_t offset;
      int dx, dy, dz;
      std::uint64_t weight;
    };
    std::vector<Step> backward;  // neighbours earlier in raster order
    for (int dz = -1; dz <= 0; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dz == 0 && (dy > 0 || (dy == 0 && dx >= 0))) continue;
          const double len =
              std::sqrt(dx * dx * spacing_[0] * spacing_[0] + dy * dy * spacing_[1] * spacing_[1] +
                        dz * dz * spacing_[2] * spacing_[2]);
          const double w = std::floor(rate * len / (chamfer_factor_ * quantum_));
          backward.push_back(
              {std::ptrdiff_t(dx) + std::ptrdiff_t(dims_[0]) * (dy + std::ptrdiff_t(dims_[1]) * dz), dx, dy,
               dz, std::uint64_t(std::min(w, 4294967295.0))});
        }
    sweep(backward, +1);
    for (Step& s : backward) {
      s.offset = -s.offset;
      s.dx = -s.dx;
      s.dy = -s.dy;
      s.dz = -s.dz;
    }
    sweep(backward, -1);
  }

  /// One raster sweep of the chamfer limit, by wavefronts of rows
  /// (for_each_row_by_wavefront: a voxel reads its 13 neighbours earlier in
  /// the sweep), with the serial sweep's result.
  template <class Steps>
  void sweep(const Steps& steps, int direction) {
    for_each_row_by_wavefront(std::ptrdiff_t(dims_[1]), std::ptrdiff_t(dims_[2]), direction > 0,
                              [&](std::ptrdiff_t j, std::ptrdiff_t k) { sweep_row(steps, direction, j, k); });
  }

  /// The neighbours in the 12 earlier rows are final, so their minimum
  /// runs step by step along the row (branch-free, vectorisable); then the
  /// row's own predecessor as a running minimum. Integer min-plus: the
  /// order does not change the result. Every size is at most top_ <= 2^31:
  /// a step of weight >= top_ never wins, and below that a sum cannot
  /// wrap, so the loop needs no saturation (half the instructions where
  /// SSE2 has no unsigned 32-bit minimum).
  template <class Steps>
  void sweep_row(const Steps& steps, int direction, std::ptrdiff_t j, std::ptrdiff_t k) {
    const std::ptrdiff_t nx = std::ptrdiff_t(dims_[0]), ny = std::ptrdiff_t(dims_[1]),
                         nz = std::ptrdiff_t(dims_[2]);
    std::uint32_t* row = size_.data() + nx * (j + ny * k);
    std::uint32_t in_row = std::numeric_limits<std::uint32_t>::max();
    for (const auto& s : steps) {
      if (s.weight >= top_) continue;
      const std::uint32_t w = std::uint32_t(s.weight);
      if (s.dy == 0 && s.dz == 0) {
        in_row = w;
        continue;
      }
      if (j + s.dy < 0 || j + s.dy >= ny || k + s.dz < 0 || k + s.dz >= nz) continue;
      const std::uint32_t* from = row + s.offset;
      const std::ptrdiff_t i0 = std::max<std::ptrdiff_t>(0, -s.dx), i1 = std::min(nx, nx - s.dx);
      for (std::ptrdiff_t i = i0; i < i1; ++i) row[i] = std::min(row[i], from[i] + w);
    }
    if (in_row == std::numeric_limits<std::uint32_t>::max()) return;
    auto relax = [&](std::ptrdiff_t i, std::ptrdiff_t before) {
      const std::uint64_t candidate = std::uint64_t(row[before]) + in_row;
      if (candidate < row[i]) row[i] = std::uint32_t(candidate);
    };
    if (direction > 0)
      for (std::ptrdiff_t i = 1; i < nx; ++i) relax(i, i - 1);
    else
      for (std::ptrdiff_t i = nx - 2; i >= 0; --i) relax(i, i + 1);
  }

  /// `spare`: levels whose storage to reuse (a recycled grid's).
  void build_pyramid(std::vector<Values> spare) {
    levels_.clear();
    level_dims_.clear();
    std::array<std::size_t, 3> d = dims_;
    const Values* below = &size_;
    while (levels_.empty() || d[0] > 1 || d[1] > 1 || d[2] > 1) {
      const std::array<std::size_t, 3> u = {(d[0] + 1) / 2, (d[1] + 1) / 2, (d[2] + 1) / 2};
      Values level;
      if (levels_.size() < spare.size()) level = std::move(spare[levels_.size()]);
      level.resize(u[0] * u[1] * u[2]);
      // Planes of the coarser level in parallel, each node the minimum of
      // its (up to) eight children in the two planes below.
      parallel_chunks(u[2], 1, [&](std::size_t K, std::size_t) {
        for (std::size_t J = 0; J < u[1]; ++J)
          for (std::size_t I = 0; I < u[0]; ++I) {
            std::uint32_t m = std::numeric_limits<std::uint32_t>::max();
            for (std::size_t k = 2 * K; k < std::min(d[2], 2 * K + 2); ++k)
              for (std::size_t j = 2 * J; j < std::min(d[1], 2 * J + 2); ++j)
                for (std::size_t i = 2 * I; i < std::min(d[0], 2 * I + 2); ++i)
                  m = std::min(m, (*below)[i + d[0] * (j + d[1] * k)]);
            level[I + u[0] * (J + u[1] * K)] = m;
          }
      });
      levels_.push_back(std::move(level));
      level_dims_.push_back(u);
      below = &levels_.back();
      d = u;
    }
  }

  // Level 0 is the voxel grid; level l >= 1 is levels_[l-1].
  std::uint32_t node(int l, const std::array<std::size_t, 3>& b) const {
    if (l == 0) return size_[b[0] + dims_[0] * (b[1] + dims_[1] * b[2])];
    const auto& u = level_dims_[std::size_t(l - 1)];
    return levels_[std::size_t(l - 1)][b[0] + u[0] * (b[1] + u[1] * b[2])];
  }

  /// Calls f(level, block, b0, b1) on the blocks of the coarsest pyramid
  /// level at which the clamped index box [b0, b1] spans at most two
  /// blocks per axis, until f returns true; returns whether it did.
  template <class F>
  bool visit_index_box(std::array<std::size_t, 3> b0, std::array<std::size_t, 3> b1, const F& f) const {
    for (int a = 0; a < 3; ++a) {
      b1[std::size_t(a)] = std::min(b1[std::size_t(a)], dims_[std::size_t(a)] - 1);
      b0[std::size_t(a)] = std::min(b0[std::size_t(a)], b1[std::size_t(a)]);
    }
    int l = 0;
    while (l < int(levels_.size()) && !((b1[0] >> l) - (b0[0] >> l) <= 1 &&
                                        (b1[1] >> l) - (b0[1] >> l) <= 1 && (b1[2] >> l) - (b0[2] >> l) <= 1))
      ++l;
    for (std::size_t k = b0[2] >> l; k <= b1[2] >> l; ++k)
      for (std::size_t j = b0[1] >> l; j <= b1[1] >> l; ++j)
        for (std::size_t i = b0[0] >> l; i <= b1[0] >> l; ++i)
          if (f(l, std::array<std::size_t, 3>{i, j, k}, b0, b1)) return true;
    return false;
  }

  /// Lowers `best` to the minimum of the voxels of block b (level l)
  /// inside [q0, q1] where that is below it, skipping blocks whose minimum
  /// is not; with `first`, stops (returns true) at the first value found
  /// below `best`.
  bool lower(int l, const std::array<std::size_t, 3>& b, const std::array<std::size_t, 3>& q0,
             const std::array<std::size_t, 3>& q1, std::uint64_t& best, bool first) const {
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      const std::size_t lo = b[std::size_t(a)] << l, hi = ((b[std::size_t(a)] + 1) << l) - 1;
      if (hi < q0[std::size_t(a)] || lo > q1[std::size_t(a)]) return false;
      if (lo < q0[std::size_t(a)] || hi > q1[std::size_t(a)]) inside = false;
    }
    const std::uint32_t m = node(l, b);
    if (m >= best) return false;  // nothing below can lower it
    if (inside || l == 0) {
      best = m;
      return first;
    }
    const auto& d = l - 1 == 0 ? dims_ : level_dims_[std::size_t(l - 2)];
    for (int c = 0; c < 8; ++c) {
      const std::array<std::size_t, 3> child = {2 * b[0] + std::size_t(c & 1),
                                                2 * b[1] + std::size_t((c >> 1) & 1),
                                                2 * b[2] + std::size_t((c >> 2) & 1)};
      if (child[0] < d[0] && child[1] < d[1] && child[2] < d[2] && lower(l - 1, child, q0, q1, best, first))
        return true;
    }
    return false;
  }

  // Index of the voxel containing coordinate x on axis a, shifted by
  // `side` half voxels before rounding (so -0.5 / +0.5 give the first and
  // last voxel whose closed extent meets x), clamped to the image.
  std::size_t voxel_index(double x, int a, double side) const {
    const double u = (x - origin_[std::size_t(a)]) / spacing_[std::size_t(a)];
    const double r = side < 0 ? std::ceil(u - 0.5) : (side > 0 ? std::floor(u + 0.5) : std::floor(u + 0.5));
    if (!(r > 0)) return 0;
    const double top = double(dims_[std::size_t(a)] - 1);
    return r >= top ? dims_[std::size_t(a)] - 1 : std::size_t(r);
  }

  std::array<std::size_t, 3> dims_{};
  std::array<double, 3> spacing_{}, origin_{};
  double quantum_ = 1, max_ = 0, chamfer_factor_ = 1;
  std::uint32_t top_ = 0;  // the largest size, in quanta (fill_targets)
  Values size_;
  std::vector<Values> levels_;
  std::vector<std::array<std::size_t, 3>> level_dims_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_SIZING_GRID_H
