// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Cleaving_criteria_3<K>: the geometric criteria of make_cleaved_mesh_3,
// built from keyword named parameters the way CGAL 5.5's Mesh_criteria_3 is:
//
//   CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = 0.05,
//                                         CGAL::parameters::grading = false);

#ifndef CGAL_CLEAVING_CRITERIA_3_H
#define CGAL_CLEAVING_CRITERIA_3_H

#include <CGAL/Lattice_cleaving_3/parameters.h>
#include <CGAL/number_utils.h>

#include <boost/parameter/aux_/is_tagged_argument.hpp>
#include <boost/parameter/compose.hpp>

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Progress callback: `(stage name, fraction done in [0,1])`.
using Progress_callback = std::function<void(const char*, double)>;

/// Sizing field: `(x, y, z)` in physical units -> largest cell size allowed there.
using Sizing_function = std::function<double(double, double, double)>;

/// The values of a `Cleaving_criteria_3`, read by the pipeline stages.
struct Cleaving_parameters {
  double cell_size_ = 0;  // finest lattice cell; 0: the domain's sampling step
  // Violation thresholds as fractions of the edge length (section 3.4).
  // alpha_short belongs to the short BCC edges (the primal-dual diagonals,
  // length sqrt(3)/2 h); alpha_long to the long, axis-parallel edges of
  // length h. Defaults: section 5.1 of the paper. See doc/algorithm.md for
  // why the larger value goes with the shorter edges.
  double alpha_short_ = 0.357;
  double alpha_long_ = 0.203;
  // Warp guard: a warp is shortened until every incident lattice
  // tetrahedron keeps a minimum dihedral angle above this (degrees). Not
  // given: 1 on the uniform lattice, whose warped shapes the paper's alphas
  // already bound (the guard is a backstop there), and
  // adaptive_warp_guard_angle on the adaptive one, whose transition
  // tetrahedra start flatter and would otherwise be flattened by warps of
  // their vertices (doc/algorithm.md, section 6).
  double warp_guard_angle_ = 1.0;
  bool warp_guard_angle_given_ = false;
  std::size_t max_lattice_vertices_ = std::size_t(1) << 31;
  // Grading (section 3.7): fine cells only near interfaces, octree cells
  // growing away from them. max_cell_size_ caps the coarsest cell (0: no
  // cap); grading_rate_ is the Lipschitz constant of the sizing field: a
  // cell at distance d from the nearest interface cell may be as large as
  // cell_size + grading_rate * d. feature_scale_ divides the local feature
  // size of the data into a cell size (cells per feature). sizing_field_
  // (physical units, optional) further caps the cell size at each point.
  bool grading_ = true;
  double max_cell_size_ = 0;
  double grading_rate_ = 1.0;
  double feature_scale_ = 1.0;
  Sizing_function sizing_field_;
  // Under a tetrahedron budget, thin labels get interface floors below the
  // budget's, chosen from the labels' mean thickness and shared areas to
  // lift the worst label (doc/grading.md, rule 5, label_floors.h): higher
  // min Dice at the same size, lower min dihedral angles (more level
  // transitions meet interfaces).
  bool thin_label_floors_ = true;
  // Tetrahedron budget of adaptive meshes (doc/grading.md): the finest cell
  // grows until the predicted mesh has at most this many tetrahedra. Given
  // or not: not given, the default applies only when the finest cell is the
  // domain's own (an explicit cell_size is obeyed as given). 0: no budget.
  std::size_t max_tetrahedra_ = 0;
  bool max_tetrahedra_given_ = false;
};

/// The warp guard of adaptive meshes when warp_guard_angle is not given.
constexpr double adaptive_warp_guard_angle = 10.0;

/// The budget of adaptive meshes when neither max_tetrahedra nor cell_size
/// is given: the middle of the 0.2-3M tetrahedra a finite-element model
/// usually wants (doc/grading.md).
constexpr std::size_t default_max_tetrahedra = 2000000;

/// The tetrahedron budget in effect for these parameters (0: none).
inline std::size_t tetrahedron_budget(const Cleaving_parameters& p) {
  if (!p.grading_) return 0;
  if (p.max_tetrahedra_given_) return p.max_tetrahedra_;
  return p.cell_size_ > 0 ? 0 : default_max_tetrahedra;
}

namespace internal {

/// Marks a keyword that was not given (its type, not a value, says so).
struct Not_given {};

template <class T>
constexpr bool is_given = !std::is_same<std::decay_t<T>, Not_given>::value;

/// A number given to a keyword (built-in or a CGAL number type such as K::FT).
template <class T>
double criteria_number(const T& value) {
  static_assert(!std::is_same<T, bool>::value,
                "Cleaving_criteria_3: this keyword takes a number, not a bool");
  if constexpr (std::is_arithmetic<T>::value)
    return static_cast<double>(value);
  else
    return CGAL::to_double(value);
}

template <class F>
Sizing_function sizing_function(const F& f) {
  if constexpr (!is_given<F>) {
    return Sizing_function();
  } else {
    static_assert(
        std::is_invocable_r<double, const F&, double, double, double>::value,
        "Cleaving_criteria_3: sizing_field must be callable as double(double x, double y, double z) "
        "(the largest cell size at a point); use max_cell_size for a constant cap");
    return Sizing_function(f);
  }
}

template <class Argument>
constexpr bool is_criteria_keyword() {
  namespace tag = CGAL::parameters::tag;
  using Key = typename Argument::key_type;
  return std::is_same<Key, tag::cell_size_>::value || std::is_same<Key, tag::min_cell_size_>::value ||
         std::is_same<Key, tag::max_cell_size_>::value || std::is_same<Key, tag::feature_scale_>::value ||
         std::is_same<Key, tag::grading_rate_>::value || std::is_same<Key, tag::sizing_field_>::value ||
         std::is_same<Key, tag::grading_>::value || std::is_same<Key, tag::alpha_short_>::value ||
         std::is_same<Key, tag::alpha_long_>::value || std::is_same<Key, tag::warp_guard_angle_>::value ||
         std::is_same<Key, tag::max_lattice_vertices_>::value ||
         std::is_same<Key, tag::max_tetrahedra_>::value || std::is_same<Key, tag::thin_label_floors_>::value;
}

/// Reads a Boost.Parameter argument pack (the pattern of Mesh_criteria_3's
/// base class).
class Cleaving_criteria_3_impl {
 public:
  template <class ArgumentPack>
  explicit Cleaving_criteria_3_impl(const ArgumentPack& args) {
    namespace np = CGAL::parameters;
    read_cell_size(args[np::cell_size | Not_given()], args[np::min_cell_size | Not_given()]);
    p_.max_cell_size_ = criteria_number(args[np::max_cell_size | p_.max_cell_size_]);
    p_.feature_scale_ = criteria_number(args[np::feature_scale | p_.feature_scale_]);
    p_.grading_rate_ = criteria_number(args[np::grading_rate | p_.grading_rate_]);
    p_.sizing_field_ = sizing_function(args[np::sizing_field | Not_given()]);
    p_.grading_ = read_bool(args[np::grading | p_.grading_]);
    p_.thin_label_floors_ = read_bool(args[np::thin_label_floors | p_.thin_label_floors_]);
    p_.alpha_short_ = criteria_number(args[np::alpha_short | p_.alpha_short_]);
    p_.alpha_long_ = criteria_number(args[np::alpha_long | p_.alpha_long_]);
    read_warp_guard_angle(args[np::warp_guard_angle | Not_given()]);
    read_max_lattice_vertices(args[np::max_lattice_vertices | p_.max_lattice_vertices_]);
    read_max_tetrahedra(args[np::max_tetrahedra | Not_given()]);
    validate();
  }

  const Cleaving_parameters& parameters() const { return p_; }

 protected:
  /// From values read elsewhere (the Python keywords), validated.
  explicit Cleaving_criteria_3_impl(const Cleaving_parameters& p) : p_(p) { validate(); }

 private:
  template <class A, class B>
  void read_cell_size(const A& cell_size, const B& min_cell_size) {
    static_assert(
        !(is_given<A> && is_given<B>),
        "Cleaving_criteria_3: cell_size and min_cell_size are the same criterion: give one of them");
    if constexpr (is_given<A>) p_.cell_size_ = criteria_number(cell_size);
    if constexpr (is_given<B>) p_.cell_size_ = criteria_number(min_cell_size);
  }

  template <class T>
  static bool read_bool(const T& value) {
    static_assert(std::is_same<T, bool>::value,
                  "Cleaving_criteria_3: grading takes a bool (false: uniform lattice)");
    return value;
  }

  template <class T>
  void read_max_lattice_vertices(const T& n) {
    static_assert(std::is_integral<T>::value && !std::is_same<T, bool>::value,
                  "Cleaving_criteria_3: max_lattice_vertices takes an integer");
    if (n < T(1)) fail("max_lattice_vertices must be at least 1");
    p_.max_lattice_vertices_ = static_cast<std::size_t>(n);
  }

  template <class T>
  void read_warp_guard_angle(const T& angle) {
    if constexpr (is_given<T>) {
      p_.warp_guard_angle_ = criteria_number(angle);
      p_.warp_guard_angle_given_ = true;
    } else {
      (void)angle;
    }
  }

  template <class T>
  void read_max_tetrahedra(const T& n) {
    if constexpr (is_given<T>) {
      static_assert(std::is_integral<T>::value && !std::is_same<T, bool>::value,
                    "Cleaving_criteria_3: max_tetrahedra takes an integer (0: no budget)");
      if constexpr (std::is_signed<T>::value)
        if (n < T(0)) fail("max_tetrahedra must be >= 0 (0: no budget)");
      p_.max_tetrahedra_ = static_cast<std::size_t>(n);
      p_.max_tetrahedra_given_ = true;
    } else {
      (void)n;
    }
  }

  [[noreturn]] static void fail(const std::string& what) {
    throw std::invalid_argument("Cleaving_criteria_3: " + what);
  }

  void validate() const {
    auto finite_nonnegative = [](double x) { return std::isfinite(x) && x >= 0; };
    if (!finite_nonnegative(p_.cell_size_))
      fail("cell_size (min_cell_size) must be a positive finite number (0: the domain's sampling step)");
    if (!finite_nonnegative(p_.max_cell_size_))
      fail("max_cell_size must be a finite number >= 0 (0: no cap)");
    if (p_.max_cell_size_ > 0 && p_.cell_size_ > 0 && p_.max_cell_size_ < p_.cell_size_)
      fail("max_cell_size must not be smaller than cell_size (min_cell_size)");
    if (!(p_.feature_scale_ > 0) || !std::isfinite(p_.feature_scale_))
      fail("feature_scale must be a positive finite number");
    if (!(p_.grading_rate_ > 0) || !std::isfinite(p_.grading_rate_))
      fail("grading_rate must be a positive finite number");
    // alpha >= 0.5 would let the violation regions of both ends of an edge
    // overlap: every cut would violate some vertex.
    if (!(p_.alpha_short_ >= 0 && p_.alpha_short_ < 0.5)) fail("alpha_short must be in [0, 0.5)");
    if (!(p_.alpha_long_ >= 0 && p_.alpha_long_ < 0.5)) fail("alpha_long must be in [0, 0.5)");
    if (!(p_.warp_guard_angle_ >= 0 && p_.warp_guard_angle_ < 30))
      fail("warp_guard_angle must be in [0, 30) degrees");
  }

 protected:
  Cleaving_parameters p_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3

/// Meshing criteria for `make_cleaved_mesh_3`, from keyword named parameters
/// (all optional; see doc/user_manual.md):
///
/// - `cell_size` (shared with Mesh_3) or its alias `min_cell_size`: the
///   finest lattice cell, in the domain's physical units (0 or absent: the
///   domain's sampling step);
/// - `max_cell_size` (0: no cap), `feature_scale`, `grading_rate`,
///   `sizing_field` (shared with Mesh_3; here a callable
///   `double(double x, double y, double z)` giving the largest cell size at a
///   point), `grading` (false: uniform lattice);
/// - `alpha_short`, `alpha_long` (violation thresholds, section 3.4 of the
///   paper), `warp_guard_angle` (degrees), `max_lattice_vertices`;
/// - `max_tetrahedra`: the budget of an adaptive mesh; the finest cell grows
///   until the predicted mesh fits (0: none; default: default_max_tetrahedra
///   when cell_size is not given either); `thin_label_floors` (bool,
///   default true): under the budget, thin labels keep finer interface
///   cells (doc/grading.md).
///
/// Throws std::invalid_argument with a one-line message naming the first
/// unusable value. A keyword of the wrong type does not compile.
template <class K>
class Cleaving_criteria_3 : public Lattice_cleaving_3::internal::Cleaving_criteria_3_impl {
  using Base = Lattice_cleaving_3::internal::Cleaving_criteria_3_impl;

 public:
  using FT = typename K::FT;

  /// The defaults of every criterion (cell size: the domain's sampling step).
  Cleaving_criteria_3() : Base(boost::parameter::compose()) {}

  /// From keyword arguments, in any order: `Cleaving_criteria_3<K>
  /// c(CGAL::parameters::cell_size = h, CGAL::parameters::grading = false)`.
  /// Mesh_criteria_3 takes them through BOOST_PARAMETER_CONSTRUCTOR, which
  /// ignores keywords it does not know; here a Mesh_3 keyword such as
  /// facet_size would silently do nothing, so unknown keywords do not compile.
  template <
      class... NamedParameters,
      class = std::enable_if_t<(boost::parameter::aux::is_tagged_argument<NamedParameters>::value && ...)>>
  explicit Cleaving_criteria_3(const NamedParameters&... np) : Base(boost::parameter::compose(np...)) {
    static_assert(
        (Lattice_cleaving_3::internal::is_criteria_keyword<NamedParameters>() && ...),
        "Cleaving_criteria_3: unknown keyword; the criteria are cell_size (min_cell_size), "
        "max_cell_size, feature_scale, grading_rate, sizing_field, grading, alpha_short, alpha_long, "
        "warp_guard_angle, max_lattice_vertices, max_tetrahedra, thin_label_floors (threads, progress, "
        "statistics and "
        "memory_limit "
        "go to make_cleaved_mesh_3)");
  }

  /// From the values of Cleaving_parameters (for bindings that read keywords
  /// at run time); throws std::invalid_argument as the keyword form does.
  static Cleaving_criteria_3 from_parameters(const Lattice_cleaving_3::Cleaving_parameters& p) {
    return Cleaving_criteria_3(p, 0);
  }

  /// The finest lattice cell (0: the domain's sampling step). Same as min_cell_size().
  double cell_size() const { return p_.cell_size_; }
  double min_cell_size() const { return p_.cell_size_; }
  /// The coarsest octree cell (0: no cap).
  double max_cell_size() const { return p_.max_cell_size_; }
  double feature_scale() const { return p_.feature_scale_; }
  double grading_rate() const { return p_.grading_rate_; }
  bool thin_label_floors() const { return p_.thin_label_floors_; }
  /// The user's sizing field (empty if none was given).
  const Lattice_cleaving_3::Sizing_function& sizing_field() const { return p_.sizing_field_; }
  bool grading() const { return p_.grading_; }
  double alpha_short() const { return p_.alpha_short_; }
  double alpha_long() const { return p_.alpha_long_; }
  /// The warp guard in effect (degrees; see warp_guard_angle_ above).
  double warp_guard_angle() const {
    return p_.warp_guard_angle_given_ || !p_.grading_ ? p_.warp_guard_angle_
                                                      : Lattice_cleaving_3::adaptive_warp_guard_angle;
  }
  std::size_t max_lattice_vertices() const { return p_.max_lattice_vertices_; }

 private:
  Cleaving_criteria_3(const Lattice_cleaving_3::Cleaving_parameters& p, int) : Base(p) {}

 public:
  /// The tetrahedron budget in effect (0: none; see max_tetrahedra).
  std::size_t max_tetrahedra() const { return Lattice_cleaving_3::tetrahedron_budget(p_); }
};

}  // namespace CGAL

#endif  // CGAL_CLEAVING_CRITERIA_3_H
