// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The finest cell for a tetrahedron budget (criteria max_tetrahedra,
// doc/grading.md): the size of an adaptive mesh is predicted from the leaves
// of its octree alone (no tetrahedra, no labels), and the finest cell is
// raised until the prediction fits.
//
// Why the finest cell: it is the floor of the sizing field, so raising it
// coarsens exactly the places the budget cannot afford (close interfaces,
// sized below it) and leaves thick regions, already sized by their local
// feature size, alone. Thin labels get floors below it chosen from
// their mean thickness (label_floors.h), small labels one at which they
// hold two cells (label_sizes.h); both grow with it.
//
// The search: the mesh size N(h) falls roughly as h^-2 (interfaces) to h^-3
// (volume); secant steps on log N against log h, starting from slope -2,
// reach the budget in 2-4 predictions. Each prediction costs one octree
// build without its tetrahedra, except that a prediction far above the
// budget may stop early (Octree_lattice_3's max_leaves) and give only a
// lower bound: the first cells of a coarse budget (a head at voxel cells
// predicts 40M tetrahedra for a budget of 0.3M) cost what the budget does,
// not what the finest mesh would.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_BUDGET_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_BUDGET_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Output tetrahedra predicted from an octree's leaves per level: a leaf
/// among leaves of its own level has 12 BCC tetrahedra (24 per face pair,
/// shared), a leaf of a coarser level about 17.5 (its faces are split next
/// to finer leaves); cleaving then replaces each cut tetrahedron by a few,
/// about 13% more in all (both measured on the shared head volumes).
constexpr double fine_leaf_tetrahedra = 12.1, coarse_leaf_tetrahedra = 17.5, cleaving_growth = 1.13;

inline double predicted_tetrahedra(const std::vector<std::uint64_t>& leaves_per_level) {
  double n = 0;
  for (std::size_t l = 0; l < leaves_per_level.size(); ++l)
    n += double(leaves_per_level[l]) * (l == 0 ? fine_leaf_tetrahedra : coarse_leaf_tetrahedra);
  return cleaving_growth * n;
}

/// Predictions stop once they are known to exceed this multiple of the
/// budget (Octree_lattice_3's max_leaves): far enough above it that the
/// search's next cell, stepped from the bound, is at least 1.5x as coarse.
constexpr double prediction_cap = 4.0;

/// The leaves beyond which a prediction for `budget` stops: every leaf
/// weighs at least a fine leaf's predicted tetrahedra.
inline std::size_t prediction_max_leaves(std::size_t budget) {
  return std::size_t(prediction_cap * double(budget) / (cleaving_growth * fine_leaf_tetrahedra)) + 1;
}

/// A predicted size, or only a lower bound of it (a prediction stopped
/// once it exceeded a cap above the budget).
struct Size_prediction {
  double tetrahedra = 0;
  bool lower_bound = false;
  Size_prediction(double n = 0, bool bound = false) : tetrahedra(n), lower_bound(bound) {}
};

struct Budget_choice {
  double cell_size = 0;  // the finest cell chosen
  double predicted = 0;  // the predicted output tetrahedra at that cell
  int predictions = 0;   // octree builds the search took
};

/// The search's next cell after a prediction n at cell h: a secant step
/// by `slope` towards `target` (from a lower bound too: the true size is
/// larger, so the step falls short; it still coarsens the cell by at
/// least (4 / 0.93)^(1 / 3.5) = 1.5x, the bound being at least 4x the
/// budget and the slope at most -3.5), or, once a cell fits, the secant
/// step from the smallest one that does (fits_h, fits_n). Kept strictly inside the
/// bracket (over_h, fits_h) once there is one (the geometric mean
/// otherwise): the size is not smooth where small labels halve their
/// floors, and a step out of the bracket would repeat a cell.
inline double next_cell(double h, double n, bool lower_bound, double slope, double target, double fits_h,
                        double fits_n, double over_h) {
  const bool from_fit = lower_bound && fits_h > 0;
  double next = (from_fit ? fits_h : h) * std::pow(target / (from_fit ? fits_n : n), 1.0 / slope);
  if (fits_h > 0 && over_h < fits_h && !(next > over_h * 1.001 && next < fits_h / 1.001))
    next = std::sqrt(over_h * fits_h);
  else if (fits_h > 0)
    next = std::min(next, fits_h);
  return next;
}

/// The smallest finest cell h >= h0 (up to the search's resolution of a few
/// percent of the budget) with predict(h) <= budget; predict(h) is the
/// predicted output size with finest cell h (a Size_prediction, or a
/// double: exact). Gives h0 when it fits. A lower bound above the budget
/// rules its cell out (next_cell says where the search goes from it); only
/// exact predictions give the slope.
/// `h_max` caps the cell: a floor beyond the box coarsens nothing more, and
/// far beyond it the sizing grid's quantum would grow past the small labels'
/// cell (they would be lost). The prediction need not fall with the cell
/// (a small label's floor is halved until it holds two cells, so it goes up
/// and down as the cell grows): when no prediction fits, the cell of
/// the smallest prediction is taken and the mesh is larger than the budget.
template <class Predict>
Budget_choice cell_size_for_budget(double h0, double budget, Predict&& predict,
                                   double h_max = std::numeric_limits<double>::infinity()) {
  h_max = std::max(h_max, 1.01 * h0);
  Budget_choice best;
  auto fits = [budget](const Size_prediction& q) { return q.tetrahedra <= budget && !q.lower_bound; };
  double h = h0;
  Size_prediction p = predict(h);
  best.predictions = 1;
  if (fits(p)) {
    best.cell_size = h, best.predicted = p.tetrahedra;
    return best;
  }
  // The smallest prediction so far (an exact one before any lower bound).
  double min_h = h, min_n = p.tetrahedra;
  bool min_bound = p.lower_bound;
  auto note = [&](double hh, const Size_prediction& q) {
    ++best.predictions;
    if ((q.lower_bound == min_bound && q.tetrahedra < min_n) || (min_bound && !q.lower_bound))
      min_h = hh, min_n = q.tetrahedra, min_bound = q.lower_bound;
  };
  // Aim a little below the budget so that the accepted prediction lands in
  // [0.85, 1] x budget; at most 10 predictions (lower bounds cost little).
  const double target = 0.93 * budget;
  double slope = -2.0, h_prev = 0, n_prev = 0;  // the last exact prediction
  double fits_h = 0, fits_n = 0;                // smallest cell found that fits
  double over_h = h0;                           // largest cell found that does not
  for (int step = 0; step < 9; ++step) {
    const double n = p.tetrahedra;
    if (!p.lower_bound) {
      if (h_prev > 0 && h != h_prev && n != n_prev && n > 0 && n_prev > 0)
        slope = std::clamp(std::log(n / n_prev) / std::log(h / h_prev), -3.5, -1.0);
      h_prev = h, n_prev = n;
    }
    h = next_cell(h, n, p.lower_bound, slope, target, fits_h, fits_n, over_h);
    if (!(h > h0)) h = h0 * 1.01;
    h = std::min(h, h_max);
    p = predict(h);
    note(h, p);
    const bool fit = fits(p);
    if (fit && (fits_h == 0 || h < fits_h)) fits_h = h, fits_n = p.tetrahedra;
    if (!fit) over_h = std::max(over_h, h);
    if (fit && p.tetrahedra >= 0.85 * budget) break;
    if (h >= h_max && !fit) break;                                       // nothing coarser is possible
    if (fits_h > 0 && over_h < fits_h && fits_h < 1.01 * over_h) break;  // bracketed to 1%
  }
  if (fits_h == 0) {
    // Not reached in the steps given: double the cell until it fits, a
    // bounded number of times, up to h_max; else the smallest prediction.
    for (double x = std::min(2 * h, h_max); h < h_max; x = std::min(2 * x, h_max)) {
      const Size_prediction px = predict(x);
      note(x, px);
      if (fits(px)) {
        fits_h = x, fits_n = px.tetrahedra;
        break;
      }
      if (x >= h_max || best.predictions >= 28) break;
    }
    if (fits_h == 0) fits_h = min_h, fits_n = min_n;
  }
  best.cell_size = fits_h, best.predicted = fits_n;
  return best;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_BUDGET_H
