// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The voxel count that sets each voxel's small-label floor.
//
// Used by the tetrahedron budget (tetrahedron_budget.h): when the budget
// raises the floor of the interface cells, a label smaller than a few floor
// cells could fall between lattice vertices and vanish from the mesh; its
// voxels get a floor at which the label holds two cells, down to the
// domain's own cell (Sizing_grid_options::label_sizes).
//
// Labels of at least min_steering_voxels voxels use their whole volume:
// their fragments (a label image's noise and staircase pieces form
// thousands of components) would cost more than the budget if each were
// refined for itself, and such a label is kept by its bulk anyway.
// Smaller labels are there to be present, not accurate (they do not steer
// the floors either, label_floors.h): only their largest connected
// component (6-connected; ties: the one with the first voxel) is refined,
// until it holds two cells, and their other fragments follow the
// interface floors. Refining every fragment at the cell of the label's
// volume cost a graded ball of octree leaves per fragment (the 2:1
// balance), most of the fragments vanished at that cell all the same, and
// on vtk_frog_tissue (10 labels of 4-252 voxels in 208 fragments) it made
// 0.37M of tetrahedra the smallest mesh whatever the budget.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_SIZES_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_SIZES_H

#include <CGAL/Lattice_cleaving_3/internal/label_floors.h>
#include <CGAL/Lattice_cleaving_3/internal/label_thickness.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

namespace label_sizes_detail {

constexpr std::uint32_t no_size = 0xffffffffu;  // no small-label floor

// Writes into `size` the voxel count of the largest 6-connected component
// of each material of fewer than min_steering_voxels voxels, on that
// component's voxels. Union-find over those materials' voxels only (at
// most that many per material), in index order, the smaller root kept: a
// root is its component's first voxel, the tie-break, whatever the threads.
inline void set_largest_small_components(const Default_init_vector<int>& material,
                                         const std::array<std::size_t, 3>& d,
                                         const std::map<int, std::uint64_t>& voxels,
                                         Default_init_vector<std::uint32_t>& size) {
  std::map<int, char> small_of;
  for (const auto& [m, n] : voxels) small_of[m] = n < min_steering_voxels;
  const std::vector<char> small = per_material(small_of);
  if (std::find(small.begin(), small.end(), 1) == small.end()) return;
  // The small materials' voxels, ascending (planes in parallel,
  // concatenated in order).
  const std::size_t plane = d[0] * d[1];
  const std::vector<std::size_t> at = parallel_gather<std::size_t>(
      d[2], 1, [&](std::size_t kb, std::size_t ke, std::vector<std::size_t>& out) {
        for (std::size_t v = plane * kb; v < plane * ke; ++v)
          if (small[std::size_t(material[v])]) out.push_back(v);
      });
  std::vector<std::size_t> root(at.size());
  std::iota(root.begin(), root.end(), std::size_t(0));
  auto find = [&](std::size_t p) {
    while (root[p] != p) p = root[p] = root[root[p]];
    return p;
  };
  const std::size_t step[3] = {1, d[0], plane};
  for (std::size_t p = 0; p < at.size(); ++p) {
    const std::size_t v = at[p];
    const bool has[3] = {v % d[0] > 0, (v / d[0]) % d[1] > 0, v / plane > 0};
    for (int a = 0; a < 3; ++a) {
      if (!has[a] || material[v - step[a]] != material[v]) continue;
      const std::size_t q = std::size_t(std::lower_bound(at.begin(), at.end(), v - step[a]) - at.begin());
      const std::size_t r = find(p), s = find(q);
      if (r != s) root[std::max(r, s)] = std::min(r, s);
    }
  }
  std::vector<std::size_t> count(at.size(), 0);
  for (std::size_t p = 0; p < at.size(); ++p) ++count[root[p] = find(p)];  // roots come first
  std::map<int, std::size_t> largest;  // material -> root of its largest component
  for (std::size_t p = 0; p < at.size(); ++p) {
    if (root[p] != p) continue;
    const auto [b, fresh] = largest.emplace(material[at[p]], p);
    if (!fresh && count[p] > count[b->second]) b->second = p;
  }
  for (std::size_t p = 0; p < at.size(); ++p)
    if (largest.at(material[at[p]]) == root[p]) size[at[p]] = std::uint32_t(count[root[p]]);
}

}  // namespace label_sizes_detail

/// Per voxel (x fastest) of a grid of dims `d` with materials `material`
/// and voxel counts per material `voxels`: the voxel count its small-label
/// floor is chosen from (the header comment): its material's count for
/// materials of at least min_steering_voxels voxels; for smaller ones, the
/// size of the material's largest component on that component and
/// 2^32 - 1 (no floor) elsewhere. Counts saturate at 2^32 - 1.
inline Default_init_vector<std::uint32_t> label_sizes(const Default_init_vector<int>& material,
                                                      const std::array<std::size_t, 3>& d,
                                                      const std::map<int, std::uint64_t>& voxels) {
  using namespace label_sizes_detail;
  std::map<int, std::uint32_t> count;
  for (const auto& [m, n] : voxels)
    count[m] = n < min_steering_voxels ? no_size : std::uint32_t(std::min<std::uint64_t>(n, no_size));
  const std::vector<std::uint32_t> of_material = per_material(count);
  Default_init_vector<std::uint32_t> size(material.size());
  parallel_chunks(size.size(), std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t u = b; u < e; ++u) size[u] = of_material[std::size_t(material[u])];
  });
  set_largest_small_components(material, d, voxels, size);
  return size;
}

/// The same for `labels`, with dims() and voxel_material(i, j, k) (a
/// label-image domain or Voxel_labels).
template <class Labels>
Default_init_vector<std::uint32_t> label_sizes(const Labels& labels) {
  const Voxel_materials scan = voxel_materials(labels);
  return label_sizes(scan.material, labels.dims(), scan.voxels);
}

/// The same from label_thickness(), whose scan already has the labels and
/// their counts (no second pass over the image).
inline Default_init_vector<std::uint32_t> label_sizes(const Label_thickness& t) {
  return label_sizes(t.material, t.dims, t.voxels);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_SIZES_H
