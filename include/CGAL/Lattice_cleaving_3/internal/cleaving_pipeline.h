// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Lattice cleaving of one background mesh (any model of BackgroundMesh_3):
// labels of its vertices -> band -> interface points -> snap and warp ->
// generalized stencil -> output. doc/algorithm.md explains each stage.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_CLEAVING_PIPELINE_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_CLEAVING_PIPELINE_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/generalized_stencil.h>
#include <CGAL/Lattice_cleaving_3/internal/interface_points.h>
#include <CGAL/Lattice_cleaving_3/internal/mesh_builder.h>
#include <CGAL/Lattice_cleaving_3/internal/snap_and_warp.h>
#include <CGAL/Lattice_cleaving_3/internal/vertex_labels.h>

#include <chrono>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class K, class Domain, class Background_mesh>
Cleaved_mesh_3<K> cleave_background_mesh(const Domain& domain, Background_mesh& lattice,
                                         const Cleaving_parameters& params, const Progress_callback& progress,
                                         Cleaving_statistics& stats) {
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Label> labels;
  label_vertices(domain, lattice, labels, progress);
  stats.seconds_labels = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (progress) progress("collecting cut lattice tetrahedra", 0);
  Band_complex band;
  build_band(lattice, labels, Violation_alphas(params.alpha_short_, params.alpha_long_), band);
  stats.cut_tetrahedra = band.tets.size();
  stats.seconds_band = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (progress) progress("placing interface points", 0);
  Interface_oracle<Domain> oracle(domain);
  Snap_and_warp<Domain, Background_mesh> snapper(lattice, band, oracle, params, stats);
  snapper.compute_interface_points();
  stats.seconds_interfaces = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (progress) progress("snapping and warping", 0);
  snapper.vertex_phase();
  snapper.edge_phase();
  snapper.face_phase();
  stats.seconds_snap_warp = seconds_since(t0);
  // What only snap-and-warp reads goes before the output stage, the peak.
  stats.band_bytes = band.memory_bytes();
  band.release_vertex_adjacency();
  lattice.release_incidence();

  t0 = std::chrono::steady_clock::now();
  Cleaved_mesh_3<K> mesh;
  const int nm = domain.number_of_materials();
  std::vector<typename Cleaved_mesh_3<K>::Material> material_of_index(static_cast<std::size_t>(nm));
  for (int m = 0; m < nm; ++m) material_of_index[std::size_t(m)] = domain.material_label(m);
  build_mesh<K>(
      lattice, labels, band, [&](Label l) { return material_of_index[l]; }, mesh, stats,
      [&](double f) {
        if (progress) progress("writing tetrahedra", f);
      });
  stats.seconds_stencil = seconds_since(t0);
  return mesh;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_CLEAVING_PIPELINE_H
