// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The execution options of make_cleaved_mesh_3(domain, criteria, ...): how the
// mesh is computed (threads, progress reports, statistics, memory cap), never
// which mesh. Given as keyword named parameters:
//
//   CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = 1,
//                             CGAL::parameters::statistics = &stats);

#ifndef CGAL_LATTICE_CLEAVING_3_EXECUTION_OPTIONS_H
#define CGAL_LATTICE_CLEAVING_3_EXECUTION_OPTIONS_H

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/parameters.h>

#include <boost/parameter/aux_/is_tagged_argument.hpp>
#include <boost/parameter/compose.hpp>

#include <cstddef>
#include <stdexcept>
#include <type_traits>

namespace CGAL {
namespace Lattice_cleaving_3 {

struct Execution_options {
  /// Threads of every stage (doc/parallel.md); 0: all hardware threads.
  /// The mesh never depends on it: the bytes are the same for any number.
  unsigned threads = 0;
  /// Called with (stage name, fraction done in [0,1]); may be empty.
  Progress_callback progress;
  /// Filled at the end of a successful run when not null.
  Cleaving_statistics* statistics = nullptr;
  /// Bytes the mesher may plan to use (checked against its estimate before
  /// allocating the lattice); 0: 80% of the physical memory.
  std::size_t memory_limit = 0;
};

namespace internal {

template <class Key, class... Keys>
constexpr bool is_one_of = (std::is_same<Key, Keys>::value || ...);

template <class Argument>
constexpr bool is_execution_option() {
  namespace tag = CGAL::parameters::tag;
  if constexpr (!boost::parameter::aux::is_tagged_argument<Argument>::value) {
    return false;
  } else {
    using Key = typename Argument::key_type;
    return is_one_of<Key, tag::threads_, tag::progress_, tag::statistics_, tag::memory_limit_,
                     tag::improve_quality_>;
  }
}

template <class T>
std::size_t nonnegative_integer(const T& n, const char* what) {
  static_assert(std::is_integral<T>::value && !std::is_same<T, bool>::value,
                "make_cleaved_mesh_3: threads and memory_limit take integers");
  if (n < T(0)) throw std::invalid_argument(std::string("make_cleaved_mesh_3: ") + what + " must be >= 0");
  return static_cast<std::size_t>(n);
}

}  // namespace internal

/// Reads the execution options from keyword arguments; a keyword that is not
/// an execution option (a criterion, a typo, a positional argument) does not
/// compile.
template <class... NamedParameters>
Execution_options execution_options(const NamedParameters&... np) {
  static_assert((internal::is_execution_option<NamedParameters>() && ...),
                "make_cleaved_mesh_3(domain, criteria, ...): after the criteria only the named parameters "
                "threads, progress, statistics, memory_limit and improve_quality are accepted "
                "(CGAL::parameters::threads = n); "
                "criteria belong in Cleaving_criteria_3");
  namespace kw = CGAL::parameters;
  const auto args = boost::parameter::compose(np...);
  Execution_options o;
  const std::size_t threads = internal::nonnegative_integer(args[kw::threads | 0u], "threads");
  if (threads > 1024) throw std::invalid_argument("make_cleaved_mesh_3: threads must be at most 1024");
  o.threads = unsigned(threads);
  o.memory_limit = internal::nonnegative_integer(args[kw::memory_limit | std::size_t(0)], "memory_limit");
  o.progress = Progress_callback(args[kw::progress | Progress_callback()]);
  o.statistics = args[kw::statistics | static_cast<Cleaving_statistics*>(nullptr)];
  return o;
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_EXECUTION_OPTIONS_H
