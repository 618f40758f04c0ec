// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Local feature size of a label image, per voxel, in time linear in the
// voxels and independent of the number of labels (doc/sizing_field.md).
//
// 1. Interface: the voxel faces between two voxels of different labels. One
//    exact Euclidean feature transform (Felzenszwalb-Huttenlocher lower
//    envelopes, separable, anisotropic spacing) per face orientation gives
//    every voxel centre its nearest interface face centre. All labels at
//    once: the interface of every region is in the one site set.
// 2. Medial axis, three rules:
//    - pairs: for the pairs (v, u) of 6-neighbours whose nearest faces A, B
//      differ, the point m of segment vu equidistant from A and B
//      sees the faces (as squares) under an angle; at least `medial_angle`
//      (120 degrees), and no face around nearer to m, marks the voxel
//      nearer to m. Opposite walls (slabs, one-voxel sheets, tubes)
//      subtend 180 degrees; staircase corners of voxel surfaces 90.
//    - depth maxima: a voxel at least as deep as its 26 neighbours of the
//      same label (centres of round regions falling between voxels).
//    - scale-axis pruning: a marked voxel whose ball, scaled by 1.5, lies in
//      the scaled ball of a deeper voxel of its region is a voxel-scale bump
//      on a thicker part, not a thin part; it is unmarked.
// 3. A second exact EDT from the marked voxels: distance to the medial axis.
// 4. lfs(v) = d_interface(v) + d_medial(v). At the interface it is the
//    distance to the medial axis (Cleaver's definition); inside a region it
//    is the local thickness (constant across a slab, the radius in a ball)
//    instead of collapsing to 0 on the medial axis. By the triangle
//    inequality it is never below the lfs of the nearest interface point.
//
// Parallel (doc/parallel.md): the rows of each separable pass, the voxel
// loops and the medial rules are split into fixed chunks that write
// disjoint voxels; the raster sweeps of the pruning run by wavefronts.
//
// Memory: 14 bytes per voxel at the peak (labels 2, two face-offset arrays
// 6 + 6), 13 after the transform; the result is 4 bytes per voxel.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_FEATURE_SIZE_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_FEATURE_SIZE_H

#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// One material index per voxel (x fastest), with the accessors of the
/// label-image domain that the sizing code reads: dims(), spacing(),
/// origin(), voxel_material(i, j, k).
class Voxel_labels {
 public:
  Voxel_labels(const std::array<std::size_t, 3>& dims, const std::array<double, 3>& spacing,
               const std::array<double, 3>& origin)
      : dims_(dims), spacing_(spacing), origin_(origin), labels_(dims[0] * dims[1] * dims[2], 0) {}
  const std::array<std::size_t, 3>& dims() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }
  int voxel_material(std::size_t i, std::size_t j, std::size_t k) const {
    return labels_[i + dims_[0] * (j + dims_[1] * k)];
  }
  void set(std::size_t i, std::size_t j, std::size_t k, int m) {
    labels_[i + dims_[0] * (j + dims_[1] * k)] = std::uint16_t(m);
  }
  const std::vector<std::uint16_t>& data() const { return labels_; }

 private:
  std::array<std::size_t, 3> dims_;
  std::array<double, 3> spacing_, origin_;
  std::vector<std::uint16_t> labels_;
};

/// Material of each voxel of an indicator-volume domain: the argmax of the
/// values stored at the voxel, ties to the smallest index (what the
/// domain's material_at() gives at the voxel centre).
template <class Indicator_domain>
Voxel_labels argmax_labels(const Indicator_domain& domain) {
  const int n = domain.number_of_materials();
  if (n > 65536) throw std::invalid_argument("feature size: more than 65536 indicator volumes");
  const auto& d = domain.dims();
  Voxel_labels labels(d, domain.spacing(), domain.origin());
  parallel_chunks(d[2], 1, [&](std::size_t k, std::size_t) {
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) {
        int best = 0;
        float best_value = domain.value(0, i, j, k);
        for (int m = 1; m < n; ++m) {
          const float v = domain.value(m, i, j, k);
          if (v > best_value) {
            best = m;
            best_value = v;
          }
        }
        labels.set(i, j, k, best);
      }
  });
  return labels;
}

/// Labels copied to 2 bytes per voxel (x fastest): the passes read them in
/// every direction, and a flat array is what makes that cheap.
template <class Labels>
std::vector<std::uint16_t> compact_labels(const Labels& labels) {
  const auto& d = labels.dims();
  std::vector<std::uint16_t> out(d[0] * d[1] * d[2]);
  parallel_chunks(d[2], 1, [&](std::size_t k, std::size_t) {
    std::size_t v = d[0] * d[1] * k;
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i, ++v) {
        const int m = labels.voxel_material(i, j, k);
        if (m < 0 || m > 65535) throw std::invalid_argument("feature size: material index out of 0..65535");
        out[v] = std::uint16_t(m);
      }
  });
  return out;
}

/// Offset from a voxel centre to the centre of its nearest interface face,
/// in half voxels per axis (a face centre has exactly one odd component).
/// Trivial, so that big arrays of it are allocated without a constructor pass.
struct Face_offset {
  static constexpr std::int16_t none = std::numeric_limits<std::int16_t>::min();
  std::int16_t d[3];
  bool empty() const { return d[0] == none; }
  static Face_offset nothing() { return {{none, 0, 0}}; }
};

// Default_init_allocator (parallel.h): the passes write every element
// before reading it, and zeroing 100 MB is not free.
using Face_offsets = std::vector<Face_offset, Default_init_allocator<Face_offset>>;

/// The voxel grid: dims, spacing, strides.
class Voxel_grid {
 public:
  Voxel_grid(const std::array<std::size_t, 3>& dims, const std::array<double, 3>& spacing)
      : dims_(dims), spacing_(spacing) {
    n_ = dims[0] * dims[1] * dims[2];
    if (n_ == 0) throw std::invalid_argument("feature size: empty volume");
    for (int a = 0; a < 3; ++a) {
      if (dims[std::size_t(a)] > 16000)
        throw std::length_error("feature size: more than 16000 voxels along an axis (offsets are 16-bit)");
      half2_[std::size_t(a)] = 0.25 * spacing[std::size_t(a)] * spacing[std::size_t(a)];
      // The terms of squared_length() for every offset of the grid,
      // computed as the formula does (same bits): a load instead of a
      // conversion and two products, in the hottest expression of the file.
      const int reach = 2 * int(dims[std::size_t(a)]);
      auto& table = square_[std::size_t(a)];
      table.resize(std::size_t(2 * reach + 1));
      for (int h = -reach; h <= reach; ++h) table[std::size_t(h + reach)] = half2_[std::size_t(a)] * h * h;
      centre_[std::size_t(a)] = table.data() + reach;
    }
    stride_ = {1, dims[0], dims[0] * dims[1]};
  }
  // centre_ points into square_.
  Voxel_grid(const Voxel_grid&) = delete;
  Voxel_grid& operator=(const Voxel_grid&) = delete;
  std::size_t size() const { return n_; }
  const std::array<std::size_t, 3>& dims() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<std::size_t, 3>& stride() const { return stride_; }
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return i + dims_[0] * (j + dims_[1] * k);
  }

  /// Squared physical length of an offset (+inf when empty) between a
  /// voxel centre and a point of the grid (|f.d[a]| <= 2 dims[a]):
  /// half2[0] f.d[0]^2 + half2[1] f.d[1]^2 + half2[2] f.d[2]^2.
  double squared_length(const Face_offset& f) const {
    if (f.empty()) return std::numeric_limits<double>::infinity();
    return centre_[0][f.d[0]] + centre_[1][f.d[1]] + centre_[2][f.d[2]];
  }
  /// Physical position (relative to the centre of voxel 0) of the point at
  /// half-voxel coordinates h.
  std::array<double, 3> position(const std::array<long, 3>& h) const {
    return {0.5 * spacing_[0] * double(h[0]), 0.5 * spacing_[1] * double(h[1]),
            0.5 * spacing_[2] * double(h[2])};
  }

 private:
  std::array<std::size_t, 3> dims_, stride_;
  std::array<double, 3> spacing_, half2_;
  std::array<std::vector<double>, 3> square_;  // half2[a] h^2 for h = -2 dims[a] .. 2 dims[a]
  std::array<const double*, 3> centre_;        // at h = 0
  std::size_t n_ = 0;
};

/// Scratch space of the 1D lower envelopes (one row): the parabolas'
/// positions, heights and keys, the envelope, and the candidate offsets and
/// integer positions of a feature pass.
struct Envelope_scratch {
  std::vector<double> position, height, key, z;
  std::vector<int> v, site;
  Face_offsets cand;
  void resize(std::size_t n) {
    cand.resize(n);
    position.resize(n);
    height.resize(n);
    key.resize(n);
    z.resize(n + 1);
    v.resize(n);
    site.resize(n);
  }
};

/// Felzenszwalb-Huttenlocher: the lower envelope of the m >= 1 parabolas
/// s2 (x - position[q])^2 + height[q] (positions strictly increasing; the
/// caller fills position and key[q] = height[q] + s2 position[q]^2, in the
/// loop that collects the sites), evaluated at x = 0 .. n-1 in increasing
/// order: emit(x, q) with q the index of the lowest one. O(m + n).
template <class Emit>
void lower_envelope(Envelope_scratch& e, int m, int n, double s2, Emit emit) {
  const double* p = e.position.data();
  const double* key = e.key.data();
  int* v = e.v.data();
  double* z = e.z.data();
  const double inf = std::numeric_limits<double>::infinity();
  const double s2_2 = 2 * s2;
  auto meet = [&](int q, int r) {  // abscissa from which parabola q is below r (p[q] > p[r])
    return (key[q] - key[r]) / (s2_2 * (p[q] - p[r]));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < m; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) s = meet(q, v[--k]);
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int x = 0; x < n; ++x) {
    while (z[k + 1] < double(x)) ++k;
    emit(x, v[k]);
  }
}

/// The store of most passes: out[v] = result.
template <class Array>
auto assign_to(Array& out) {
  return [&out](std::size_t v, const typename Array::value_type& result) { out[v] = result; };
}

/// Runs f(scratch, in_row, out_row, n) on every row along axis a of `in`.
/// in_row is the row of `in`, contiguous; f writes the row's results to
/// out_row and returns true, or returns false when the row stays as it is
/// (no sites: many rows of the second EDT's first pass). store(v, result)
/// then puts the result of each voxel v in place (`in` may be the array
/// written): an assignment, or the merge of the feature transform or the
/// final sum of the lfs, each saving a pass over the volume. Rows along x
/// are read in place; rows along y and z are gathered 16 at a time
/// (consecutive x), so that memory is read in cache lines. Rows are
/// independent: the planes normal to the third axis run in parallel, each
/// with its own buffers and scratch.
template <class Out_value, class In, class F, class Store>
void for_each_row(const Voxel_grid& g, int a, const In& in, F f, Store store) {
  using In_value = typename In::value_type;
  const std::size_t n = g.dims()[std::size_t(a)], st = g.stride()[std::size_t(a)];
  const std::size_t block = a == 0 ? 1 : 16;
  const std::size_t b_axis = a == 0 ? 1 : 0, c_axis = a == 2 ? 1 : 2;
  const std::size_t nb = g.dims()[b_axis], nc = g.dims()[c_axis], sb = g.stride()[b_axis];
  parallel_chunks(nc, 1, [&](std::size_t c, std::size_t) {
    std::vector<In_value, Default_init_allocator<In_value>> in_buffer(a == 0 ? 0 : n * block);
    std::vector<Out_value, Default_init_allocator<Out_value>> out_buffer(n * block);
    std::array<bool, 16> written;
    Envelope_scratch e;
    e.resize(n);
    for (std::size_t b0 = 0; b0 < nb; b0 += block) {
      const std::size_t count = std::min(block, nb - b0);
      const std::size_t base = b0 * sb + c * g.stride()[c_axis];
      if (a == 0) {
        if (f(e, in.data() + base, out_buffer.data(), n))
          for (std::size_t t = 0; t < n; ++t) store(base + t, out_buffer[t]);
        continue;
      }
      for (std::size_t t = 0; t < n; ++t)
        for (std::size_t b = 0; b < count; ++b) in_buffer[b * n + t] = in[base + b * sb + t * st];
      bool any = false;
      for (std::size_t b = 0; b < count; ++b)
        any |= written[b] = f(e, in_buffer.data() + b * n, out_buffer.data() + b * n, n);
      if (!any) continue;
      for (std::size_t t = 0; t < n; ++t)
        for (std::size_t b = 0; b < count; ++b)
          if (written[b]) store(base + b * sb + t * st, out_buffer[b * n + t]);
    }
  });
}

/// f(v) for every voxel index v, in parallel (f writes voxel v only).
template <class F>
void for_each_voxel(const Voxel_grid& g, F f) {
  parallel_chunks(g.size(), std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) f(v);
  });
}

/// `f` with component A set to `value`. The axis is a template parameter
/// so that the offset is built in registers: a component written at a
/// run-time index goes through memory, and the wider load of the whole
/// offset after it stalls on store forwarding (a quarter of a pass).
template <int A>
Face_offset with_component(Face_offset f, int value) {
  f.d[A] = std::int16_t(value);
  return f;
}

/// First pass of the feature transform of the faces normal to axis O:
/// along O, the sites are the faces between differing neighbours, read
/// from the labels (site q at t + 1/2 between voxels t and t + 1).
template <int O>
void face_pass(const Voxel_grid& g, const std::vector<std::uint16_t>& labels, Face_offsets& out) {
  out.resize(g.size());
  const double s = g.spacing()[std::size_t(O)], s2 = s * s;
  const Face_offset zero = {{0, 0, 0}};
  auto row_pass = [&](Envelope_scratch& e, const std::uint16_t* row, Face_offset* result, std::size_t n) {
    int m = 0;
    for (std::size_t t = 0; t + 1 < n; ++t)
      if (row[t] != row[t + 1]) {
        const double p = double(t) + 0.5;
        e.position[std::size_t(m)] = p;
        e.key[std::size_t(m)] = s2 * p * p;  // height 0
        e.site[std::size_t(m)] = int(t);
        ++m;
      }
    if (m == 0) {
      std::fill(result, result + n, Face_offset::nothing());
      return true;
    }
    lower_envelope(e, m, int(n), s2, [&](int x, int q) {
      result[x] = with_component<O>(zero, 2 * (e.site[std::size_t(q)] - x) + 1);
    });
    return true;
  };
  for_each_row<Face_offset>(g, O, labels, row_pass, assign_to(out));
}

/// A later pass of the feature transform along axis A: each voxel takes,
/// among the faces held by the voxels of its row of `in`, the nearest, and
/// stores it by store(v, face).
template <int A, class Store>
void feature_pass(const Voxel_grid& g, const Face_offsets& in, Store store) {
  const double s = g.spacing()[std::size_t(A)], s2 = s * s;
  auto row_pass = [&](Envelope_scratch& e, const Face_offset* row, Face_offset* result, std::size_t n) {
    int m = 0;
    for (std::size_t t = 0; t < n; ++t) {
      if (row[t].empty()) continue;
      const double p = double(t);
      e.position[std::size_t(m)] = p;
      e.key[std::size_t(m)] = g.squared_length(row[t]) + s2 * p * p;  // row[t].d[A] == 0 here
      e.site[std::size_t(m)] = int(t);
      e.cand[std::size_t(m)] = row[t];
      ++m;
    }
    if (m == 0) return false;
    lower_envelope(e, m, int(n), s2, [&](int x, int q) {
      result[x] = with_component<A>(e.cand[std::size_t(q)], 2 * (e.site[std::size_t(q)] - x));
    });
    return true;
  };
  for_each_row<Face_offset>(g, A, in, row_pass, store);
}

/// Exact Euclidean feature transform of the interface: for every voxel the
/// offset to the nearest interface face centre (empty if the image has one
/// label). Nine separable passes, three per face orientation; the last pass
/// of the second and third orientations merges into the first's result by
/// distance as it stores.
inline Face_offsets interface_feature_transform(const Voxel_grid& g,
                                                const std::vector<std::uint16_t>& labels) {
  Face_offsets best, ft;
  auto nearer = [&](std::size_t v, const Face_offset& f) {
    if (!f.empty() && g.squared_length(f) < g.squared_length(best[v])) best[v] = f;
  };
  face_pass<0>(g, labels, best);
  feature_pass<1>(g, best, assign_to(best));
  feature_pass<2>(g, best, assign_to(best));
  face_pass<1>(g, labels, ft);
  feature_pass<2>(g, ft, assign_to(ft));
  feature_pass<0>(g, ft, nearer);
  face_pass<2>(g, labels, ft);
  feature_pass<0>(g, ft, assign_to(ft));
  feature_pass<1>(g, ft, nearer);
  return best;
}

template <class Labels>
Face_offsets interface_feature_transform(const Labels& labels) {
  return interface_feature_transform(Voxel_grid(labels.dims(), labels.spacing()), compact_labels(labels));
}

/// Exact squared Euclidean distance transform in place: `values` holds 0
/// at the sites and +inf elsewhere (any finite heights work: the result is
/// min_u |v - u|^2 + values[u]). Three separable passes; the last stores by
/// finish(v, squared distance), except in rows with no finite value, which
/// stay +inf.
template <class Finish>
void squared_distance_transform(const Voxel_grid& g, std::vector<float>& values, Finish finish) {
  for (int a = 0; a < 3; ++a) {
    const double s = g.spacing()[std::size_t(a)], s2 = s * s;
    auto row_pass = [&](Envelope_scratch& e, const float* row, float* result, std::size_t n) {
      int m = 0;
      for (std::size_t t = 0; t < n; ++t) {
        if (!(row[t] < std::numeric_limits<float>::infinity())) continue;
        const double p = double(t), h = double(row[t]);
        e.position[std::size_t(m)] = p;
        e.height[std::size_t(m)] = h;
        e.key[std::size_t(m)] = h + s2 * p * p;
        ++m;
      }
      if (m == 0) return false;
      lower_envelope(e, m, int(n), s2, [&](int x, int q) {
        const double dx = (double(x) - e.position[std::size_t(q)]) * s;
        result[x] = float(dx * dx + e.height[std::size_t(q)]);
      });
      return true;
    };
    if (a < 2)
      for_each_row<float>(g, a, values, row_pass, assign_to(values));
    else
      for_each_row<float>(g, a, values, row_pass, finish);
  }
}

/// The squared distances themselves.
inline void squared_distance_transform(const Voxel_grid& g, std::vector<float>& values) {
  squared_distance_transform(g, values, assign_to(values));
}

struct Feature_size_options {
  /// Two nearest interface faces seen under at least this angle (degrees)
  /// from the point between them make a medial-axis point.
  double medial_angle = 120.0;
  /// Scale-axis pruning: a medial voxel m of depth r(m) (distance to the
  /// interface) is unmarked when a voxel w of its region has
  /// scale * r(w) - d(w, m) > scale * r(m) + tolerance. 0 disables it.
  double scale = 1.5;
  /// Of the pruning, in units of the smallest spacing.
  double tolerance = 0.25;
};

/// What the medial-axis rules read: labels, grid, feature transform.
struct Medial_input {
  Medial_input(const Voxel_grid& grid, const std::vector<std::uint16_t>& l, const Face_offsets& f,
               const Feature_size_options& options)
      : g(grid), labels(l), ft(f) {
    std::array<double, 3> s = g.spacing();
    std::sort(s.begin(), s.end());
    face_radius = 0.5 * std::sqrt(s[1] * s[1] + s[2] * s[2]);
    cos_limit = std::cos(options.medial_angle * 3.14159265358979323846 / 180.0);
    separation = std::sqrt(2 * (1 - cos_limit));
  }
  const Voxel_grid& g;
  const std::vector<std::uint16_t>& labels;
  const Face_offsets& ft;
  double face_radius, cos_limit, separation;

  std::array<long, 3> site(std::size_t i, std::size_t j, std::size_t k) const {
    const Face_offset& f = ft[g.index(i, j, k)];
    return {2 * long(i) + f.d[0], 2 * long(j) + f.d[1], 2 * long(k) + f.d[2]};
  }
  /// The point of the face (a square of the voxel grid) centred at half-voxel
  /// coordinates h nearest to m (physical).
  std::array<double, 3> nearest_face_point(const std::array<long, 3>& h,
                                           const std::array<double, 3>& m) const {
    std::array<double, 3> p = g.position(h);
    for (std::size_t a = 0; a < 3; ++a)
      if (h[a] % 2 == 0) {  // an axis along the face
        const double r = 0.5 * g.spacing()[a];
        p[a] = std::min(std::max(m[a], p[a] - r), p[a] + r);
      }
    return p;
  }
  double squared_distance_to_face(const std::array<long, 3>& h, const std::array<double, 3>& m) const {
    const auto p = nearest_face_point(h, m);
    return (p[0] - m[0]) * (p[0] - m[0]) + (p[1] - m[1]) * (p[1] - m[1]) + (p[2] - m[2]) * (p[2] - m[2]);
  }

  /// True if no face nearer to m than sqrt(r2) (up to rounding) is known
  /// around the voxels of the box [lo, hi]: their interface faces and the
  /// nearest faces of them and of their 6-neighbours. (The transform keeps
  /// one of tied faces only, hence the faces themselves too.)
  bool nearest_at(const std::array<std::size_t, 3>& lo, const std::array<std::size_t, 3>& hi,
                  const std::array<double, 3>& m, double r2) const {
    const auto& d = g.dims();
    const double limit = r2 * (1 - 1e-9);
    for (std::size_t k = lo[2]; k <= hi[2]; ++k)
      for (std::size_t j = lo[1]; j <= hi[1]; ++j)
        for (std::size_t i = lo[0]; i <= hi[0]; ++i) {
          const std::array<std::size_t, 3> c = {i, j, k};
          const std::size_t w = g.index(i, j, k);
          if (!ft[w].empty() && squared_distance_to_face(site(i, j, k), m) < limit) return false;
          for (int n = 0; n < 6; ++n) {
            const std::size_t a = std::size_t(n / 2);
            const bool down = n % 2 == 0;
            if (down ? c[a] == 0 : c[a] + 1 >= d[a]) continue;
            std::array<std::size_t, 3> cn = c;
            cn[a] = down ? c[a] - 1 : c[a] + 1;
            const std::size_t x = g.index(cn[0], cn[1], cn[2]);
            if (!ft[x].empty() && squared_distance_to_face(site(cn[0], cn[1], cn[2]), m) < limit)
              return false;
            if (labels[x] != labels[w]) {
              std::array<long, 3> h = {2 * long(i), 2 * long(j), 2 * long(k)};
              h[a] += down ? -1 : 1;
              if (squared_distance_to_face(h, m) < limit) return false;
            }
          }
        }
    return true;
  }

  /// Cheap necessary condition of the pair rule for v and u = v + e_axis,
  /// both with a face, first: seen from m at distance >= rho under an angle
  /// >= theta, the faces are >= sqrt(2 (1 - cos theta)) rho apart; rho >=
  /// depth(v) - |vu| - r with r the faces' half diagonal, `step` = |vu|.
  /// From the offsets alone (A - B = fv - fu - 2 e_axis in half voxels):
  /// most pairs that get here stop here (80% on iso2mesh_head3).
  bool may_be_medial(const Face_offset& fv, const Face_offset& fu, std::size_t axis, double step,
                     double depth) const {
    const auto& sp = g.spacing();
    double ab2 = 0;
    for (std::size_t a = 0; a < 3; ++a) {
      const long h = long(fv.d[a]) - long(fu.d[a]) - (a == axis ? 2 : 0);
      const double x = 0.5 * sp[a] * double(h);
      ab2 += x * x;
    }
    const double rho = depth - step - face_radius;
    return !(rho > 0 && std::sqrt(ab2) + 2 * face_radius < separation * rho);
  }

  /// The rest of the pair rule for v = (i, j, k) and u = v + e, e the unit
  /// step along axis `axis`, when u has a face, it is not v's and
  /// may_be_medial() holds (mark_medial_pairs sorts those out). Marks v or u
  /// (or both).
  void test_pair(std::size_t i, std::size_t j, std::size_t k, std::size_t axis,
                 std::vector<std::uint8_t>& medial) const {
    std::array<int, 3> e = {0, 0, 0};
    e[axis] = 1;
    const std::array<std::size_t, 3> cv = {i, j, k};
    const std::array<std::size_t, 3> cu = {i + std::size_t(e[0]), j + std::size_t(e[1]),
                                           k + std::size_t(e[2])};
    const std::size_t v = g.index(i, j, k), u = v + g.stride()[axis];
    const std::array<long, 3> hA = site(i, j, k), hB = site(cu[0], cu[1], cu[2]);
    const auto& sp = g.spacing();
    const auto A = g.position(hA), B = g.position(hB);
    const std::array<double, 3> pv = {double(i) * sp[0], double(j) * sp[1], double(k) * sp[2]};
    // Between the face centres: g(t) = |v + t D - A|^2 - |v + t D - B|^2 is
    // linear with g(0) <= 0 <= g(1).
    const double g0 =
        g.squared_length(ft[v]) -
        ((B[0] - pv[0]) * (B[0] - pv[0]) + (B[1] - pv[1]) * (B[1] - pv[1]) + (B[2] - pv[2]) * (B[2] - pv[2]));
    double slope = 0;
    for (std::size_t a = 0; a < 3; ++a) slope += 2 * e[a] * sp[a] * (B[a] - A[a]);
    const double s = slope > 0 ? std::min(1.0, std::max(0.0, -g0 / slope)) : 0.5;
    std::array<double, 3> m;
    for (std::size_t a = 0; a < 3; ++a) m[a] = pv[a] + s * e[a] * sp[a];
    // The faces as squares: a point of the interface between two face
    // centres is not medial.
    const auto PA = nearest_face_point(hA, m), PB = nearest_face_point(hB, m);
    std::array<double, 3> mA, mB;
    for (std::size_t a = 0; a < 3; ++a) {
      mA[a] = PA[a] - m[a];
      mB[a] = PB[a] - m[a];
    }
    const double la2 = mA[0] * mA[0] + mA[1] * mA[1] + mA[2] * mA[2];
    const double lb2 = mB[0] * mB[0] + mB[1] * mB[1] + mB[2] * mB[2];
    if (!(la2 > 0) || !(lb2 > 0)) return;
    const double dot = mA[0] * mB[0] + mA[1] * mB[1] + mA[2] * mB[2];
    if (dot > cos_limit * std::sqrt(la2 * lb2)) return;
    // A and B must be the nearest faces of m among those around: at convex
    // voxel corners a third face is nearer, and m is not medial.
    std::array<std::size_t, 3> lo, hi;
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(cv[a], cu[a]);
      hi[a] = std::max(cv[a], cu[a]);
    }
    if (!nearest_at(lo, hi, m, std::min(la2, lb2))) return;
    if (s <= 0.5) medial[v] = 1;
    if (s >= 0.5) medial[u] = 1;
  }
};

/// True if the faces of v and of u = v + e_axis (both known) are one face:
/// the offsets are relative to the voxels, so u's is v's minus 2 e_axis.
/// Most pairs stop here (80% on brain_aseg), hence the 16-bit compares.
inline bool same_face(const Face_offset& fv, const Face_offset& fu, std::size_t axis) {
  return fu.d[0] == fv.d[0] - (axis == 0 ? 2 : 0) && fu.d[1] == fv.d[1] - (axis == 1 ? 2 : 0) &&
         fu.d[2] == fv.d[2] - (axis == 2 ? 2 : 0);
}

/// The pair rule over the pairs of 6-neighbours.
inline void mark_medial_pairs(const Medial_input& in, std::vector<std::uint8_t>& medial) {
  const Voxel_grid& g = in.g;
  const auto& d = g.dims();
  const auto& sp = g.spacing();
  // The three axis pairs: diagonal pairs cost four times as much and mostly
  // add voxel-scale noise; centres between voxels are depth maxima.
  std::array<double, 3> step;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    double step2 = 0;
    for (std::size_t a = 0; a < 3; ++a) step2 += (a == axis ? 1 : 0) * sp[a] * sp[a];
    step[axis] = std::sqrt(step2);
  }
  // A pair marks voxels of planes k and k + 1: even planes run in parallel,
  // then odd ones, so that no two tasks write one voxel.
  for (std::size_t parity = 0; parity < 2; ++parity)
    parallel_chunks((d[2] + 1 - parity) / 2, 1, [&](std::size_t half, std::size_t) {
      const std::size_t k = 2 * half + parity;
      for (std::size_t j = 0; j < d[1]; ++j)
        for (std::size_t i = 0; i < d[0]; ++i) {
          const std::size_t v = g.index(i, j, k);
          const Face_offset& fv = in.ft[v];
          if (fv.empty()) continue;
          const std::array<std::size_t, 3> c = {i, j, k};
          double depth = -1;  // computed for the first pair that needs it
          for (std::size_t axis = 0; axis < 3; ++axis) {
            if (c[axis] + 1 >= d[axis]) continue;
            const Face_offset& fu = in.ft[v + g.stride()[axis]];
            if (fu.empty() || same_face(fv, fu, axis)) continue;
            if (depth < 0) depth = std::sqrt(g.squared_length(fv));
            if (in.may_be_medial(fv, fu, axis, step[axis], depth)) in.test_pair(i, j, k, axis, medial);
          }
        }
    });
}

/// The depth-maximum rule: a voxel at least as deep as its 26 neighbours of
/// the same label. Voxels on the image border are skipped: the border is
/// no wall.
inline void mark_depth_maxima(const Medial_input& in, std::vector<std::uint8_t>& medial) {
  const auto& d = in.g.dims();
  if (d[0] < 3 || d[1] < 3 || d[2] < 3) return;
  std::array<std::ptrdiff_t, 26> offsets;
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz)
          offsets[std::size_t(n++)] = dx + std::ptrdiff_t(d[0]) * (dy + std::ptrdiff_t(d[1]) * dz);
  // Each voxel reads the labels and depths of its neighbours but writes
  // only its own mark: planes in parallel.
  parallel_chunks(d[2] - 2, 1, [&](std::size_t k0, std::size_t) {
    const std::size_t k = k0 + 1;
    for (std::size_t j = 1; j + 1 < d[1]; ++j)
      for (std::size_t i = 1; i + 1 < d[0]; ++i) {
        const std::size_t v = in.g.index(i, j, k);
        if (medial[v] || in.ft[v].empty()) continue;
        const Face_offset& f = in.ft[v];
        const double depth = in.g.squared_length(f);
        // First the neighbour away from the face, the likeliest to be deeper:
        // most voxels stop there. (The answer is over all 26 either way.)
        auto away = [](std::int16_t h) { return std::ptrdiff_t(h < 0) - std::ptrdiff_t(h > 0); };
        const std::size_t w0 =
            std::size_t(std::ptrdiff_t(v) + away(f.d[0]) +
                        std::ptrdiff_t(d[0]) * (away(f.d[1]) + std::ptrdiff_t(d[1]) * away(f.d[2])));
        if (in.labels[w0] == in.labels[v] && in.g.squared_length(in.ft[w0]) > depth) continue;
        bool maximum = true;
        for (std::ptrdiff_t o : offsets) {
          const std::size_t w = std::size_t(std::ptrdiff_t(v) + o);
          if (in.labels[w] == in.labels[v] && in.g.squared_length(in.ft[w]) > depth) {
            maximum = false;
            break;
          }
        }
        if (maximum) medial[v] = 1;
      }
  });
}

/// best[i] = max(best[i], from[i] - length) where from_label[i] == label[i],
/// for i < n: one step of the pruning's sweeps for a whole row, written
/// without a branch so that it vectorises.
inline void relax_row(float* best, const std::uint16_t* label, const float* from,
                      const std::uint16_t* from_label, std::ptrdiff_t n, float length) {
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const float b = best[i], c = from[i] - length;
    const float m = b < c ? c : b;  // both computed: a short-circuit is a branch
    best[i] = from_label[i] == label[i] ? m : b;
  }
}

/// Scale-axis pruning (see Feature_size_options): F(v) = max over w of the
/// region of scale * r(w) - d(w, v), d the 26-neighbour chamfer path length
/// inside the region, by one forward and one backward raster sweep (a path
/// turning back more than once is missed: F is then low and the voxel kept,
/// the safe side). `scratch` is reused memory.
inline void prune_medial_voxels(const Medial_input& in, const Feature_size_options& options,
                                std::vector<std::uint8_t>& medial, std::vector<float>& scratch) {
  if (!(options.scale > 0)) return;
  const Voxel_grid& g = in.g;
  const auto& d = g.dims();
  const auto& sp = g.spacing();
  const double tolerance = options.tolerance * std::min(sp[0], std::min(sp[1], sp[2]));
  scratch.resize(g.size());
  for_each_voxel(g, [&](std::size_t v) {
    const double r2 = g.squared_length(in.ft[v]);
    scratch[v] = std::isinf(r2) ? 0.0f : float(options.scale * std::sqrt(r2));
  });
  auto step_length = [&](int dx, int dy, int dz) {
    return float(std::sqrt(dx * dx * sp[0] * sp[0] + dy * dy * sp[1] * sp[1] + dz * dz * sp[2] * sp[2]));
  };
  const std::ptrdiff_t nx = std::ptrdiff_t(d[0]), ny = std::ptrdiff_t(d[1]), nz = std::ptrdiff_t(d[2]);
  // The 13 neighbours earlier in raster order are the voxel before in the
  // row and x - 1 .. x + 1 of four earlier rows, (j - 1, k) and (j - 1 ..
  // j + 1, k - 1), all final when the row runs. So the four rows are taken
  // first, as whole-row loops that vectorise, and only the in-row step is
  // sequential. F is a max of the same candidates in another order: the
  // same floats.
  const std::array<std::array<int, 2>, 4> earlier_rows = {{{-1, 0}, {-1, -1}, {0, -1}, {1, -1}}};
  auto sweep_row = [&](int sg, std::ptrdiff_t j, std::ptrdiff_t k) {
    const std::size_t row = std::size_t(nx * (j + ny * k));
    float* best = scratch.data() + row;
    const std::uint16_t* label = in.labels.data() + row;
    for (const auto& r : earlier_rows) {
      const std::ptrdiff_t y = j + sg * r[0], z = k + sg * r[1];
      if (y < 0 || z < 0 || y >= ny || z >= nz) continue;
      const std::size_t other = std::size_t(nx * (y + ny * z));
      const float* from = scratch.data() + other;
      const std::uint16_t* from_label = in.labels.data() + other;
      relax_row(best, label, from, from_label, nx, step_length(0, r[0], r[1]));
      relax_row(best + 1, label + 1, from, from_label, nx - 1, step_length(1, r[0], r[1]));
      relax_row(best, label, from + 1, from_label + 1, nx - 1, step_length(1, r[0], r[1]));
    }
    // The in-row step, with the previous voxel's value kept in a register
    // (through memory, each voxel would wait for the store before it).
    const float length = step_length(1, 0, 0);
    float previous = best[sg > 0 ? 0 : nx - 1];
    for (std::ptrdiff_t ii = 1; ii < nx; ++ii) {
      const std::ptrdiff_t i = sg > 0 ? ii : nx - 1 - ii;
      float b = best[i];
      if (label[i - sg] == label[i]) b = std::max(b, previous - length);
      best[i] = previous = b;
    }
  };
  // Each sweep reads the 13 neighbours before each voxel: by wavefronts.
  for (int sg : {1, -1})
    for_each_row_by_wavefront(ny, nz, sg > 0,
                              [&](std::ptrdiff_t j, std::ptrdiff_t k) { sweep_row(sg, j, k); });
  for_each_voxel(g, [&](std::size_t v) {
    if (medial[v] && double(scratch[v]) > options.scale * std::sqrt(g.squared_length(in.ft[v])) + tolerance)
      medial[v] = 0;
  });
}

/// The medial voxels (1 byte each, 1 = medial) from the three rules.
inline std::vector<std::uint8_t> medial_voxels(const Medial_input& in, const Feature_size_options& options,
                                               std::vector<float>& scratch) {
  std::vector<std::uint8_t> medial(in.g.size(), 0);
  mark_medial_pairs(in, medial);
  mark_depth_maxima(in, medial);
  prune_medial_voxels(in, options, medial, scratch);
  return medial;
}

/// Local feature size per voxel (physical units, x fastest): the distance
/// to the interface plus the distance to the medial axis. +inf where the
/// image has no interface or no medial axis (e.g. one flat interface).
/// `Labels` has dims(), spacing() and voxel_material(i, j, k), e.g.
/// Labeled_image_cleaving_domain_3 or Voxel_labels.
template <class Labels>
std::vector<float> local_feature_size(const Labels& labels, const Feature_size_options& options = {}) {
  const Voxel_grid g(labels.dims(), labels.spacing());
  std::vector<float> lfs;
  Face_offsets ft;
  {
    const std::vector<std::uint16_t> compact = compact_labels(labels);
    ft = interface_feature_transform(g, compact);
    const std::vector<std::uint8_t> medial =
        medial_voxels(Medial_input(g, compact, ft, options), options, lfs);
    lfs.resize(g.size());
    for_each_voxel(
        g, [&](std::size_t v) { lfs[v] = medial[v] ? 0.0f : std::numeric_limits<float>::infinity(); });
  }
  // The sum is the store of the last pass (a voxel of a row left +inf has
  // lfs +inf, as the sum would give).
  squared_distance_transform(g, lfs, [&](std::size_t v, float d2) {
    lfs[v] = float(std::sqrt(double(d2)) + std::sqrt(g.squared_length(ft[v])));
  });
  return lfs;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_FEATURE_SIZE_H
