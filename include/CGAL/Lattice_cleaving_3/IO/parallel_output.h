// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// What the parallel writers and the checker share (doc/io_formats.md,
// section "Threads"): the `threads` named parameter (CGAL::parameters::threads
// = n, 0 = all hardware threads, as for make_cleaved_mesh_3), a text buffer
// with the writers' number formatting, and write_chunks_in_order(), which
// formats fixed chunks of elements on threads and writes them in chunk
// order, so that the file is byte for byte the one a serial loop writes.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_PARALLEL_OUTPUT_H
#define CGAL_LATTICE_CLEAVING_3_IO_PARALLEL_OUTPUT_H

#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/parameters.h>
#include <CGAL/number_utils.h>

#include <boost/parameter/aux_/is_tagged_argument.hpp>
#include <boost/parameter/compose.hpp>

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// True for a keyword argument `CGAL::parameters::threads = n`.
template <class Argument>
constexpr bool is_threads_parameter() {
  if constexpr (!boost::parameter::aux::is_tagged_argument<Argument>::value) {
    return false;
  } else {
    return std::is_same<typename Argument::key_type, CGAL::parameters::tag::threads_>::value;
  }
}

/// True if every argument is `CGAL::parameters::threads = n` (what the
/// writers and the checker accept after their positional arguments).
template <class... Arguments>
constexpr bool are_threads_parameters = (is_threads_parameter<Arguments>() && ...);

/// The value of the `threads` keyword (0, all hardware threads, when absent).
/// Throws std::invalid_argument if it is negative or above 1024.
template <class... NamedParameters>
unsigned threads_parameter(const NamedParameters&... np) {
  static_assert(are_threads_parameters<NamedParameters...>,
                "the writers and check_mesh take only the named parameter CGAL::parameters::threads = n");
  if constexpr (sizeof...(NamedParameters) == 0) {
    return 0;
  } else {
    const auto args = boost::parameter::compose(np...);
    const auto n = args[CGAL::parameters::threads | 0u];
    using T = std::decay_t<decltype(n)>;
    static_assert(std::is_integral<T>::value && !std::is_same<T, bool>::value,
                  "CGAL::parameters::threads takes an integer");
    bool negative = false;
    if constexpr (std::is_signed<T>::value) negative = n < 0;
    if (negative || static_cast<unsigned long long>(n) > 1024)
      throw std::invalid_argument("threads must be in [0, 1024] (0: all hardware threads)");
    return static_cast<unsigned>(n);
  }
}

/// Runs `f()` on `threads` threads (0: all hardware threads) and returns
/// its result; the parallel loops inside use at most that many.
template <class F>
decltype(auto) run_with_threads(unsigned threads, F&& f) {
  Thread_arena arena(threads);
  return arena.execute(std::forward<F>(f));
}

/// Text (and raw bytes) appended to a string, with the number formatting of
/// every text writer: std::to_chars (locale-independent), doubles with
/// max_digits10 (17) significant digits in the shortest of %e / %f style, so
/// that every double reads back to itself.
class Text_buffer {
 public:
  std::string& str() { return s_; }
  const std::string& str() const { return s_; }
  std::size_t size() const { return s_.size(); }
  void clear() { s_.clear(); }
  void reserve(std::size_t n) { s_.reserve(n); }

  void text(const char* s) { s_ += s; }
  void text(const std::string& s) { s_ += s; }
  void put(char c) { s_ += c; }
  template <class Int>
  void integer(Int v) {
    char buf[24];
    const auto res = std::to_chars(buf, buf + sizeof(buf), v);
    s_.append(buf, res.ptr);
  }
  void real(double v) {
    char buf[40];
    const auto res = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general,
                                   std::numeric_limits<double>::max_digits10);
    s_.append(buf, res.ptr);
  }
  /// The three coordinates of a point, separated by spaces (no newline).
  template <class Point>
  void point(const Point& p) {
    real(CGAL::to_double(p.x()));
    put(' ');
    real(CGAL::to_double(p.y()));
    put(' ');
    real(CGAL::to_double(p.z()));
  }
  /// Appends `n` bytes (to be filled by the caller, e.g. with put_raw())
  /// and returns where they start.
  char* extend(std::size_t n) {
    const std::size_t at = s_.size();
    s_.resize(at + n);
    return &s_[at];
  }

 private:
  std::string s_;
};

/// Writes `v` in the host's byte order at `p` (binary formats); returns the
/// position after it.
template <class T>
char* put_raw(char* p, T v) {
  static_assert(std::is_arithmetic<T>::value, "numbers only");
  std::memcpy(p, &v, sizeof(T));
  return p + sizeof(T);
}

/// Elements per chunk of the writers: a few hundred kB of text.
constexpr std::size_t output_grain = 8192;

/// Writes elements [0, n): `format(begin, end, Text_buffer& out)` appends the
/// bytes of elements [begin, end) to `out`; it is called on the fixed chunks
/// [c grain, (c + 1) grain) in parallel (on the threads of the enclosing
/// arena), and `emit(const std::string&)` receives the chunks' bytes in
/// chunk order, one chunk at a time, while later chunks are formatted. So the
/// bytes are those of format(0, n, out) for any number of threads, as long as
/// `format` writes what its elements alone determine. At most a few chunks
/// per thread are in memory at once. An exception from `format` or `emit`
/// stops the loop and reaches the caller.
template <class Format, class Emit>
void write_chunks_in_order(std::size_t n, std::size_t grain, Format&& format, Emit&& emit) {
  grain = std::max<std::size_t>(1, grain);
  const std::size_t chunks = number_of_chunks(n, grain);
  if (chunks == 0) return;
  if (chunks == 1) {
    Text_buffer out;
    format(std::size_t(0), n, out);
    emit(out.str());
    return;
  }
  const std::size_t tokens = std::size_t(std::max(1, tbb::this_task_arena::max_concurrency())) * 4;
  std::size_t next = 0;
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                          [&](tbb::flow_control& fc) -> std::size_t {
                                            if (next == chunks) {
                                              fc.stop();
                                              return 0;
                                            }
                                            return next++;
                                          }) &
          tbb::make_filter<std::size_t, Text_buffer>(tbb::filter_mode::parallel,
                                                     [&](std::size_t c) {
                                                       Text_buffer out;
                                                       out.reserve(64 * grain);  // about a line per element
                                                       const std::size_t b = c * grain;
                                                       format(b, std::min(n, b + grain), out);
                                                       return out;
                                                     }) &
          tbb::make_filter<Text_buffer, void>(tbb::filter_mode::serial_in_order,
                                              [&](const Text_buffer& out) { emit(out.str()); }));
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_PARALLEL_OUTPUT_H
