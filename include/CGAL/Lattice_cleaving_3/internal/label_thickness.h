// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The mean thickness of each label, T = 2 V / A (V its volume, A the area
// of the voxel faces it shares with other labels; a sheet of thickness t
// has T = t, a ball of radius r has T = 2r/3), written to each voxel.
//
// Used by the tetrahedron budget (doc/grading.md, rule 5): at a cell h, a
// label loses a layer of order h along its interfaces, so its Dice falls
// roughly as 1 - c h / T. Spending the budget so that h / T is the same for
// every label keeps the thin tissues (CSF, skull, cartilage: T of 1-3
// voxels) from setting the worst Dice while the bulky ones (air, soft
// tissue, white matter) take most of the interface area. The box faces are
// not interfaces and do not count.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_THICKNESS_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_THICKNESS_H

#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

struct Label_thickness {
  std::vector<float> per_voxel;  // T of the voxel's label (x fastest); +inf without interface
  double reference = 0;          // the interface-area-weighted median of T (0: no interface)
};

namespace label_thickness_detail {

// Per label: voxels, and interface faces normal to x, y, z (integers, so
// that sums in any grouping are exact).
struct Counts {
  std::uint64_t voxels = 0;
  std::array<std::uint64_t, 3> faces{};
};

// The weighted median of (value, weight) pairs: the smallest value whose
// cumulative weight reaches half of the total.
inline double weighted_median(std::vector<std::pair<double, double>> v) {
  std::sort(v.begin(), v.end());
  double total = 0, sum = 0;
  for (const auto& p : v) total += p.second;
  for (const auto& p : v)
    if ((sum += p.second) >= 0.5 * total) return p.first;
  return v.empty() ? 0 : v.back().first;
}

}  // namespace label_thickness_detail

/// `labels` has dims(), spacing() and voxel_material(i, j, k) (a
/// label-image domain or Voxel_labels).
template <class Labels>
Label_thickness label_thickness(const Labels& labels) {
  using label_thickness_detail::Counts;
  const std::array<std::size_t, 3> d = labels.dims();
  const auto& sp = labels.spacing();
  const std::size_t plane = d[0] * d[1];
  std::vector<int> material(plane * d[2]);
  parallel_chunks(d[2], 1, [&](std::size_t k, std::size_t) {
    std::size_t v = plane * k;
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i, ++v) material[v] = labels.voxel_material(i, j, k);
  });
  // Per plane k: its voxels and the faces to the +x, +y and +z neighbours.
  std::vector<std::unordered_map<int, Counts>> per_plane(d[2]);
  parallel_chunks(d[2], 1, [&](std::size_t k, std::size_t) {
    auto& c = per_plane[k];
    std::size_t v = plane * k;
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i, ++v) {
        const int m = material[v];
        ++c[m].voxels;
        const std::size_t next[3] = {i + 1 < d[0] ? v + 1 : v, j + 1 < d[1] ? v + d[0] : v,
                                     k + 1 < d[2] ? v + plane : v};
        for (int a = 0; a < 3; ++a)
          if (material[next[a]] != m)
            ++c[m].faces[std::size_t(a)], ++c[material[next[a]]].faces[std::size_t(a)];
      }
  });
  std::map<int, Counts> count;  // ordered: the median does not depend on hashing
  for (const auto& c : per_plane)
    for (const auto& [m, n] : c) {
      Counts& t = count[m];
      t.voxels += n.voxels;
      for (std::size_t a = 0; a < 3; ++a) t.faces[a] += n.faces[a];
    }
  const double face_area[3] = {sp[1] * sp[2], sp[0] * sp[2], sp[0] * sp[1]};
  const double voxel_volume = sp[0] * sp[1] * sp[2];
  std::unordered_map<int, float> thickness;
  std::vector<std::pair<double, double>> weighted;
  for (const auto& [m, n] : count) {
    double area = 0;
    for (std::size_t a = 0; a < 3; ++a) area += double(n.faces[a]) * face_area[a];
    const double t =
        area > 0 ? 2 * double(n.voxels) * voxel_volume / area : std::numeric_limits<double>::infinity();
    thickness[m] = float(t);
    if (area > 0) weighted.emplace_back(t, area);
  }
  Label_thickness out;
  out.reference = label_thickness_detail::weighted_median(std::move(weighted));
  out.per_voxel.resize(material.size());
  parallel_chunks(material.size(), std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t u = b; u < e; ++u) out.per_voxel[u] = thickness.find(material[u])->second;
  });
  return out;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_THICKNESS_H
