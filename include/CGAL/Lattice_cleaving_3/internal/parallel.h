// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The two parallel loops every stage is written with (doc/parallel.md), on
// TBB. Determinism comes from the loops, not from the stages' care: the
// chunks of [0, n) depend only on n and the grain, never on the number of
// threads, so a loop whose chunks write disjoint outputs (parallel_chunks)
// or whose chunks' outputs are concatenated in chunk order
// (parallel_gather) gives the same bytes on 1 thread and on 64.
//
// The number of threads is that of the enclosing Thread_arena (the whole
// make_cleaved_mesh_3 call runs in one); outside any, TBB's default.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_PARALLEL_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_PARALLEL_H

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Runs a callable on `threads` threads (0: all hardware threads).
class Thread_arena {
 public:
  explicit Thread_arena(unsigned threads)
      : threads_(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())),
        arena_(int(threads_)) {}
  unsigned threads() const { return threads_; }
  template <class F>
  decltype(auto) execute(F&& f) {
    return arena_.execute(std::forward<F>(f));
  }

 private:
  unsigned threads_;
  tbb::task_arena arena_;
};

/// An allocator whose value-less construct() leaves trivial types
/// uninitialised: a std::vector of it resizes without the serial zero fill
/// (and first touch of its pages in the calling thread), for arrays that a
/// parallel loop writes in full.
template <class T>
struct Default_init_allocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = Default_init_allocator<U>;
  };
  Default_init_allocator() = default;
  template <class U>
  Default_init_allocator(const Default_init_allocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// A per-voxel array that a parallel loop fills: no serial zero fill, and
/// its pages are first touched by the threads that write them.
template <class T>
using Default_init_vector = std::vector<T, Default_init_allocator<T>>;

/// Number of chunks of [0, n) of `grain` items (the last may be shorter).
inline std::size_t number_of_chunks(std::size_t n, std::size_t grain) {
  grain = std::max<std::size_t>(1, grain);
  return (n + grain - 1) / grain;
}

/// f(begin, end) on every chunk [c grain, min(n, (c + 1) grain)) of [0, n),
/// in parallel, in no particular order.
template <class F>
void parallel_chunks(std::size_t n, std::size_t grain, F&& f) {
  grain = std::max<std::size_t>(1, grain);
  const std::size_t chunks = number_of_chunks(n, grain);
  if (chunks <= 1) {
    if (n > 0) f(std::size_t(0), n);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, chunks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) f(c * grain, std::min(n, (c + 1) * grain));
      },
      tbb::simple_partitioner());
}

/// f(begin, end, out) appends the results of a chunk to `out`; the chunks'
/// results, concatenated in chunk order (the order a serial loop gives).
/// Large results are concatenated in parallel, each chunk's results moved
/// to their offset (a prefix sum of the chunks' sizes): the same vector.
template <class T, class F>
std::vector<T> parallel_gather(std::size_t n, std::size_t grain, F&& f) {
  std::vector<std::vector<T>> parts(number_of_chunks(n, grain));
  parallel_chunks(n, grain,
                  [&](std::size_t b, std::size_t e) { f(b, e, parts[b / std::max<std::size_t>(1, grain)]); });
  std::vector<std::size_t> offset(parts.size() + 1, 0);
  for (std::size_t c = 0; c < parts.size(); ++c) offset[c + 1] = offset[c] + parts[c].size();
  const std::size_t total = offset.back();
  std::vector<T> out;
  if constexpr (std::is_default_constructible<T>::value && std::is_move_assignable<T>::value) {
    if (parts.size() > 1 && total >= (std::size_t(1) << 15)) {
      out.resize(total);
      parallel_chunks(parts.size(), 1, [&](std::size_t c, std::size_t) {
        std::move(parts[c].begin(), parts[c].end(), out.begin() + std::ptrdiff_t(offset[c]));
        std::vector<T>().swap(parts[c]);
      });
      return out;
    }
  }
  out.reserve(total);
  for (auto& p : parts) {
    out.insert(out.end(), std::make_move_iterator(p.begin()), std::make_move_iterator(p.end()));
    std::vector<T>().swap(p);
  }
  return out;
}

/// The rows (j, k) of an ny x nz grid of rows in the order of a raster sweep
/// (forward: k, then j increasing; backward: both decreasing), for sweeps
/// where each voxel reads the 13 neighbours before it: the voxel before it
/// in its row, the row before it in its plane and rows j - 1 .. j + 1 of the
/// plane before. Row (j, k) then depends only on rows of smaller 2 k + j
/// (sweep order), so the rows of one wavefront 2 k + j run in parallel and
/// the result is that of the serial sweep, bit for bit. f(j, k) sweeps one
/// row in its own direction.
template <class F>
void for_each_row_by_wavefront(std::ptrdiff_t ny, std::ptrdiff_t nz, bool forward, F&& f) {
  for (std::ptrdiff_t front = 0; front < 2 * (nz - 1) + ny; ++front) {
    // Rows (jj, kk) in sweep coordinates with 2 kk + jj = front.
    const std::ptrdiff_t k_first = std::max<std::ptrdiff_t>(0, (front - ny + 2) / 2),
                         k_last = std::min<std::ptrdiff_t>(nz - 1, front / 2);
    if (k_last < k_first) continue;
    parallel_chunks(std::size_t(k_last - k_first + 1), 4, [&](std::size_t b, std::size_t e) {
      for (std::size_t x = b; x < e; ++x) {
        const std::ptrdiff_t kk = k_first + std::ptrdiff_t(x), jj = front - 2 * kk;
        f(forward ? jj : ny - 1 - jj, forward ? kk : nz - 1 - kk);
      }
    });
  }
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_PARALLEL_H
