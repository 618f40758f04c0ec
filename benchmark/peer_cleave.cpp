// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// peer_cleave: our mesher in the peer suite (issue #6). Meshes a label image
// with CGAL::make_cleaved_mesh_3 (default criteria: graded) at a given cell
// size, single-threaded, and writes the mesh as medit.
//
//   peer_cleave --input IMAGE.nrrd --cell-size H --out MESH.mesh --result FILE [--uniform] [--threads N]

#include "peer_common.h"

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/make_cleaved_mesh_3.h>

int main(int argc, char** argv) {
  using namespace lc3_bench;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  namespace LC = CGAL::Lattice_cleaving_3;
  const Args a(argc, argv);
  try {
    const LC::Label_image image = LC::read_label_image(a.need("input"));
    const CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
    const CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = a.real("cell-size", 0),
                                                CGAL::parameters::grading = !a.has("uniform"));
    LC::Cleaving_statistics stats;
    const double t0 = now_seconds();
    const CGAL::Cleaved_mesh_3<K> mesh = CGAL::make_cleaved_mesh_3(
        domain, criteria, CGAL::parameters::threads = unsigned(a.real("threads", 1)),
        CGAL::parameters::statistics = &stats);
    const double seconds = now_seconds() - t0;
    const std::size_t rss = peak_rss_bytes();
    std::ofstream out(a.need("out"));
    if (!CGAL::IO::write_MEDIT(out, mesh) || !out) throw std::runtime_error("cannot write " + a.need("out"));
    append_result(a.need("result"), {{"mesher", "cleaving"},
                                     {"settings", std::string(a.has("uniform") ? "uniform" : "graded") +
                                                      " cell " + num(a.real("cell-size", 0)) + ", threads(" +
                                                      num(a.real("threads", 1)) + ")"},
                                     {"seconds", num(seconds)},
                                     {"peak_rss_bytes", std::to_string(rss)},
                                     {"octree_levels", std::to_string(stats.octree_levels)},
                                     {"tets", std::to_string(mesh.tetrahedra.size())}});
  } catch (const std::exception& e) {
    std::cerr << "peer_cleave: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
