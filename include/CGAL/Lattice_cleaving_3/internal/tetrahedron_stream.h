// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The tetrahedron stream of the output: every background tetrahedron once,
// in id order. A tetrahedron outside the band is output as it is (its
// vertices may have warped), with its box triangle if it has a face on the
// box; a band tetrahedron is replaced by its generalized stencil, whose
// faces go to the face pairing. The stencils are computed ahead, a block
// of band tetrahedra at a time in parallel (Stencil_block); the stream
// itself, which numbers the interface points in order of first use, is
// serial.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_STREAM_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_STREAM_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/face_pairing.h>
#include <CGAL/Lattice_cleaving_3/internal/generalized_stencil.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/internal/point_assembly.h>

#include <array>
#include <functional>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// The stencils of band tetrahedra [first, first + count), computed in
/// parallel, in chunks with their own stencil state; Steiner points are
/// then appended to the band in tetrahedron order, with the ids a serial
/// run gives them.
struct Stencil_block {
  std::size_t first = 0, count = 0;
  std::vector<std::uint32_t> start;  // cone of band tet first + i: tets[start[i] .. start[i + 1])
  std::vector<Stencil_tet> tets;
  std::vector<std::uint8_t> resolved;

  void compute(Band_complex& band, std::size_t first_tet, std::size_t n, Cleaving_statistics& stats) {
    first = first_tet;
    count = n;
    constexpr std::size_t grain = 256;
    struct Chunk {
      std::vector<std::uint32_t> sizes;
      std::vector<Stencil_tet> tets;
      std::vector<std::uint8_t> resolved;
      std::vector<Band_point> steiner;
      Cleaving_statistics stats;
    };
    std::vector<Chunk> chunks(number_of_chunks(n, grain));
    const std::int32_t provisional = std::int32_t(band.points.size());
    parallel_chunks(n, grain, [&](std::size_t b, std::size_t e) {
      Chunk& c = chunks[b / grain];
      Generalized_stencil stencil(band, c.stats);
      stencil.collect_steiner_points(&c.steiner);
      for (std::size_t i = b; i < e; ++i) {
        const std::size_t before = c.tets.size();
        c.resolved.push_back(stencil.stencil(std::uint32_t(first + i), c.tets));
        c.sizes.push_back(std::uint32_t(c.tets.size() - before));
      }
    });
    start.assign(1, 0);
    tets.clear();
    resolved.clear();
    for (Chunk& c : chunks) {
      const std::int32_t final_id = std::int32_t(band.points.size());
      for (Stencil_tet st : c.tets) {
        for (std::int32_t& q : st.p)
          if (q >= provisional) q = final_id + (q - provisional);
        tets.push_back(st);
      }
      for (std::uint32_t size : c.sizes) start.push_back(start.back() + size);
      resolved.insert(resolved.end(), c.resolved.begin(), c.resolved.end());
      band.points.insert(band.points.end(), c.steiner.begin(), c.steiner.end());
      stats.face_fallbacks += c.stats.face_fallbacks;
      stats.quad_fallbacks += c.stats.quad_fallbacks;
      stats.steiner_points += c.stats.steiner_points;
    }
  }
};

template <class K, class Background_mesh, class Material_of>
void stream_tetrahedra(const Background_mesh& lattice, const std::vector<Label>& labels, Band_complex& band,
                       const Material_of& material_of, Point_assembly<K, Background_mesh>& points,
                       Face_pairing<K>& faces, Cleaved_mesh_3<K>& mesh, Cleaving_statistics& stats,
                       const std::function<void(double)>& progress) {
  using Index = typename Cleaved_mesh_3<K>::Index;
  constexpr std::size_t block_size = std::size_t(1) << 15;  // band tets per parallel block (bounded memory)
  Stencil_block block;
  std::size_t next_band = 0;
  auto band_tet = [&](std::uint32_t bt) {
    if (bt >= block.first + block.count)
      block.compute(band, bt, std::min(block_size, band.tets.size() - bt), stats);
    const std::size_t i = bt - block.first;
    if (!block.resolved[i]) ++stats.unresolved_tetrahedra;
    const Band_tet& B = band.tets[bt];
    for (std::uint32_t c = block.start[i]; c < block.start[i + 1]; ++c) {
      const Stencil_tet& st = block.tets[c];
      std::array<Index, 4> ids;
      for (int v = 0; v < 4; ++v) ids[std::size_t(v)] = points.index_of(st.p[std::size_t(v)]);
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
