// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The tetrahedron stream of the output: every background tetrahedron once,
// in id order. A tetrahedron outside the band is output as it is (its
// vertices may have warped), with its box triangle if it has a face on the
// box; a band tetrahedron is replaced by its generalized stencil, whose
// faces go to the face pairing.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_STREAM_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_STREAM_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/face_pairing.h>
#include <CGAL/Lattice_cleaving_3/internal/generalized_stencil.h>
#include <CGAL/Lattice_cleaving_3/internal/point_assembly.h>

#include <array>
#include <functional>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

template <class K, class Background_mesh, class Material_of>
void stream_tetrahedra(const Background_mesh& lattice, const std::vector<Label>& labels, Band_complex& band,
                       Generalized_stencil& stencil, const Material_of& material_of,
                       Point_assembly<K, Background_mesh>& points, Face_pairing<K>& faces,
                       Cleaved_mesh_3<K>& mesh, Cleaving_statistics& stats,
                       const std::function<void(double)>& progress) {
  using Index = typename Cleaved_mesh_3<K>::Index;
  std::vector<Stencil_tet> cone;
  std::size_t next_band = 0;
  auto band_tet = [&](std::uint32_t bt) {
    cone.clear();
    if (!stencil.stencil(bt, cone)) ++stats.unresolved_tetrahedra;
    const Band_tet& B = band.tets[bt];
    for (std::uint32_t c = 0; c < cone.size(); ++c) {
      const Stencil_tet& st = cone[c];
      std::array<Index, 4> ids;
      for (int i = 0; i < 4; ++i) ids[std::size_t(i)] = points.index_of(st.p[std::size_t(i)]);
      const Index tet = Index(mesh.tetrahedra.size());
      mesh.tetrahedra.push_back(ids);
      mesh.materials.push_back(material_of(band.vertices[st.material_vertex].label));
      for (std::uint8_t fo = 0; fo < 4; ++fo) {
        if (st.on_lattice_face & (1u << fo)) {
          const int l = st.lattice_face[fo];
          faces.add_on_background_face(tet, fo, material_of(band.vertices[B.v[(l + 1) % 4]].label));
        } else {
          faces.add_inside(tet, fo);
        }
      }
    }
    faces.pair_inside();
  };
  lattice.for_each_tetrahedron(
      [&](Tet_id t, const std::array<Vertex_id, 4>& lv) {
        if (next_band < band.tets.size() && band.tets[next_band].id == t) {
          band_tet(std::uint32_t(next_band++));
          return;
        }
        const Index tet = Index(mesh.tetrahedra.size());
        mesh.tetrahedra.push_back({Index(lv[0]), Index(lv[1]), Index(lv[2]), Index(lv[3])});
        const auto m = material_of(labels[std::size_t(lv[0])]);
        mesh.materials.push_back(m);
        const int box_face = lattice.box_face(t, lv);
        if (box_face != no_box_face) faces.emit_box(tet, box_face, m);
      },
      [&](double f) {
        if (progress) progress(f);
      });
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_STREAM_H
