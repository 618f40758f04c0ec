// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::make_cleaved_mesh_3(domain, criteria): lattice cleaving (Bronson,
// Levine, Whitaker, IEEE TVCG 2014) on a BCC lattice.
//
// Stages (doc/algorithm.md explains each):
//   1. label every lattice vertex with the domain's material (argmax of the
//      indicator functions, ties to the smaller material index);
//   2. collect the band: the lattice tetrahedra with more than one label;
//   3. place cuts, triples and quadruples (oracle / linear systems);
//   4. snap and warp: vertex, edge and face phases;
//   5. generalized stencil and output of every stencil tetrahedron with
//      four distinct vertices; everything outside the band is output as
//      plain (possibly warped) lattice tetrahedra.

#ifndef CGAL_MAKE_CLEAVED_MESH_3_H
#define CGAL_MAKE_CLEAVED_MESH_3_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/generalized_stencil.h>
#include <CGAL/Lattice_cleaving_3/internal/graded_octree.h>
#include <CGAL/Lattice_cleaving_3/internal/interface_points.h>
#include <CGAL/Lattice_cleaving_3/internal/mesh_builder.h>
#include <CGAL/Lattice_cleaving_3/internal/snap_and_warp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <unistd.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline std::size_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : std::size_t(0);
}

/// Samples the domain at every lattice vertex, on all hardware threads.
/// The result does not depend on the number of threads.
template <class Domain>
void label_lattice(const Domain& domain, const BCC_lattice_3& lattice, std::vector<Label>& labels,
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

/// Meshes `domain` (a model of `CleavingDomain_3`) with lattice cleaving.
/// The mesh fills the domain's bounding box; every tetrahedron carries the
/// label of its material (`domain.material_label(m)`). Deterministic: the
/// same input gives the same mesh, whatever the number of threads.
///
/// Throws std::invalid_argument for unusable criteria or domains and
/// std::length_error when the lattice would not fit in memory.
template <class Domain, class K = typename Domain::Geom_traits>
Cleaved_mesh_3<K> make_cleaved_mesh_3(const Domain& domain, const Cleaving_criteria_3<K>& criteria,
                                      Lattice_cleaving_3::Cleaving_statistics* statistics = nullptr) {
  using namespace Lattice_cleaving_3::internal;
  namespace LC = Lattice_cleaving_3;
  const auto t_start = std::chrono::steady_clock::now();
  LC::Cleaving_statistics stats;
  const auto& params = criteria.parameters();
  const LC::Progress_callback& progress = criteria.progress();

  const int nm = domain.number_of_materials();
  if (nm < 1) throw std::invalid_argument("make_cleaved_mesh_3: the domain has no material");
  if (nm > 65535) throw std::invalid_argument("make_cleaved_mesh_3: more than 65535 materials");
  double h = criteria.cell_size();
  if (!(h > 0)) h = domain.sampling_step();
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument(
        "make_cleaved_mesh_3: no cell size: give CGAL::parameters::cell_size(h) (the domain has no natural "
        "sampling step)");
  const auto& box = domain.bbox();
  const Vec3 lo{CGAL::to_double(box.xmin()), CGAL::to_double(box.ymin()), CGAL::to_double(box.zmin())};
  const Vec3 hi{CGAL::to_double(box.xmax()), CGAL::to_double(box.ymax()), CGAL::to_double(box.zmax())};
  for (int a = 0; a < 3; ++a) {
    if (!(hi[std::size_t(a)] > lo[std::size_t(a)]) || !std::isfinite(lo[std::size_t(a)]) ||
        !std::isfinite(hi[std::size_t(a)]))
      throw std::invalid_argument("make_cleaved_mesh_3: the domain's bounding box is empty or not finite");
    const double cells = (hi[std::size_t(a)] - lo[std::size_t(a)]) / h;
    if (!(cells < 2e6)) {
      std::ostringstream s;
      s << "make_cleaved_mesh_3: cell size " << h << " is too small for the domain ("
        << (hi[std::size_t(a)] - lo[std::size_t(a)]) << " long on axis " << a << ")";
      throw std::length_error(s.str());
    }
  }
  // Size check before allocating anything. A uniform mesh of a lattice of V
  // vertices needs about 2 bytes (labels) + 6 tets x 20 bytes + 24 bytes per
  // vertex. A graded one keeps per fine vertex the label and a renumbering
  // entry (6 bytes) and per cell two bytes of octree maps; its output and
  // band follow the interfaces and cannot be known in advance.
  {
    double cells = 1;
    for (int a = 0; a < 3; ++a)
      cells *= std::ceil((hi[std::size_t(a)] - lo[std::size_t(a)]) / h * (1 - 1e-12)) + 1;
    const double vertices = 2.2 * cells;
    const double bytes = criteria.grading() ? vertices * 7 : vertices * (2 + 6 * 20 + 24);
    const double ram = double(physical_memory_bytes());
    if (vertices > double(criteria.max_lattice_vertices()) || (ram > 0 && bytes > 0.8 * ram)) {
      std::ostringstream s;
      s << "make_cleaved_mesh_3: cell size " << h << " is too small for memory: the lattice would have about "
        << std::llround(vertices / 1e6) << " million vertices and the mesh would need about "
        << std::llround(bytes / 1e9) << " GB";
      if (ram > 0) s << " (this machine has " << std::llround(ram / 1e9) << " GB)";
      s << "; use a larger cell size";
      throw std::length_error(s.str());
    }
  }

  BCC_lattice_3 lattice(lo, hi, h);
  stats.lattice_cells = lattice.cells();
  stats.lattice_spacing = lattice.spacing();
  stats.lattice_vertices = lattice.number_of_vertices();
  stats.lattice_tetrahedra = lattice.number_of_tetrahedra();

  auto t0 = std::chrono::steady_clock::now();
  std::vector<Label> labels;
  label_lattice(domain, lattice, labels, progress, criteria.threads());
  stats.seconds_labels = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (progress) progress("collecting cut lattice tetrahedra", 0);
  Band_complex band;
  build_band(lattice, labels, params.alpha_short_, params.alpha_long_, band);
  stats.cut_tetrahedra = band.tets.size();
  stats.seconds_band = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (progress) progress("placing interface points", 0);
  Interface_oracle<Domain> oracle(domain);
  Snap_and_warp<Domain> snapper(lattice, band, oracle, params, stats);
  snapper.compute_interface_points();
  stats.seconds_interfaces = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (progress) progress("snapping and warping", 0);
  snapper.vertex_phase();
  snapper.edge_phase();
  snapper.face_phase();
  stats.seconds_snap_warp = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  std::unique_ptr<Graded_octree> octree;
  if (criteria.grading()) {
    if (progress) progress("grading the lattice", 0);
    Grading_options go;
    go.max_cell_size = criteria.max_cell_size();
    go.rate = criteria.grading_rate();
    go.sizing = params.sizing_field_;
    octree = std::make_unique<Graded_octree>(lattice, band, go);
    stats.octree_levels = unsigned(octree->max_level());
    stats.fine_cells = octree->fine_cells();
  }
  stats.seconds_grading = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  Generalized_stencil stencil(band, stats);
  stats.band_bytes = band.memory_bytes();
  Cleaved_mesh_3<K> mesh;
  std::vector<typename Cleaved_mesh_3<K>::Material> material_of_index(static_cast<std::size_t>(nm));
  for (int m = 0; m < nm; ++m) material_of_index[std::size_t(m)] = domain.material_label(m);
  build_mesh<K>(
      lattice, labels, band, stencil, [&](Label l) { return material_of_index[l]; }, octree.get(), mesh,
      stats,
      [&](double f) {
        if (progress) progress("writing tetrahedra", f);
      });
  stats.seconds_stencil = seconds_since(t0);
  stats.seconds_total = seconds_since(t_start);
  if (progress) progress("done", 1);
  if (statistics) *statistics = stats;
  return mesh;
}

}  // namespace CGAL

#endif  // CGAL_MAKE_CLEAVED_MESH_3_H
