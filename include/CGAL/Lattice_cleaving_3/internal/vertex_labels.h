// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Labels of the background mesh's vertices: domain.material_at(position),
// on all hardware threads. The result does not depend on the number of
// threads. This is the only stage that asks the domain about every
// background vertex (2 bytes each).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_VERTEX_LABELS_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_VERTEX_LABELS_H

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/geometry.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

template <class Domain, class Background_mesh>
void label_vertices(const Domain& domain, const Background_mesh& lattice, std::vector<Label>& labels,
                    const Progress_callback& progress, unsigned requested_threads) {
  using Point_3 = typename Domain::Point_3;
  const std::uint64_t n = lattice.number_of_vertices();
  labels.resize(std::size_t(n));
  const unsigned threads = requested_threads > 0
                               ? requested_threads
                               : std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  const std::uint64_t chunk = 1 << 16;
  std::atomic<std::uint64_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](bool report) {
    try {
      for (;;) {
        const std::uint64_t begin = next.fetch_add(chunk);
        if (begin >= n) return;
        const std::uint64_t end = std::min(n, begin + chunk);
        for (std::uint64_t v = begin; v < end; ++v) {
          const Vec3 p = lattice.position(v);
          labels[std::size_t(v)] = Label(domain.material_at(Point_3(p[0], p[1], p[2])));
        }
        if (report && progress) progress("labelling lattice vertices", double(end) / double(n));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_VERTEX_LABELS_H
