// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The vertex -> tetrahedra incidence of a tetrahedron array, in CSR form,
// each vertex's tetrahedra in increasing order: one construction for the
// octree background mesh (Octree_lattice_3) and the quality pass
// (quality_smoothing.h).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_INCIDENCE_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_INCIDENCE_H

#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// start[v] .. start[v + 1] index the tetrahedra of vertex v in `incident`,
/// in increasing order. Two builds of the same lists, so the choice between
/// them changes no result:
///  - with many threads, counted and filled in parallel with atomic cursors,
///    each vertex's list then sorted;
///  - with few, the serial loop: the atomic version costs 4x its time on one
///    thread (76 against 19 ms on 1.4M tetrahedra: every increment a locked
///    instruction and a cache miss), so it only wins from about 4 threads
///    on; 8 leaves a margin (not measured: the development machine has 2
///    cores).
template <class Offset, class Tet>
void tetrahedron_incidence(std::size_t nv, const std::vector<Tet>& tets, std::vector<Offset>& start,
                           std::vector<std::uint32_t>& incident) {
  const std::size_t nt = tets.size();
  start.assign(nv + 1, 0);
  if (tbb::this_task_arena::max_concurrency() < 8) {
    for (const auto& t : tets)
      for (auto v : t) ++start[std::size_t(v) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    incident.resize(std::size_t(start[nv]));
    std::vector<Offset> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (auto v : tets[t]) incident[std::size_t(fill[std::size_t(v)]++)] = std::uint32_t(t);
    return;
  }
  constexpr std::size_t vertex_grain = 1 << 16, tet_grain = 1 << 14;
  std::unique_ptr<std::atomic<Offset>[]> cursor(new std::atomic<Offset>[nv + 1]);
  parallel_chunks(nv + 1, vertex_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) cursor[v].store(0, std::memory_order_relaxed);
  });
  parallel_chunks(nt, tet_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t)
      for (auto v : tets[t]) cursor[std::size_t(v) + 1].fetch_add(1, std::memory_order_relaxed);
  });
  // The prefix sum stays serial: one addition per vertex.
  for (std::size_t v = 0; v < nv; ++v)
    start[v + 1] = start[v] + cursor[v + 1].load(std::memory_order_relaxed);
  parallel_chunks(nv, vertex_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) cursor[v].store(start[v], std::memory_order_relaxed);
  });
  incident.resize(std::size_t(start[nv]));
  parallel_chunks(nt, tet_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t)
      for (auto v : tets[t])
        incident[std::size_t(cursor[std::size_t(v)].fetch_add(1, std::memory_order_relaxed))] =
            std::uint32_t(t);
  });
  parallel_chunks(nv, vertex_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) {
      const auto first = incident.begin() + std::ptrdiff_t(start[v]),
                 last = incident.begin() + std::ptrdiff_t(start[v + 1]);
      if (!std::is_sorted(first, last)) std::sort(first, last);  // sorted unless chunks ran out of order
    }
  });
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_INCIDENCE_H
