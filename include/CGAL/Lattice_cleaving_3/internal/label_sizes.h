// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The voxel count of each voxel's label (the label's whole volume).
//
// Used by the tetrahedron budget (tetrahedron_budget.h): when the budget
// raises the floor of the interface cells, a label smaller than a few floor
// cells could fall between lattice vertices and vanish from the mesh; its
// voxels get a floor at which the label holds two cells, down to the
// domain's own cell (Sizing_grid_options::label_sizes).
// Whole labels, not connected components: a label image's voxel noise and
// staircase fragments form thousands of small components, and refining all
// of them to the voxel would cost more than the budget; a small label is
// rare and costs little.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_SIZES_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_SIZES_H

#include <CGAL/Lattice_cleaving_3/internal/label_thickness.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// `labels` has dims() and voxel_material(i, j, k) (a label-image domain or
/// Voxel_labels). Returns, per voxel (x fastest), the number of voxels of
/// its label (saturated at 2^32 - 1).
template <class Labels>
std::vector<std::uint32_t> label_sizes(const Labels& labels) {
  const std::array<std::size_t, 3> d = labels.dims();
  const std::size_t plane = d[0] * d[1];
  std::vector<int> material(plane * d[2]);
  // Counts per plane in parallel, summed in plane order.
  std::vector<std::unordered_map<int, std::uint64_t>> counts(d[2]);
  parallel_chunks(d[2], 1, [&](std::size_t k, std::size_t) {
    std::size_t v = plane * k;
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i, ++v) ++counts[k][material[v] = labels.voxel_material(i, j, k)];
  });
  std::unordered_map<int, std::uint64_t> count;
  for (const auto& c : counts)
    for (const auto& [m, n] : c) count[m] += n;
  std::vector<std::uint32_t> size(material.size());
  parallel_chunks(size.size(), std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t u = b; u < e; ++u)
      size[u] = std::uint32_t(std::min<std::uint64_t>(count.find(material[u])->second, 0xffffffffu));
  });
  return size;
}

/// The same from the voxel counts and labels of label_thickness(), whose
/// scan already has them (no second pass over the image).
inline std::vector<std::uint32_t> label_sizes(const Label_thickness& t) {
  std::vector<std::uint32_t> size(t.material.size());
  parallel_chunks(size.size(), std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t u = b; u < e; ++u)
      size[u] = std::uint32_t(std::min<std::uint64_t>(t.voxels.find(t.material[u])->second, 0xffffffffu));
  });
  return size;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_SIZES_H
