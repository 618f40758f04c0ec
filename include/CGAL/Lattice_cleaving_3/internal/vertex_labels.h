// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Labels of the background mesh's vertices: domain.material_at(position),
// in parallel (the domain must answer concurrent queries). The result does
// not depend on the number of threads. This is the only stage that asks the domain about every
// background vertex (2 bytes each).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_VERTEX_LABELS_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_VERTEX_LABELS_H

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/geometry.h>

#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <atomic>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Whether this thread reports progress: the one that called the mesher
/// (slot 0 of its arena), so that callbacks never run concurrently.
inline bool reports_progress() { return tbb::this_task_arena::current_thread_index() == 0; }

template <class Domain, class Background_mesh>
void label_vertices(const Domain& domain, const Background_mesh& lattice, std::vector<Label>& labels,
                    const Progress_callback& progress) {
  using Point_3 = typename Domain::Point_3;
  const std::uint64_t n = lattice.number_of_vertices();
  labels.resize(std::size_t(n));
  std::atomic<std::uint64_t> done{0};
  parallel_chunks(std::size_t(n), std::size_t(1) << 14, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      const Vec3 p = lattice.position(Vertex_id(v));
      labels[v] = Label(domain.material_at(Point_3(p[0], p[1], p[2])));
    }
    const std::uint64_t d = done.fetch_add(end - begin) + (end - begin);
    if (progress && reports_progress()) progress("labelling lattice vertices", double(d) / double(n));
  });
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_VERTEX_LABELS_H
