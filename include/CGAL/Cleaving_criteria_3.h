// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Cleaving_criteria_3<K> and the CGAL::parameters:: named parameters
// that build it.

#ifndef CGAL_CLEAVING_CRITERIA_3_H
#define CGAL_CLEAVING_CRITERIA_3_H

#include <cmath>
#include <cstddef>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Progress callback: `(stage name, fraction done in [0,1])`.
using Progress_callback = std::function<void(const char*, double)>;

/// The bag of named parameters behind `CGAL::parameters::cell_size(...)`
/// and friends. Each setter returns a copy so calls chain:
/// `parameters::cell_size(0.5).alpha_short(0.3)`.
struct Cleaving_parameters {
  double cell_size_ = 0;  // 0: use the domain's sampling step
  // Violation thresholds as fractions of the edge length (section 3.4).
  // alpha_short belongs to the short BCC edges (the primal-dual diagonals,
  // length sqrt(3)/2 h); alpha_long to the long, axis-parallel edges of
  // length h. Defaults: section 5.1 of the paper. See doc/algorithm.md for
  // why the larger value goes with the shorter edges.
  double alpha_short_ = 0.357;
  double alpha_long_ = 0.203;
  // Warp guard: a warp is shortened until every incident lattice
  // tetrahedron keeps a minimum dihedral angle above this (degrees).
  double warp_guard_angle_ = 1.0;
  std::size_t max_lattice_vertices_ = std::size_t(1) << 31;
  unsigned threads_ = 0;  // 0: all hardware threads; the result never depends on it
  // Grading (section 3.7): fine cells only near interfaces, octree cells
  // growing away from them. max_cell_size_ caps the coarsest cell (0: no
  // cap); grading_rate_ is the Lipschitz constant of the data-driven sizing
  // field: a cell at distance d from the nearest interface cell may be as
  // large as cell_size + grading_rate * d. sizing_field_ (physical units,
  // optional) further caps the cell size at each point.
  bool grading_ = true;
  double max_cell_size_ = 0;
  double grading_rate_ = 1.0;
  std::function<double(double, double, double)> sizing_field_;
  Progress_callback progress_;

  Cleaving_parameters cell_size(double h) const {
    auto p = *this;
    p.cell_size_ = h;
    return p;
  }
  Cleaving_parameters alpha_short(double a) const {
    auto p = *this;
    p.alpha_short_ = a;
    return p;
  }
  Cleaving_parameters alpha_long(double a) const {
    auto p = *this;
    p.alpha_long_ = a;
    return p;
  }
  Cleaving_parameters warp_guard_angle(double deg) const {
    auto p = *this;
    p.warp_guard_angle_ = deg;
    return p;
  }
  Cleaving_parameters max_lattice_vertices(std::size_t n) const {
    auto p = *this;
    p.max_lattice_vertices_ = n;
    return p;
  }
  Cleaving_parameters progress(Progress_callback f) const {
    auto p = *this;
    p.progress_ = std::move(f);
    return p;
  }
  Cleaving_parameters threads(unsigned n) const {
    auto p = *this;
    p.threads_ = n;
    return p;
  }
  Cleaving_parameters grading(bool on) const {
    auto p = *this;
    p.grading_ = on;
    return p;
  }
  Cleaving_parameters max_cell_size(double s) const {
    auto p = *this;
    p.max_cell_size_ = s;
    return p;
  }
  Cleaving_parameters grading_rate(double r) const {
    auto p = *this;
    p.grading_rate_ = r;
    return p;
  }
  Cleaving_parameters sizing_field(std::function<double(double, double, double)> f) const {
    auto p = *this;
    p.sizing_field_ = std::move(f);
    return p;
  }
};

}  // namespace Lattice_cleaving_3

namespace parameters {
// Note: CGAL's <CGAL/Mesh_criteria_3.h> declares a Boost.Parameter keyword
// `CGAL::parameters::cell_size`; do not include both headers in one
// translation unit (the benchmarks keep Mesh_3 in its own file).
inline Lattice_cleaving_3::Cleaving_parameters cell_size(double h) {
  return Lattice_cleaving_3::Cleaving_parameters().cell_size(h);
}
inline Lattice_cleaving_3::Cleaving_parameters alpha_short(double a) {
  return Lattice_cleaving_3::Cleaving_parameters().alpha_short(a);
}
inline Lattice_cleaving_3::Cleaving_parameters alpha_long(double a) {
  return Lattice_cleaving_3::Cleaving_parameters().alpha_long(a);
}
inline Lattice_cleaving_3::Cleaving_parameters warp_guard_angle(double d) {
  return Lattice_cleaving_3::Cleaving_parameters().warp_guard_angle(d);
}
inline Lattice_cleaving_3::Cleaving_parameters max_lattice_vertices(std::size_t n) {
  return Lattice_cleaving_3::Cleaving_parameters().max_lattice_vertices(n);
}
inline Lattice_cleaving_3::Cleaving_parameters progress(Lattice_cleaving_3::Progress_callback f) {
  return Lattice_cleaving_3::Cleaving_parameters().progress(std::move(f));
}
inline Lattice_cleaving_3::Cleaving_parameters threads(unsigned n) {
  return Lattice_cleaving_3::Cleaving_parameters().threads(n);
}
inline Lattice_cleaving_3::Cleaving_parameters grading(bool on) {
  return Lattice_cleaving_3::Cleaving_parameters().grading(on);
}
inline Lattice_cleaving_3::Cleaving_parameters max_cell_size(double s) {
  return Lattice_cleaving_3::Cleaving_parameters().max_cell_size(s);
}
inline Lattice_cleaving_3::Cleaving_parameters grading_rate(double r) {
  return Lattice_cleaving_3::Cleaving_parameters().grading_rate(r);
}
inline Lattice_cleaving_3::Cleaving_parameters sizing_field(std::function<double(double, double, double)> f) {
  return Lattice_cleaving_3::Cleaving_parameters().sizing_field(std::move(f));
}
}  // namespace parameters

/// Meshing criteria for `make_cleaved_mesh_3`: the lattice cell size (in the
/// domain's physical units) and the violation thresholds.
template <class K>
class Cleaving_criteria_3 {
 public:
  using FT = typename K::FT;

  Cleaving_criteria_3() = default;
  explicit Cleaving_criteria_3(const Lattice_cleaving_3::Cleaving_parameters& p) : p_(p) { validate(); }

  double cell_size() const { return p_.cell_size_; }
  double alpha_short() const { return p_.alpha_short_; }
  double alpha_long() const { return p_.alpha_long_; }
  double warp_guard_angle() const { return p_.warp_guard_angle_; }
  std::size_t max_lattice_vertices() const { return p_.max_lattice_vertices_; }
  const Lattice_cleaving_3::Progress_callback& progress() const { return p_.progress_; }
  unsigned threads() const { return p_.threads_; }
  bool grading() const { return p_.grading_; }
  double max_cell_size() const { return p_.max_cell_size_; }
  double grading_rate() const { return p_.grading_rate_; }
  const Lattice_cleaving_3::Cleaving_parameters& parameters() const { return p_; }

 private:
  void validate() const {
    auto fail = [](const std::string& what) { throw std::invalid_argument("Cleaving_criteria_3: " + what); };
    if (!std::isfinite(p_.cell_size_) || p_.cell_size_ < 0)
      fail("cell_size must be a positive finite number");
    // alpha >= 0.5 would let the violation regions of both ends of an edge
    // overlap: every cut would violate some vertex.
    if (!(p_.alpha_short_ >= 0 && p_.alpha_short_ < 0.5)) fail("alpha_short must be in [0, 0.5)");
    if (!(p_.alpha_long_ >= 0 && p_.alpha_long_ < 0.5)) fail("alpha_long must be in [0, 0.5)");
    if (!(p_.warp_guard_angle_ >= 0 && p_.warp_guard_angle_ < 30))
      fail("warp_guard_angle must be in [0, 30) degrees");
    if (!std::isfinite(p_.max_cell_size_) || p_.max_cell_size_ < 0)
      fail("max_cell_size must be >= 0 (0: no cap)");
    if (!(p_.grading_rate_ > 0) || !std::isfinite(p_.grading_rate_))
      fail("grading_rate must be a positive number");
  }
  Lattice_cleaving_3::Cleaving_parameters p_;
};

}  // namespace CGAL

#endif  // CGAL_CLEAVING_CRITERIA_3_H
