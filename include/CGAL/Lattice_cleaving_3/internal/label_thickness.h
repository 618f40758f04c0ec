// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The mean thickness of each label, T = 2 V / A (V its volume, A the area
// of the voxel faces it shares with other labels; a sheet of thickness t
// has T = t, a ball of radius r has T = 2r/3), and the area each pair of
// labels shares, from one scan of the voxels.
//
// Used by the tetrahedron budget's per-label floors (label_floors.h,
// doc/grading.md, rule 5): at a cell h a label loses a layer of order h
// along its interfaces, so its Dice falls roughly as 1 - c h / T, and the
// cost of an interface is its area over h^2. The box faces are not
// interfaces and do not count.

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
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

struct Label_thickness {
  std::map<int, double> thickness;                  // T per label (+inf: no interface)
  std::map<std::pair<int, int>, double> pair_area;  // (a, b), a < b: the area of their shared faces
  std::map<int, std::uint64_t> voxels;              // voxels per label
  Default_init_vector<int> material;                // the label of each voxel (x fastest)
  std::array<std::size_t, 3> dims{};                // of the voxel grid
};

/// A value per material, indexed by material: voxel_material() gives dense
/// indices 0 .. n-1 (n <= 65536, Labeled_image_cleaving_domain_3 and
/// Voxel_labels), so one vector lookup per voxel replaces a std::map find
/// (label_sizes on vtk_frog_tissue: 0.23 -> 0.10 s at 2 threads).
template <class T>
std::vector<T> per_material(const std::map<int, T>& values) {
  std::vector<T> out(values.empty() ? 0 : std::size_t(values.rbegin()->first) + 1, T{});
  for (const auto& [m, value] : values) out[std::size_t(m)] = value;
  return out;
}

/// The material of every voxel (x fastest) and the voxels per material.
struct Voxel_materials {
  Default_init_vector<int> material;
  std::map<int, std::uint64_t> voxels;
};

/// `labels` has dims() and voxel_material(i, j, k) (a label-image domain or
/// Voxel_labels). Planes in parallel; voxels are counted by runs of one
/// material (a hash update per run, not per voxel), summed in plane order.
template <class Labels>
Voxel_materials voxel_materials(const Labels& labels) {
  const std::array<std::size_t, 3> d = labels.dims();
  const std::size_t plane = d[0] * d[1];
  Voxel_materials out;
  out.material.resize(plane * d[2]);
  std::vector<std::unordered_map<int, std::uint64_t>> per_plane(d[2]);
  parallel_chunks(d[2], 1, [&](std::size_t k, std::size_t) {
    std::size_t v = plane * k;
    int run_material = labels.voxel_material(0, 0, k);
    std::uint64_t run = 0;
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i, ++v) {
        const int m = out.material[v] = labels.voxel_material(i, j, k);
        if (m != run_material) per_plane[k][run_material] += run, run_material = m, run = 0;
        ++run;
      }
    per_plane[k][run_material] += run;
  });
  for (const auto& c : per_plane)
    for (const auto& [m, n] : c) out.voxels[m] += n;
  return out;
}

/// `labels` has dims(), spacing() and voxel_material(i, j, k) (a
/// label-image domain or Voxel_labels).
template <class Labels>
Label_thickness label_thickness(const Labels& labels) {
  const std::array<std::size_t, 3> d = labels.dims();
  const auto& sp = labels.spacing();
  const std::size_t plane = d[0] * d[1];
  Voxel_materials scan = voxel_materials(labels);
  const Default_init_vector<int>& material = scan.material;
  // Per plane k: the faces to the +x, +y and +z neighbours per pair of
  // labels, normal to x, y, z (integers, so that sums in any grouping are
  // exact); a label's faces are those of its pairs.
  std::vector<std::map<std::pair<int, int>, std::array<std::uint64_t, 3>>> pairs_per_plane(d[2]);
  parallel_chunks(d[2], 1, [&](std::size_t k, std::size_t) {
    auto& pairs = pairs_per_plane[k];
    std::size_t v = plane * k;
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i, ++v) {
        const int m = material[v];
        const std::size_t next[3] = {i + 1 < d[0] ? v + 1 : v, j + 1 < d[1] ? v + d[0] : v,
                                     k + 1 < d[2] ? v + plane : v};
        for (int a = 0; a < 3; ++a)
          if (const int n = material[next[a]]; n != m) ++pairs[std::minmax(m, n)][std::size_t(a)];
      }
  });
  Label_thickness out;
  out.voxels = std::move(scan.voxels);
  std::map<std::pair<int, int>, std::array<std::uint64_t, 3>> pair_faces;
  std::map<int, std::array<std::uint64_t, 3>> label_faces;
  for (const auto& p : pairs_per_plane)
    for (const auto& [ab, n] : p)
      for (std::size_t a = 0; a < 3; ++a) {
        pair_faces[ab][a] += n[a];
        label_faces[ab.first][a] += n[a], label_faces[ab.second][a] += n[a];
      }
  const double face_area[3] = {sp[1] * sp[2], sp[0] * sp[2], sp[0] * sp[1]};
  const double voxel_volume = sp[0] * sp[1] * sp[2];
  auto area_of = [&](const std::array<std::uint64_t, 3>& faces) {
    double area = 0;
    for (std::size_t a = 0; a < 3; ++a) area += double(faces[a]) * face_area[a];
    return area;
  };
  for (const auto& [m, n] : out.voxels) {
    const auto f = label_faces.find(m);
    const double area = f == label_faces.end() ? 0 : area_of(f->second);
    out.thickness[m] =
        area > 0 ? 2 * double(n) * voxel_volume / area : std::numeric_limits<double>::infinity();
  }
  for (const auto& [ab, n] : pair_faces) out.pair_area[ab] = area_of(n);
  out.material = std::move(scan.material);
  out.dims = d;
  return out;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_THICKNESS_H
