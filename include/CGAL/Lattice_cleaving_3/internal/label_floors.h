// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The tetrahedron budget's per-label floors (doc/grading.md, rule 5): how
// many octree levels below the budget's floor each label's interfaces are
// cleaved, chosen from the labels' mean thickness and the areas they share
// (label_thickness.h).
//
// The model: at interface cell h a label of mean thickness T loses a layer
// of order h, so its Dice falls as 1 - c h / T; an interface of area A
// costs about A / h^2 tetrahedra. Under a budget B, cells h_l = h 2^-k_l
// for label l (an interface takes the finer cell of its two labels) give
//   h = sqrt(sum_ab A_ab 4^max(k_a, k_b) / B),
// so the worst label's loss is proportional to
//   F(k) = sqrt(sum_ab A_ab 4^max(k_a, k_b)) * max_l 2^-k_l / T_l,
// whatever B. The choice minimises F exactly (label_floor_shifts); all
// k = 0, one floor for every interface, is among the candidates, so the
// choice never predicts a worse label than no choice. Powers
// of two because the floor is an octree level and so are its halvings; a
// floor between two levels would round down to the finer one.
//
// Why a minimax and not a fixed rule such as "halve the floor of labels
// thinner than the median": on a brain parcellation the median rule halved
// the cortex (thin, and a third of the interface area), the budget's floor
// then doubled, and the cerebellar white matter lost 15% of its volume for
// no gain on the worst label, a 1337-voxel one already at its floor.
//
// Labels of fewer than min_steering_voxels voxels do not steer the choice
// (they keep k = 0 and follow their neighbours' shifts on shared
// interfaces; rule 6, label_sizes.h, keeps them present). Their mean
// thickness is that of their voxelisation, often under one voxel, so they
// set the minimax's worst loss whatever the others get: on a torso at a
// 0.2M budget a dozen labels of 70-230 voxels made every other label
// shift too, the floor rose 3.5x, and two 2500-voxel organs fell from
// Dice 0.82 to 0.42 and 0.57.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_FLOORS_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_FLOORS_H

#include <CGAL/Lattice_cleaving_3/internal/label_thickness.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// At most this many levels below the budget's floor (16x finer).
constexpr int max_label_floor_shift = 4;

/// Labels of fewer voxels do not steer the floors (the header comment): the
/// size below which a label's Dice says more about its voxelisation than
/// about the mesh (issue #9 and benchmark/mesh_accuracy count labels from
/// the same size).
constexpr std::uint64_t min_steering_voxels = 1000;

namespace label_floors_detail {

// The shifts that bring every label's loss 2^-k / T to at most tau (up to
// the cap).
inline std::map<int, int> shifts_for(const std::map<int, double>& thickness, double tau) {
  std::map<int, int> k;
  for (const auto& [l, t] : thickness) {
    int s = 0;
    while (s < max_label_floor_shift && std::isfinite(t) && std::ldexp(1.0, -s) / t > tau) ++s;
    k[l] = s;
  }
  return k;
}

// F(k): sqrt(interface cost) times the worst loss max_l 2^-k_l / T_l.
inline double objective(const std::map<int, double>& thickness,
                        const std::map<std::pair<int, int>, double>& pair_area, const std::map<int, int>& k) {
  double cost = 0, worst = 0;
  for (const auto& [ab, area] : pair_area)
    cost += area * std::ldexp(1.0, 2 * std::max(k.at(ab.first), k.at(ab.second)));
  for (const auto& [l, t] : thickness)
    if (std::isfinite(t)) worst = std::max(worst, std::ldexp(1.0, -k.at(l)) / t);
  return std::sqrt(cost) * worst;
}

}  // namespace label_floors_detail

/// The floor shift k_l in [0, max_label_floor_shift] of every label (its
/// interface cells are the budget's floor / 2^k_l) that minimises F (the
/// header comment). A minimiser brings every label to the worst loss it
/// reaches and no further (a finer floor only costs), so it is one of the
/// threshold choices shifts_for(tau) with tau a label's loss 2^-j / T_l:
/// all of them are tried, the coarsest first, and ties keep the coarser.
inline std::map<int, int> label_floor_shifts(const std::map<int, double>& thickness,
                                             const std::map<std::pair<int, int>, double>& pair_area) {
  using namespace label_floors_detail;
  std::vector<double> taus;
  for (const auto& [l, t] : thickness)
    if (std::isfinite(t))
      for (int j = 0; j <= max_label_floor_shift; ++j) taus.push_back(std::ldexp(1.0, -j) / t);
  std::sort(taus.begin(), taus.end(), std::greater<double>());
  std::map<int, int> best = shifts_for(thickness, std::numeric_limits<double>::infinity());
  double f = objective(thickness, pair_area, best);
  for (const double tau : taus) {
    std::map<int, int> k = shifts_for(thickness, tau);
    const double g = objective(thickness, pair_area, k);
    if (g < f * (1 - 1e-9)) best = std::move(k), f = g;
  }
  return best;
}

/// The thickness of the labels that steer the floors: +inf (no loss to
/// lift) for those of fewer than min_steering_voxels voxels.
inline std::map<int, double> steering_thickness(const Label_thickness& t) {
  std::map<int, double> out = t.thickness;
  for (auto& [l, thickness] : out) {
    const auto n = t.voxels.find(l);
    if (n == t.voxels.end() || n->second < min_steering_voxels)
      thickness = std::numeric_limits<double>::infinity();
  }
  return out;
}

/// The floor shift of each voxel's label (x fastest).
inline Default_init_vector<std::uint8_t> voxel_floor_shifts(const Label_thickness& t) {
  std::map<int, std::uint8_t> k;
  for (const auto& [label, shift] : label_floor_shifts(steering_thickness(t), t.pair_area))
    k[label] = std::uint8_t(shift);
  const std::vector<std::uint8_t> shift_of = per_material(k);
  Default_init_vector<std::uint8_t> out(t.material.size());
  parallel_chunks(out.size(), std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t u = b; u < e; ++u) out[u] = shift_of[std::size_t(t.material[u])];
  });
  return out;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_LABEL_FLOORS_H
