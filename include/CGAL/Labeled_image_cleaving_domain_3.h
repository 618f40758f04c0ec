// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Labeled_image_cleaving_domain_3<K>: a model of CleavingDomain_3
// given by a 3D label image (see doc/label_images.md and
// doc/concepts/CleavingDomain_3.md).

#ifndef CGAL_LABELED_IMAGE_CLEAVING_DOMAIN_3_H
#define CGAL_LABELED_IMAGE_CLEAVING_DOMAIN_3_H

#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>
#include <CGAL/Lattice_cleaving_3/parameters.h>  // keywords indicators, indicator_sharpness
#include <CGAL/number_utils.h>

#include <boost/parameter/compose.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#if defined(__GNUC__) || defined(__clang__)
#define LC3_NOINLINE __attribute__((noinline))
#elif defined(_MSC_VER)
#define LC3_NOINLINE __declspec(noinline)
#else
#define LC3_NOINLINE
#endif

namespace CGAL {
namespace Lattice_cleaving_3 {

/// How `Labeled_image_cleaving_domain_3` turns the labels into indicator
/// functions (doc/label_images.md compares them).
enum class Label_indicators {
  /// Sharpened tent (default): the tent kernel's 1D weights pushed towards
  /// 0/1 with slope `indicator_sharpness`, so each voxel owns its cube up to
  /// a band of half-width 1/(2 sharpness) voxel around its faces. Interfaces
  /// lie on the voxel faces; sheets and lines one voxel thick keep their
  /// thickness; corners round off by at most 0.51/sharpness voxel.
  faithful,
  bspline1,  ///< B-spline of degree 1 (trilinear interpolation of the one-hot masks)
  bspline2,  ///< quadratic B-spline smoothing (the default before issue 10)
  bspline3   ///< cubic B-spline smoothing
};

/// The name used by cleave3 and the docs: "faithful", "bspline1", ...
inline const char* to_string(Label_indicators i) {
  switch (i) {
    case Label_indicators::faithful: return "faithful";
    case Label_indicators::bspline1: return "bspline1";
    case Label_indicators::bspline2: return "bspline2";
    default: return "bspline3";
  }
}

/// Parses a name of to_string(); throws std::invalid_argument naming the choices.
inline Label_indicators label_indicators_from_string(const std::string& name) {
  for (Label_indicators i : {Label_indicators::faithful, Label_indicators::bspline1, Label_indicators::bspline2,
                             Label_indicators::bspline3})
    if (name == to_string(i)) return i;
  throw std::invalid_argument("unknown indicators '" + name + "' (expected faithful, bspline1, bspline2 or bspline3)");
}

}  // namespace Lattice_cleaving_3

/// Multi-material domain defined by a 3D label image.
///
/// Geometry: voxel `(i,j,k)` is centred at `origin + (i*sx, j*sy, k*sz)`;
/// the domain box is the physical extent of the voxels,
/// `[origin - s/2, origin + (dims - 1/2) s]` per axis.
///
/// Materials: the distinct label values, in ascending order, are materials
/// `0 .. K-1`; `material_label(m)` gives the value back. Voxels are
/// stored as compact material indices (1 byte each when K <= 256, else 2),
/// so memory is O(voxels), independent of K.
///
/// Indicator functions: `f_m(x) = sum_v w(x - c_v) [label(v) == m]`, with
/// `w` a tensor product of 1D kernels in voxel units whose integer translates
/// sum to one, chosen by the named parameter `indicators`
/// (Lattice_cleaving_3::Label_indicators):
/// - `faithful` (default): the sharpened tent. Between voxel centres `c` and
///   `c+1` the weight of `c+1` is `clamp(k (t - 1/2) + 1/2, 0, 1)` at
///   `u = c + t`, `k = indicator_sharpness` (default 16). Each voxel's label
///   is the whole indicator inside its cube except within 1/(2k) voxel of
///   its faces, so the argmax reproduces the voxel cubes up to the rounding
///   of edges and corners (<= 0.51/k voxel); `k = 1` is the tent.
/// - `bspline1`, `bspline2`, `bspline3`: centred B-splines of degree 1..3
///   (smoothed one-hot masks, C^(d-1), a Gaussian blur of sigma =
///   sqrt((d+1)/12) voxels).
/// Each `f_m` lies in [0,1] and the `f_m` sum to 1. Outside the image the
/// voxel indices are clamped to the border (replicate), so the functions are
/// defined everywhere.
///
/// `material_at(p)` is the argmax of the `f_m(p)` (ties to the smallest
/// material index), computed with exactly the same arithmetic as
/// `indicator()` and `indicators()`.
template <class K>
class Labeled_image_cleaving_domain_3 {
 public:
  using Geom_traits = K;
  using FT = typename K::FT;
  using Point_3 = typename K::Point_3;
  using Iso_cuboid_3 = typename K::Iso_cuboid_3;
  using Label_image = Lattice_cleaving_3::Label_image;
  using Indicators = Lattice_cleaving_3::Label_indicators;

  /// Largest number of voxels in the smoothing window ((3+1)^3).
  static constexpr int max_window = 64;
  /// Largest number of distinct labels.
  static constexpr int max_materials = 65536;
  /// Default and range of `indicator_sharpness` (faithful indicators).
  static constexpr double default_sharpness = 16.0;
  static constexpr double max_sharpness = 64.0;

  /// From a label image (e.g. `Lattice_cleaving_3::read_label_image(path)`).
  /// Named parameters: `CGAL::parameters::indicators = Label_indicators::...`
  /// (default `faithful`), `CGAL::parameters::indicator_sharpness = k`
  /// (faithful only, 1 <= k <= 64, default 16).
  template <class... NamedParameters>
  explicit Labeled_image_cleaving_domain_3(const Label_image& image, const NamedParameters&... np)
      : Labeled_image_cleaving_domain_3(image.labels, image.dims, image.spacing, image.origin, np...) {}

  /// From a raw label array, x fastest: `labels[i + dims[0]*(j + dims[1]*k)]`.
  /// `T` is any integer type of at most 32 bits (int32, uint8, uint16, int16, ...).
  template <class T, class... NamedParameters>
  Labeled_image_cleaving_domain_3(const T* labels, const std::array<std::size_t, 3>& dims,
                                  const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
                                  const NamedParameters&... np) {
    read_parameters(np...);
    init(labels, checked_voxel_count(dims), dims, spacing, origin);
  }

  /// From a label vector; its size must be dims[0]*dims[1]*dims[2].
  template <class T, class... NamedParameters>
  Labeled_image_cleaving_domain_3(const std::vector<T>& labels, const std::array<std::size_t, 3>& dims,
                                  const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
                                  const NamedParameters&... np) {
    const std::size_t n = checked_voxel_count(dims);
    if (labels.size() != n) {
      std::ostringstream s;
      s << "Labeled_image_cleaving_domain_3: the label array has " << labels.size() << " values but dims "
        << dims[0] << "x" << dims[1] << "x" << dims[2] << " need " << n;
      throw std::invalid_argument(s.str());
    }
    read_parameters(np...);
    init(labels.data(), n, dims, spacing, origin);
  }

  // ------------------------------------------------------------ concept
  int number_of_materials() const { return int(labels_.size()); }
  int material_label(int m) const { return labels_[std::size_t(m)]; }
  const Iso_cuboid_3& bbox() const { return box_; }
  /// Smallest voxel spacing.
  double sampling_step() const { return std::min(spacing_[0], std::min(spacing_[1], spacing_[2])); }

  double indicator(int m, const Point_3& p) const {
    Window w;
    int mats[max_window];
    double sums[max_window];
    const int n = evaluate(p, w, mats, sums);
    for (int s = 0; s < n; ++s)
      if (mats[s] == m) return sums[s];
    return 0.0;
  }

  void indicators(const Point_3& p, const int* materials, int n, double* out) const {
    Window w;
    int mats[max_window];
    double sums[max_window];
    const int ns = evaluate(p, w, mats, sums);
    for (int i = 0; i < n; ++i) {
      double v = 0.0;
      for (int s = 0; s < ns; ++s)
        if (mats[s] == materials[i]) {
          v = sums[s];
          break;
        }
      out[i] = v;
    }
  }

  /// Argmax of the indicators at `p`; ties go to the smallest material index.
  int material_at(const Point_3& p) const {
    Window w;
    gather(p, w);
    if (w.uniform) return w.mat[0];
    int mats[max_window];
    double sums[max_window];
    const int n = accumulate(w, mats, sums);
    int best = mats[0];
    double best_value = sums[0];
    for (int s = 1; s < n; ++s)
      if (sums[s] > best_value || (sums[s] == best_value && mats[s] < best)) {
        best = mats[s];
        best_value = sums[s];
      }
    return best;
  }

  // ------------------------------------------------------------ extras
  const std::array<std::size_t, 3>& dims() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }
  /// The indicator construction (named parameter `indicators`).
  Indicators indicator_kind() const { return kind_; }
  /// `indicator_sharpness` of faithful indicators (1 for the B-splines: they are not sharpened).
  double indicator_sharpness() const { return kind_ == Indicators::faithful ? sharpness_ : 1.0; }
  /// B-spline degree: 1..3; faithful indicators are a sharpened degree 1.
  int smoothing_degree() const { return degree_; }
  /// The material at a point depends only on the voxels within this
  /// Chebyshev distance (in voxels) of the voxel containing it: 1, except 2
  /// for the cubic B-spline, whose 4-voxel window reaches two voxels past
  /// the containing one on one side.
  int indicator_support_voxels() const { return degree_ == 3 ? 2 : 1; }
  std::size_t number_of_voxels() const { return dims_[0] * dims_[1] * dims_[2]; }
  /// Material index stored at voxel (i,j,k).
  int voxel_material(std::size_t i, std::size_t j, std::size_t k) const {
    const std::size_t v = i + dims_[0] * (j + dims_[1] * k);
    return wide_ ? int(data16_[v]) : int(data8_[v]);
  }
  /// Number of voxels of material m.
  std::size_t voxel_count(int m) const { return counts_[std::size_t(m)]; }
  /// Material index of a label value, -1 if the label does not occur.
  int material_of_label(std::int64_t label) const {
    auto it = std::lower_bound(labels_.begin(), labels_.end(), label);
    return (it != labels_.end() && *it == label) ? int(it - labels_.begin()) : -1;
  }
  /// Centre of voxel (i,j,k).
  Point_3 voxel_center(std::size_t i, std::size_t j, std::size_t k) const {
    return Point_3(origin_[0] + double(i) * spacing_[0], origin_[1] + double(j) * spacing_[1],
                   origin_[2] + double(k) * spacing_[2]);
  }
  /// Bytes used by the voxel storage.
  std::size_t storage_bytes() const { return data8_.size() + 2 * data16_.size(); }

 private:
  struct Window {
    int n = 0;          // voxels in the window: (degree+1)^3
    bool uniform = true;
    int mat[max_window];
    double wx[4], wy[4], wz[4];
  };

  static std::size_t checked_voxel_count(const std::array<std::size_t, 3>& d) {
    std::size_t n = 1;
    for (int a = 0; a < 3; ++a) {
      if (d[std::size_t(a)] == 0)
        throw std::invalid_argument("Labeled_image_cleaving_domain_3: empty volume (a dimension is zero)");
      if (d[std::size_t(a)] > std::size_t(std::numeric_limits<std::int32_t>::max()) ||
          d[std::size_t(a)] > std::numeric_limits<std::size_t>::max() / n)
        throw std::invalid_argument("Labeled_image_cleaving_domain_3: image dimensions overflow");
      n *= d[std::size_t(a)];
    }
    return n;
  }

  template <class... NamedParameters>
  void read_parameters(const NamedParameters&... np) {
    if constexpr (sizeof...(NamedParameters) > 0) {
      const auto args = boost::parameter::compose(np...);
      set_indicators(args[parameters::indicators | Indicators::faithful],
                     args[parameters::indicator_sharpness | default_sharpness]);
    } else {
      set_indicators(Indicators::faithful, default_sharpness);
    }
  }

  template <class I, class S>
  void set_indicators(const I& kind, const S& sharpness) {
    static_assert(std::is_same<I, Indicators>::value,
                  "Labeled_image_cleaving_domain_3: indicators takes a CGAL::Lattice_cleaving_3::Label_indicators");
    static_assert(std::is_arithmetic<S>::value && !std::is_same<S, bool>::value,
                  "Labeled_image_cleaving_domain_3: indicator_sharpness takes a number");
    const double k = double(sharpness);
    if (!(k >= 1.0 && k <= max_sharpness))
      throw std::invalid_argument("Labeled_image_cleaving_domain_3: indicator_sharpness must be in [1, 64] (got " +
                                  std::to_string(k) + ")");
    kind_ = kind;
    sharpness_ = k;
    switch (kind) {
      case Indicators::faithful: degree_ = 1; break;
      case Indicators::bspline1: degree_ = 1; break;
      case Indicators::bspline2: degree_ = 2; break;
      case Indicators::bspline3: degree_ = 3; break;
      default: throw std::invalid_argument("Labeled_image_cleaving_domain_3: unknown indicators value");
    }
  }

  template <class T>
  void init(const T* labels, std::size_t n, const std::array<std::size_t, 3>& dims,
            const std::array<double, 3>& spacing, const std::array<double, 3>& origin) {
    static_assert(std::is_integral<T>::value && sizeof(T) <= 4,
                  "Labeled_image_cleaving_domain_3: labels must be integers of at most 32 bits");
    if (labels == nullptr) throw std::invalid_argument("Labeled_image_cleaving_domain_3: null label array");
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(spacing[std::size_t(a)]) || !(spacing[std::size_t(a)] > 0.0))
        throw std::invalid_argument("Labeled_image_cleaving_domain_3: voxel spacing must be positive and finite");
      if (!std::isfinite(origin[std::size_t(a)]))
        throw std::invalid_argument("Labeled_image_cleaving_domain_3: origin must be finite");
    }
    dims_ = dims;
    spacing_ = spacing;
    origin_ = origin;
    for (int a = 0; a < 3; ++a) inv_spacing_[std::size_t(a)] = 1.0 / spacing[std::size_t(a)];
    stride_y_ = dims[0];
    stride_z_ = dims[0] * dims[1];

    // Distinct labels, ascending.
    std::int64_t lo = labels[0], hi = labels[0];
    for (std::size_t v = 1; v < n; ++v) {
      lo = std::min<std::int64_t>(lo, labels[v]);
      hi = std::max<std::int64_t>(hi, labels[v]);
    }
    if (lo < std::int64_t(std::numeric_limits<int>::min()) || hi > std::int64_t(std::numeric_limits<int>::max()))
      throw std::invalid_argument("Labeled_image_cleaving_domain_3: label value " + std::to_string(hi) +
                                  " does not fit in int");
    std::vector<std::int32_t> map;  // dense label -> material index (range <= 2^24)
    std::unordered_map<std::int64_t, std::int32_t> sparse;
    const bool dense = hi - lo <= (std::int64_t(1) << 24);
    if (dense) {
      std::vector<std::size_t> hist(std::size_t(hi - lo + 1), 0);
      for (std::size_t v = 0; v < n; ++v) ++hist[std::size_t(std::int64_t(labels[v]) - lo)];
      map.assign(hist.size(), -1);
      for (std::size_t i = 0; i < hist.size(); ++i)
        if (hist[i]) {
          if (labels_.size() >= std::size_t(max_materials)) too_many_labels();
          map[i] = std::int32_t(labels_.size());
          labels_.push_back(int(std::int64_t(i) + lo));
          counts_.push_back(hist[i]);
        }
    } else {
      std::unordered_map<std::int64_t, std::size_t> hist;
      for (std::size_t v = 0; v < n; ++v) {
        ++hist[labels[v]];
        if (hist.size() > std::size_t(max_materials)) too_many_labels();
      }
      for (const auto& kv : hist) labels_.push_back(int(kv.first));
      std::sort(labels_.begin(), labels_.end());
      for (std::size_t i = 0; i < labels_.size(); ++i) {
        sparse[std::int64_t(labels_[i])] = std::int32_t(i);
        counts_.push_back(hist[std::int64_t(labels_[i])]);
      }
    }
    wide_ = labels_.size() > 256;
    if (wide_) data16_.resize(n);
    else data8_.resize(n);
    std::int64_t last = std::int64_t(labels[0]) + 1;
    std::int32_t last_m = 0;
    for (std::size_t v = 0; v < n; ++v) {
      const std::int64_t l = labels[v];
      std::int32_t m;
      if (dense) m = map[std::size_t(l - lo)];
      else {
        if (l != last) {
          last = l;
          last_m = sparse[l];
        }
        m = last_m;
      }
      if (wide_) data16_[v] = std::uint16_t(m);
      else data8_[v] = std::uint8_t(m);
    }

    box_ = Iso_cuboid_3(origin[0] - 0.5 * spacing[0], origin[1] - 0.5 * spacing[1], origin[2] - 0.5 * spacing[2],
                        origin[0] + (double(dims[0]) - 0.5) * spacing[0],
                        origin[1] + (double(dims[1]) - 0.5) * spacing[1],
                        origin[2] + (double(dims[2]) - 0.5) * spacing[2]);
  }

  [[noreturn]] static void too_many_labels() {
    throw std::invalid_argument("Labeled_image_cleaving_domain_3: more than 65536 distinct labels");
  }

  // 1D B-spline weights and clamped voxel offsets along one axis.
  // u: coordinate in voxel units (voxel centres at integers).
  template <int D>
  static void axis_window(double u, std::size_t n_vox, std::size_t stride, std::size_t* off, double* w) {
    const double lim = double(n_vox) + 8.0;
    if (!(u >= -8.0)) u = -8.0;  // also maps NaN
    if (!(u <= lim)) u = lim;
    long f;
    double t;
    if (D == 2) {
      const double r = std::floor(u + 0.5);
      f = long(r);
      t = u - r;  // [-0.5, 0.5)
      w[0] = 0.5 * (0.5 - t) * (0.5 - t);
      w[1] = 0.75 - t * t;
      w[2] = 0.5 * (0.5 + t) * (0.5 + t);
      f -= 1;
    } else {
      const double r = std::floor(u);
      f = long(r);
      t = u - r;  // [0, 1)
      if (D == 1) {
        w[0] = 1.0 - t;
        w[1] = t;
      } else {
        const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
        w[0] = s * s * s / 6.0;
        w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
        w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
        w[3] = t3 / 6.0;
        f -= 1;
      }
    }
    const long last = long(n_vox) - 1;
    for (int o = 0; o <= D; ++o) {
      long i = f + o;
      i = i < 0 ? 0 : (i > last ? last : i);
      off[o] = std::size_t(i) * stride;
    }
  }

  // Sharpened tent along one axis: the weight of voxel c+1 at u = c + t is
  // clamp(k (t - 1/2) + 1/2 + face_bias, 0, 1), that of c its complement, so
  // the two sum to one and a point is owned by its own voxel alone until it
  // comes within 1/(2k) of a face. face_bias makes a point on a face belong
  // to the voxel on its positive side (half-open voxels, as floor(u + 1/2)
  // assigns them) instead of an exact tie: lattices aligned with the voxels
  // put whole planes of vertices on faces, and an exact tie would hand all
  // of them to the smaller material index, erasing one-voxel sheets at 2x
  // cells. It moves interfaces by face_bias / k voxel (< 2e-5).
  static void faithful_axis_window(double u, double k, std::size_t n_vox, std::size_t stride, std::size_t* off,
                                   double* w) {
    constexpr double face_bias = 1.0 / 65536.0;
    const double lim = double(n_vox) + 8.0;
    if (!(u >= -8.0)) u = -8.0;  // also maps NaN
    if (!(u <= lim)) u = lim;
    const double r = std::floor(u);
    const double t = u - r;  // [0, 1), exact
    double w1 = k * (t - 0.5) + (0.5 + face_bias);
    w1 = w1 < 0.0 ? 0.0 : (w1 > 1.0 ? 1.0 : w1);
    w[0] = 1.0 - w1;
    w[1] = w1;
    const long last = long(n_vox) - 1;
    long i0 = long(r), i1 = long(r) + 1;
    i0 = i0 < 0 ? 0 : (i0 > last ? last : i0);
    i1 = i1 < 0 ? 0 : (i1 > last ? last : i1);
    if (w1 == 0.0) i1 = i0;
    else if (w1 == 1.0) i0 = i1;
    off[0] = std::size_t(i0) * stride;
    off[1] = std::size_t(i1) * stride;
  }

  template <int D, class S>
  void gather_impl(const S* data, const Point_3& p, Window& w) const {
    std::size_t ox[4], oy[4], oz[4];
    const double ux = (CGAL::to_double(p.x()) - origin_[0]) * inv_spacing_[0];
    const double uy = (CGAL::to_double(p.y()) - origin_[1]) * inv_spacing_[1];
    const double uz = (CGAL::to_double(p.z()) - origin_[2]) * inv_spacing_[2];
    if (D == 0) {
      faithful_axis_window(ux, sharpness_, dims_[0], 1, ox, w.wx);
      faithful_axis_window(uy, sharpness_, dims_[1], stride_y_, oy, w.wy);
      faithful_axis_window(uz, sharpness_, dims_[2], stride_z_, oz, w.wz);
    } else {
      axis_window<D>(ux, dims_[0], 1, ox, w.wx);
      axis_window<D>(uy, dims_[1], stride_y_, oy, w.wy);
      axis_window<D>(uz, dims_[2], stride_z_, oz, w.wz);
    }
    constexpr int W = D == 0 ? 2 : D + 1;  // voxels per axis
    int q = 0;
    int diff = 0;
    const int first = int(data[ox[0] + oy[0] + oz[0]]);
    for (int c = 0; c < W; ++c)
      for (int b = 0; b < W; ++b) {
        const S* row = data + oy[b] + oz[c];
        for (int a = 0; a < W; ++a) {
          const int m = int(row[ox[a]]);
          w.mat[q++] = m;
          diff |= m ^ first;
        }
      }
    w.n = q;
    w.uniform = diff == 0;
  }

  void gather(const Point_3& p, Window& w) const {
    if (kind_ == Indicators::faithful) {
      if (wide_) gather_impl<0>(data16_.data(), p, w);
      else gather_impl<0>(data8_.data(), p, w);
      return;
    }
    if (wide_) {
      switch (degree_) {
        case 1: gather_impl<1>(data16_.data(), p, w); return;
        case 2: gather_impl<2>(data16_.data(), p, w); return;
        default: gather_impl<3>(data16_.data(), p, w); return;
      }
    }
    switch (degree_) {
      case 1: gather_impl<1>(data8_.data(), p, w); return;
      case 2: gather_impl<2>(data8_.data(), p, w); return;
      default: gather_impl<3>(data8_.data(), p, w); return;
    }
  }

  // The one place where indicator values are summed. Kept out of line so
  // that material_at(), indicator() and indicators() run bit-identical
  // arithmetic (no caller-dependent FMA contraction or reassociation).
  // Returns the number of distinct materials in the window; mats/sums list
  // them in first-seen order with their indicator values.
  LC3_NOINLINE int accumulate(const Window& w, int* mats, double* sums) const {
    const int D1 = degree_ + 1;
    int ns = 0;
    int q = 0;
    for (int c = 0; c < D1; ++c)
      for (int b = 0; b < D1; ++b) {
        const double wzy = w.wz[c] * w.wy[b];
        for (int a = 0; a < D1; ++a, ++q) {
          const double wt = wzy * w.wx[a];
          const int m = w.mat[q];
          int s = 0;
          while (s < ns && mats[s] != m) ++s;
          if (s == ns) {
            mats[ns] = m;
            sums[ns] = 0.0;
            ++ns;
          }
          sums[s] += wt;
        }
      }
    return ns;
  }

  int evaluate(const Point_3& p, Window& w, int* mats, double* sums) const {
    gather(p, w);
    return accumulate(w, mats, sums);
  }

  std::array<std::size_t, 3> dims_{{0, 0, 0}};
  std::array<double, 3> spacing_{{1, 1, 1}}, origin_{{0, 0, 0}}, inv_spacing_{{1, 1, 1}};
  std::size_t stride_y_ = 0, stride_z_ = 0;
  Indicators kind_ = Indicators::faithful;
  double sharpness_ = default_sharpness;
  int degree_ = 1;  // kernel width - 1 (faithful: a sharpened degree 1)
  bool wide_ = false;
  std::vector<std::uint8_t> data8_;
  std::vector<std::uint16_t> data16_;
  std::vector<int> labels_;
  std::vector<std::size_t> counts_;
  Iso_cuboid_3 box_;
};

}  // namespace CGAL

#endif  // CGAL_LABELED_IMAGE_CLEAVING_DOMAIN_3_H
