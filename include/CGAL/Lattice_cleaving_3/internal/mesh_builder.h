// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The output stage: the tetrahedron stream (every background tetrahedron
// in id order, plain or replaced by its generalized stencil), the pairing
// of stencil faces into interface and box triangles, and the points.
// Background vertex v is mesh vertex v; the interface points that survive
// are appended after them in order of first use.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_MESH_BUILDER_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_MESH_BUILDER_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/face_pairing.h>
#include <CGAL/Lattice_cleaving_3/internal/generalized_stencil.h>
#include <CGAL/Lattice_cleaving_3/internal/point_assembly.h>
#include <CGAL/Lattice_cleaving_3/internal/tetrahedron_stream.h>

#include <functional>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// The output stage over any background mesh: the tetrahedron stream
/// (plain tetrahedra and stencils, in background order), the pairing of
/// stencil faces into interface and box triangles, and the points.
template <class K, class Background_mesh, class Material_of>
void build_mesh(const Background_mesh& lattice, const std::vector<Label>& labels, Band_complex& band,
                const Material_of& material_of, Cleaved_mesh_3<K>& mesh, Cleaving_statistics& stats,
                const std::function<void(double)>& progress) {
  mesh.clear();
  // Reserve once: growing these arrays by doubling costs copies and, on
  // virtual machines, many page faults.
  mesh.tetrahedra.reserve(
      std::size_t(lattice.number_of_tetrahedra() - stats.cut_tetrahedra + 12 * stats.cut_tetrahedra));
  mesh.materials.reserve(mesh.tetrahedra.capacity());
  Point_assembly<K, Background_mesh> points(lattice, band);
  Face_pairing<K> faces(mesh);
  faces.reserve(std::size_t(8 * stats.cut_tetrahedra));
  stream_tetrahedra(lattice, labels, band, material_of, points, faces, mesh, stats, progress);
  const Vec3 lo = lattice.lo(), hi = lattice.hi();
  faces.pair_background_faces([&](const std::array<typename Cleaved_mesh_3<K>::Index, 3>& f) {
    for (int a = 0; a < 3; ++a)
      for (double c : {lo[std::size_t(a)], hi[std::size_t(a)]})
        if (points.position(f[0])[std::size_t(a)] == c && points.position(f[1])[std::size_t(a)] == c &&
            points.position(f[2])[std::size_t(a)] == c)
          return true;
    return false;
  });
  points.assemble(mesh);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_MESH_BUILDER_H
