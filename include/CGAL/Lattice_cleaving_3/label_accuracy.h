// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// label_accuracy(): how faithfully a tetrahedral mesh reproduces a label
// image. Every voxel is sampled at its 8 octant centres; each sample takes
// the material of the tetrahedron that contains it, and label 0 when no
// tetrahedron does (Mesh_3 leaves the background of a labeled image
// unmeshed, and is then measured against label 0 there). Per label: Dice of
// the sampled labels against the voxel labels, mesh volume against voxel
// volume, tetrahedra; and the labels that got no tetrahedron. Works on any
// tet soup (ours, Mesh_3's, TetGen's): nothing assumes our lattice.

#ifndef CGAL_LATTICE_CLEAVING_3_LABEL_ACCURACY_H
#define CGAL_LATTICE_CLEAVING_3_LABEL_ACCURACY_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>
#include <CGAL/enum.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// The accuracy figures of one label (a label of the image or a material of
/// the mesh). Sample counts are in octant samples (8 per voxel).
struct Label_accuracy_entry {
  std::int32_t label = 0;
  std::size_t voxels = 0;            ///< voxels of this label in the image
  std::size_t tetrahedra = 0;        ///< mesh tetrahedra of this material
  std::uint64_t image_samples = 0;   ///< samples of voxels with this label (8 x voxels)
  std::uint64_t mesh_samples = 0;    ///< samples whose containing tetrahedron has this material
  std::uint64_t common_samples = 0;  ///< samples counted in both
  double voxel_volume = 0;           ///< voxels x voxel volume
  double mesh_volume = 0;  ///< summed tetrahedron volumes (label 0: plus the uncovered part, sampled)

  /// 2 |image & mesh| / (|image| + |mesh|) over the samples; 1 if both are empty.
  double dice() const {
    const std::uint64_t d = image_samples + mesh_samples;
    return d == 0 ? 1.0 : 2.0 * double(common_samples) / double(d);
  }
  /// (mesh volume - voxel volume) / voxel volume; 0 for a label without voxels.
  double volume_error() const { return voxels == 0 ? 0.0 : (mesh_volume - voxel_volume) / voxel_volume; }
  /// An image label the mesh does not represent: no tetrahedron (label 0
  /// also counts as present where samples fall outside every tetrahedron).
  bool lost() const { return voxels > 0 && tetrahedra == 0 && mesh_samples == 0; }
};

/// The result of label_accuracy(). Summaries take labels of at least
/// `min_voxels` voxels (the benchmarks use 1000: smaller labels are specks
/// whose Dice says more about sampling than about the mesh).
struct Label_accuracy_report {
  std::vector<Label_accuracy_entry> labels;  ///< ascending label, image labels and mesh materials
  std::uint64_t samples = 0;                 ///< 8 x voxels
  std::uint64_t outside_samples = 0;         ///< samples in no tetrahedron (counted as label 0)
  std::uint64_t extra_claims =
      0;  ///< claims of an already claimed sample: overlapping tets (0 if conforming)
  std::size_t skipped_flat_tetrahedra = 0;  ///< zero-volume tetrahedra, which contain no sample
  double sample_volume = 0;                 ///< voxel volume / 8

  /// The entry of the label with the smallest Dice among labels of at least
  /// `min_voxels` voxels; nullptr if there is none.
  const Label_accuracy_entry* worst_dice(std::size_t min_voxels = 1000) const {
    const Label_accuracy_entry* w = nullptr;
    for (const auto& e : labels)
      if (e.voxels >= min_voxels && e.voxels > 0 && (w == nullptr || e.dice() < w->dice())) w = &e;
    return w;
  }
  double min_dice(std::size_t min_voxels = 1000) const {
    const auto* w = worst_dice(min_voxels);
    return w ? w->dice() : 1.0;
  }
  /// Mean Dice over the labels of at least `min_voxels` voxels (1 if none).
  double mean_dice(std::size_t min_voxels = 1000) const {
    double sum = 0;
    std::size_t n = 0;
    for (const auto& e : labels)
      if (e.voxels >= min_voxels && e.voxels > 0) sum += e.dice(), ++n;
    return n == 0 ? 1.0 : sum / double(n);
  }
  /// The entry with the largest |volume_error()| among labels of at least `min_voxels` voxels.
  const Label_accuracy_entry* worst_volume_error(std::size_t min_voxels = 1000) const {
    const Label_accuracy_entry* w = nullptr;
    for (const auto& e : labels)
      if (e.voxels >= min_voxels && e.voxels > 0 &&
          (w == nullptr || std::abs(e.volume_error()) > std::abs(w->volume_error())))
        w = &e;
    return w;
  }
  /// Image labels (any size) without a tetrahedron.
  std::vector<std::int32_t> lost_labels() const {
    std::vector<std::int32_t> out;
    for (const auto& e : labels)
      if (e.lost()) out.push_back(e.label);
    return out;
  }
  const Label_accuracy_entry* find(std::int32_t label) const {
    auto it = std::lower_bound(labels.begin(), labels.end(), label,
                               [](const Label_accuracy_entry& e, std::int32_t l) { return e.label < l; });
    return it != labels.end() && it->label == label ? &*it : nullptr;
  }
};

namespace internal {

/// The octant-sample grid of an image: sample s on an axis lies at
/// origin + (s/2 - 1/4) spacing, s in [0, 2 dims); voxel s/2 owns it.
struct Octant_sample_grid {
  std::array<std::size_t, 3> n{{0, 0, 0}};  // samples per axis
  std::array<double, 3> spacing{{1, 1, 1}};
  std::array<double, 3> origin{{0, 0, 0}};

  double coordinate(int axis, std::size_t s) const {
    return origin[std::size_t(axis)] + (0.5 * double(s) - 0.25) * spacing[std::size_t(axis)];
  }
  /// Samples whose coordinate may lie in [lo, hi] (one extra on each side
  /// against rounding), clamped; empty (first > last) if none.
  std::array<std::ptrdiff_t, 2> range(int axis, double lo, double hi) const {
    const double o = origin[std::size_t(axis)], h = spacing[std::size_t(axis)];
    const double a = std::floor(2.0 * (lo - o) / h + 0.5) - 1.0;
    const double b = std::ceil(2.0 * (hi - o) / h + 0.5) + 1.0;
    const double top = double(n[std::size_t(axis)]) - 1.0;
    return {{std::ptrdiff_t(std::max(a, 0.0)), std::ptrdiff_t(std::min(b, top))}};
  }
};

/// Orientation of (a, b, c, p) with p moved by the infinitesimal
/// (d, d e, d e^2), 0 < e << 1 (simulation of simplicity): never zero
/// unless a, b, c are collinear. With this rule a point on a face shared
/// by two tetrahedra lies in exactly one of them, so every sample of a
/// conforming mesh is claimed once, whatever the tie.
template <class K>
CGAL::Sign perturbed_orientation(const typename K::Point_3& a, const typename K::Point_3& b,
                                 const typename K::Point_3& c, const typename K::Point_3& p) {
  const CGAL::Orientation o = CGAL::orientation(a, b, c, p);
  if (o != CGAL::COPLANAR) return o;
  // d/dp of det(b-a, c-a, p-a) is the normal (b-a) x (c-a); its components
  // are 2D orientations of the projections, exact like the 3D one.
  using P2 = typename K::Point_2;
  const CGAL::Orientation nx = CGAL::orientation(P2(a.y(), a.z()), P2(b.y(), b.z()), P2(c.y(), c.z()));
  if (nx != CGAL::COLLINEAR) return nx;
  const CGAL::Orientation ny = CGAL::orientation(P2(a.z(), a.x()), P2(b.z(), b.x()), P2(c.z(), c.x()));
  if (ny != CGAL::COLLINEAR) return ny;
  return CGAL::orientation(P2(a.x(), a.y()), P2(b.x(), b.y()), P2(c.x(), c.y()));
}

/// One tetrahedron prepared for many containment queries: its four faces
/// oriented so that the opposite vertex is on the positive side, the face
/// normals in double for a fast filter, and the filter's error bound.
template <class K>
struct Located_tetrahedron {
  using Point = typename K::Point_3;
  std::array<Point, 4> v;                     // positively oriented
  std::array<std::array<double, 3>, 4> n;     // normal of face i (opposite v[i]), pointing towards v[i]
  std::array<std::array<double, 3>, 4> base;  // a vertex of face i
  double bound = 0;                           // |computed - exact| of a face test is below this
  std::array<double, 6> box{};                // xmin, ymin, zmin, xmax, ymax, zmax

  // The faces (a, b, c) with orientation(a, b, c, v[i]) > 0 for a positive tet.
  static constexpr int face[4][3] = {{2, 1, 3}, {0, 2, 3}, {1, 0, 3}, {0, 1, 2}};

  /// False for a flat tetrahedron (it contains no sample). `reach`: how far
  /// outside its box a queried point may be (a few sample steps).
  bool set(std::array<Point, 4> p, double reach) {
    const CGAL::Orientation o = CGAL::orientation(p[0], p[1], p[2], p[3]);
    if (o == CGAL::COPLANAR) return false;
    if (o == CGAL::NEGATIVE) std::swap(p[0], p[1]);
    v = p;
    double diag2 = 0;
    for (int d = 0; d < 3; ++d) {
      double lo = CGAL::to_double(v[0][d]), hi = lo;
      for (int i = 1; i < 4; ++i)
        lo = std::min(lo, CGAL::to_double(v[i][d])), hi = std::max(hi, CGAL::to_double(v[i][d]));
      box[std::size_t(d)] = lo;
      box[std::size_t(d) + 3] = hi;
      diag2 += (hi - lo) * (hi - lo);
    }
    for (int i = 0; i < 4; ++i) {
      std::array<double, 3> a, e1, e2;
      for (int d = 0; d < 3; ++d) {
        a[std::size_t(d)] = CGAL::to_double(v[face[i][0]][d]);
        e1[std::size_t(d)] = CGAL::to_double(v[face[i][1]][d]) - a[std::size_t(d)];
        e2[std::size_t(d)] = CGAL::to_double(v[face[i][2]][d]) - a[std::size_t(d)];
      }
      base[std::size_t(i)] = a;
      n[std::size_t(i)] = {
          {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]}};
    }
    // The rounding error of n . (p - a) is a few ulps (1e-16) of
    // |e1| |e2| |p - a| <= diag^2 (diag + reach): 1e-10 times that leaves a
    // factor of 1e5 of margin.
    const double d = std::sqrt(diag2);
    bound = 1e-10 * d * d * (d + reach);
    return true;
  }

  /// Signed volume (positive after set()).
  double volume() const {
    const auto& q = n[3];  // (v1 - v0) x (v2 - v0)
    double s = 0;
    for (int d = 0; d < 3; ++d) s += q[std::size_t(d)] * (CGAL::to_double(v[3][d]) - base[3][std::size_t(d)]);
    return s / 6.0;
  }

  /// Is the (perturbed) point inside? Filtered: exact predicates only
  /// where the double computation cannot decide.
  bool contains(double x, double y, double z) const {
    for (int i = 0; i < 4; ++i) {
      const auto& q = n[std::size_t(i)];
      const auto& a = base[std::size_t(i)];
      const double s = q[0] * (x - a[0]) + q[1] * (y - a[1]) + q[2] * (z - a[2]);
      if (s > bound) continue;
      if (s < -bound) return false;
      const Point p(x, y, z);
      if (perturbed_orientation<K>(v[face[i][0]], v[face[i][1]], v[face[i][2]], p) != CGAL::POSITIVE)
        return false;
    }
    return true;
  }
};

template <class K>
constexpr int Located_tetrahedron<K>::face[4][3];

}  // namespace internal

/// Per-label accuracy of `mesh` against the label image `labels` (x
/// fastest, `dims` voxels, voxel (i,j,k) centred at origin + (i,j,k) x
/// spacing). Throws std::invalid_argument on inconsistent sizes. Cost: one
/// pass over the tetrahedra per z-slab of samples they touch, memory of one
/// slab of samples (about 16M) plus 4 bytes per tetrahedron.
template <class K>
Label_accuracy_report label_accuracy(const Cleaved_mesh_3<K>& mesh, const std::vector<std::int32_t>& labels,
                                     const std::array<std::size_t, 3>& dims,
                                     const std::array<double, 3>& spacing,
                                     const std::array<double, 3>& origin) {
  using Tet = internal::Located_tetrahedron<K>;
  const std::size_t voxel_count = dims[0] * dims[1] * dims[2];
  if (labels.size() != voxel_count)
    throw std::invalid_argument("label_accuracy: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                                std::to_string(dims[2]) + " voxels");
  for (int d = 0; d < 3; ++d)
    if (!(spacing[std::size_t(d)] > 0) || !std::isfinite(spacing[std::size_t(d)]))
      throw std::invalid_argument("label_accuracy: voxel spacing must be positive and finite");
  if (mesh.materials.size() != mesh.tetrahedra.size())
    throw std::invalid_argument("label_accuracy: the mesh has " + std::to_string(mesh.materials.size()) +
                                " materials for " + std::to_string(mesh.tetrahedra.size()) + " tetrahedra");
  for (const auto& t : mesh.tetrahedra)
    for (auto i : t)
      if (i >= mesh.points.size())
        throw std::invalid_argument("label_accuracy: a tetrahedron vertex index is out of range");

  // The label table: image labels, mesh materials and 0 (the outside).
  std::vector<std::int32_t> table(labels.begin(), labels.end());
  table.insert(table.end(), mesh.materials.begin(), mesh.materials.end());
  table.push_back(0);
  std::sort(table.begin(), table.end());
  table.erase(std::unique(table.begin(), table.end()), table.end());
  auto index_of = [&table](std::int32_t l) {
    return std::uint32_t(std::lower_bound(table.begin(), table.end(), l) - table.begin());
  };
  const std::uint32_t outside = index_of(0);

  Label_accuracy_report r;
  r.labels.resize(table.size());
  for (std::size_t i = 0; i < table.size(); ++i) r.labels[i].label = table[i];
  const double voxel_volume = spacing[0] * spacing[1] * spacing[2];
  r.sample_volume = voxel_volume / 8.0;
  r.samples = 8 * std::uint64_t(voxel_count);

  internal::Octant_sample_grid grid;
  for (int d = 0; d < 3; ++d) grid.n[std::size_t(d)] = 2 * dims[std::size_t(d)];
  grid.spacing = spacing;
  grid.origin = origin;
  // Queried samples lie within two sample steps of a tetrahedron's box on every axis.
  const double reach =
      2.0 * std::sqrt(spacing[0] * spacing[0] + spacing[1] * spacing[1] + spacing[2] * spacing[2]);

  // Tetrahedron volumes and materials; their z ranges bucket them into slabs
  // of whole voxel layers (a uniform grid along z).
  std::vector<std::uint32_t> material_index(mesh.tetrahedra.size());
  std::vector<std::array<std::ptrdiff_t, 2>> zrange(mesh.tetrahedra.size());
  const std::size_t layer = grid.n[0] * grid.n[1];
  // About 16M samples per slab, whole voxel layers (an even count), no more than the image.
  const std::size_t slab_layers = std::max<std::size_t>(
      2, std::min(grid.n[2], (std::size_t(1) << 24) / std::max<std::size_t>(layer, 1)) & ~std::size_t(1));
  const std::size_t slabs = grid.n[2] == 0 ? 0 : (grid.n[2] + slab_layers - 1) / slab_layers;
  std::vector<std::size_t> slab_start(slabs + 1, 0);
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& tt = mesh.tetrahedra[t];
    Tet tet;
    material_index[t] = index_of(mesh.materials[t]);
    auto& e = r.labels[material_index[t]];
    ++e.tetrahedra;
    zrange[t] = {{1, 0}};
    if (!tet.set({{mesh.points[tt[0]], mesh.points[tt[1]], mesh.points[tt[2]], mesh.points[tt[3]]}}, reach)) {
      ++r.skipped_flat_tetrahedra;
      continue;
    }
    e.mesh_volume += tet.volume();
    if (slabs == 0) continue;
    zrange[t] = grid.range(2, tet.box[2], tet.box[5]);
    if (zrange[t][0] > zrange[t][1]) continue;
    for (std::size_t s = std::size_t(zrange[t][0]) / slab_layers;
         s <= std::size_t(zrange[t][1]) / slab_layers; ++s)
      ++slab_start[s + 1];
  }
  for (std::size_t s = 0; s < slabs; ++s) slab_start[s + 1] += slab_start[s];
  std::vector<std::uint32_t> slab_tets(slab_start[slabs]);
  {
    std::vector<std::size_t> fill(slab_start.begin(), slab_start.end() - 1);
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      if (zrange[t][0] > zrange[t][1]) continue;
      for (std::size_t s = std::size_t(zrange[t][0]) / slab_layers;
           s <= std::size_t(zrange[t][1]) / slab_layers; ++s)
        slab_tets[fill[s]++] = std::uint32_t(t);
    }
  }
  std::vector<std::array<std::ptrdiff_t, 2>>().swap(zrange);

  constexpr std::uint32_t unclaimed = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> claim(layer * slab_layers);
  for (std::size_t s = 0; s < slabs; ++s) {
    const std::size_t z0 = s * slab_layers, z1 = std::min(grid.n[2], z0 + slab_layers);  // [z0, z1)
    std::fill(claim.begin(), claim.end(), unclaimed);
    for (std::size_t q = slab_start[s]; q < slab_start[s + 1]; ++q) {
      const std::uint32_t t = slab_tets[q];
      const auto& tt = mesh.tetrahedra[t];
      Tet tet;
      tet.set({{mesh.points[tt[0]], mesh.points[tt[1]], mesh.points[tt[2]], mesh.points[tt[3]]}}, reach);
      const auto xr = grid.range(0, tet.box[0], tet.box[3]);
      const auto yr = grid.range(1, tet.box[1], tet.box[4]);
      auto zr = grid.range(2, tet.box[2], tet.box[5]);
      zr[0] = std::max<std::ptrdiff_t>(zr[0], std::ptrdiff_t(z0));
      zr[1] = std::min<std::ptrdiff_t>(zr[1], std::ptrdiff_t(z1) - 1);
      for (std::ptrdiff_t k = zr[0]; k <= zr[1]; ++k) {
        const double z = grid.coordinate(2, std::size_t(k));
        for (std::ptrdiff_t j = yr[0]; j <= yr[1]; ++j) {
          const double y = grid.coordinate(1, std::size_t(j));
          std::uint32_t* row = claim.data() + layer * (std::size_t(k) - z0) + grid.n[0] * std::size_t(j);
          for (std::ptrdiff_t i = xr[0]; i <= xr[1]; ++i) {
            if (!tet.contains(grid.coordinate(0, std::size_t(i)), y, z)) continue;
            if (row[i] == unclaimed)
              row[i] = material_index[t];
            else
              ++r.extra_claims;
          }
        }
      }
    }
    // Tally the slab voxel by voxel (slabs hold whole voxel layers).
    for (std::size_t vk = z0 / 2; vk < z1 / 2; ++vk)
      for (std::size_t vj = 0; vj < dims[1]; ++vj)
        for (std::size_t vi = 0; vi < dims[0]; ++vi) {
          const std::uint32_t truth = index_of(labels[vi + dims[0] * (vj + dims[1] * vk)]);
          auto& te = r.labels[truth];
          for (std::size_t o = 0; o < 8; ++o) {
            const std::size_t si = 2 * vi + (o & 1), sj = 2 * vj + ((o >> 1) & 1), sk = 2 * vk + (o >> 2);
            std::uint32_t m = claim[layer * (sk - z0) + grid.n[0] * sj + si];
            if (m == unclaimed) m = outside, ++r.outside_samples;
            ++te.image_samples;
            ++r.labels[m].mesh_samples;
            if (m == truth) ++te.common_samples;
          }
          ++te.voxels;
        }
  }
  for (auto& e : r.labels) e.voxel_volume = double(e.voxels) * voxel_volume;
  r.labels[outside].mesh_volume += double(r.outside_samples) * r.sample_volume;
  return r;
}

/// label_accuracy() against a label image read by the library's readers.
template <class K>
Label_accuracy_report label_accuracy(const Cleaved_mesh_3<K>& mesh, const Label_image& image) {
  return label_accuracy(mesh, image.labels, image.dims, image.spacing, image.origin);
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_LABEL_ACCURACY_H
