// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Implicit_functions_cleaving_domain_3<K>: a model of CleavingDomain_3
// given by one indicator function per material.

#ifndef CGAL_IMPLICIT_FUNCTIONS_CLEAVING_DOMAIN_3_H
#define CGAL_IMPLICIT_FUNCTIONS_CLEAVING_DOMAIN_3_H

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {

/// Multi-material domain given by indicator functions: material `i` occupies
/// the points where `f[i]` is strictly the largest (section 3.1 of the
/// paper). Material labels are `0 .. f.size()-1` unless a label vector is
/// given. Functions must be continuous and finite; a NaN or infinite value is
/// reported with `std::domain_error` naming the function and the point.
template <class K>
class Implicit_functions_cleaving_domain_3 {
 public:
  using Geom_traits = K;
  using FT = typename K::FT;
  using Point_3 = typename K::Point_3;
  using Iso_cuboid_3 = typename K::Iso_cuboid_3;
  using Function = std::function<double(const Point_3&)>;

  template <class FunctionRange>
  Implicit_functions_cleaving_domain_3(const FunctionRange& functions, const Iso_cuboid_3& box,
                                       std::vector<int> labels = {})
      : box_(box), labels_(std::move(labels)) {
    for (const auto& f : functions) functions_.emplace_back(f);
    if (functions_.empty())
      throw std::invalid_argument("Implicit_functions_cleaving_domain_3: no indicator function given");
    if (labels_.empty())
      for (std::size_t i = 0; i < functions_.size(); ++i) labels_.push_back(int(i));
    if (labels_.size() != functions_.size())
      throw std::invalid_argument(
          "Implicit_functions_cleaving_domain_3: the label vector and the function vector differ in size");
    for (int a = 0; a < 3; ++a)
      if (!(box_.max_coord(a) > box_.min_coord(a)))
        throw std::invalid_argument(
            "Implicit_functions_cleaving_domain_3: the bounding box is empty or flat");
  }

  int number_of_materials() const { return int(functions_.size()); }
  int material_label(int m) const { return labels_[std::size_t(m)]; }
  const Iso_cuboid_3& bbox() const { return box_; }
  /// No natural sampling step: the criteria must give a cell size.
  double sampling_step() const { return 0.0; }

  double indicator(int m, const Point_3& p) const {
    const double v = functions_[std::size_t(m)](p);
    if (!std::isfinite(v)) report_non_finite(m, p, v);
    return v;
  }

  void indicators(const Point_3& p, const int* materials, int n, double* out) const {
    for (int i = 0; i < n; ++i) out[i] = indicator(materials[i], p);
  }

  /// Index of the largest indicator at `p`; ties go to the smallest index.
  int material_at(const Point_3& p) const {
    int best = 0;
    double best_value = indicator(0, p);
    for (int m = 1; m < number_of_materials(); ++m) {
      const double v = indicator(m, p);
      if (v > best_value) {
        best = m;
        best_value = v;
      }
    }
    return best;
  }

 private:
  [[noreturn]] void report_non_finite(int m, const Point_3& p, double v) const {
    std::ostringstream s;
    s << "Implicit_functions_cleaving_domain_3: indicator function " << m << " returned " << v << " at ("
      << p.x() << ", " << p.y() << ", " << p.z() << ")";
    throw std::domain_error(s.str());
  }

  Iso_cuboid_3 box_;
  std::vector<Function> functions_;
  std::vector<int> labels_;
};

}  // namespace CGAL

#endif  // CGAL_IMPLICIT_FUNCTIONS_CLEAVING_DOMAIN_3_H
