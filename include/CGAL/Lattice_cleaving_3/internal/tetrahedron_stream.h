// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The tetrahedron stream of the output: every background tetrahedron once,
// in id order. A tetrahedron outside the band is output as it is (its
// vertices may have warped), with its box triangle if it has a face on the
// box; a band tetrahedron is replaced by its generalized stencil, whose
// faces go to the face pairing. The stencils are computed ahead, a block
// of band tetrahedra at a time in parallel (Stencil_block); the stream
// itself runs in parallel chunks too, with the bytes of a serial walk
// (Tetrahedron_stream).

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
  static constexpr std::size_t grain = 256;  // band tets per chunk

  void compute(Band_complex& band, std::size_t first_tet, std::size_t n, Cleaving_statistics& stats) {
    first = first_tet;
    count = n;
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
    concatenate(chunks, band, provisional, stats);
  }

 private:
  /// Appends the chunks in order, each at its offsets, in parallel: the
  /// Steiner points of chunk c follow those of the chunks before it, which
  /// gives their provisional ids (band size + index in the chunk) the final
  /// ids of a serial run.
  template <class Chunk>
  void concatenate(std::vector<Chunk>& chunks, Band_complex& band, std::int32_t provisional,
                   Cleaving_statistics& stats) {
    std::vector<std::size_t> tet_at(chunks.size() + 1, 0), point_at(chunks.size() + 1, band.points.size());
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      tet_at[c + 1] = tet_at[c] + chunks[c].tets.size();
      point_at[c + 1] = point_at[c] + chunks[c].steiner.size();
      stats.face_fallbacks += chunks[c].stats.face_fallbacks;
      stats.quad_fallbacks += chunks[c].stats.quad_fallbacks;
      stats.steiner_points += chunks[c].stats.steiner_points;
    }
    start.resize(count + 1);
    start[0] = 0;
    tets.resize(tet_at.back());
    resolved.resize(count);
    band.points.resize(point_at.back());
    parallel_chunks(chunks.size(), 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c)
        place(chunks[c], c * grain, tet_at[c], point_at[c], band, provisional);
    });
  }

  /// Copies one chunk: band tets from i, stencil tets from t, Steiner
  /// points from p (renumbered from the provisional ids).
  template <class Chunk>
  void place(Chunk& chunk, std::size_t i, std::size_t t, std::size_t p, Band_complex& band,
             std::int32_t provisional) {
    for (std::size_t k = 0; k < chunk.tets.size(); ++k) {
      Stencil_tet st = chunk.tets[k];
      for (std::int32_t& q : st.p)
        if (q >= provisional) q = std::int32_t(p) + (q - provisional);
      tets[t + k] = st;
    }
    std::uint32_t at = std::uint32_t(t);
    for (std::size_t k = 0; k < chunk.sizes.size(); ++k) {
      at += chunk.sizes[k];
      start[i + k + 1] = at;
    }
    std::copy(chunk.resolved.begin(), chunk.resolved.end(), resolved.begin() + std::ptrdiff_t(i));
    std::copy(chunk.steiner.begin(), chunk.steiner.end(), band.points.begin() + std::ptrdiff_t(p));
  }
};

/// The stream over the background tetrahedra, a part at a time: a part
/// ends after `part_size` tetrahedra or where the band tetrahedra of the
/// current Stencil_block end. A part is cut into chunks of `grain`
/// tetrahedra (so the chunks depend on the data only, never on the number
/// of threads); each pass over the chunks runs them in parallel, and what
/// their order matters for (point numbers, output positions, triangles) is
/// rebuilt in chunk order: the numbering of interface points in order of
/// first use (Point_assembly), the output tetrahedra at offsets from the
/// cone sizes, the triangles of each chunk appended in chunk order.
template <class K, class Background_mesh, class Material_of>
class Tetrahedron_stream {
 public:
  using Mesh = Cleaved_mesh_3<K>;
  using Index = typename Mesh::Index;

  Tetrahedron_stream(const Background_mesh& lattice, const std::vector<Label>& labels, Band_complex& band,
                     const Material_of& material_of, Point_assembly<K, Background_mesh>& points,
                     Face_pairing<K>& faces, Mesh& mesh, Cleaving_statistics& stats)
      : lattice_(lattice),
        labels_(labels),
        band_(band),
        material_of_(material_of),
        points_(points),
        faces_(faces),
        mesh_(mesh),
        stats_(stats) {}

  /// Progress is reported from the calling thread, once per part.
  void run(const std::function<void(double)>& progress) {
    const Tet_id n = lattice_.number_of_tetrahedra();
    for (Tet_id t = 0; t < n;) {
      if (progress) progress(double(t) / double(n));
      if (next_band_ < band_.tets.size() && next_band_ == block_.first + block_.count)
        block_.compute(band_, next_band_, std::min(block_size, band_.tets.size() - next_band_), stats_);
      Tet_id end = std::min<Tet_id>(n, t + part_size);
      if (block_.first + block_.count < band_.tets.size())
        end = std::min(end, band_.tets[block_.first + block_.count].id);
      part(t, end);
      t = end;
    }
  }

 private:
  using Part = typename Face_pairing<K>::Part;
  static constexpr std::size_t block_size = std::size_t(1) << 15;  // band tets per block (bounded memory)
  static constexpr Tet_id part_size = Tet_id(1) << 19;
  static constexpr std::size_t grain = std::size_t(1) << 12;

  /// Background tetrahedra [first, last); their band tetrahedra are in the
  /// current block.
  void part(Tet_id first, Tet_id last) {
    const std::size_t n = std::size_t(last - first), chunks = number_of_chunks(n, grain);
    // Chunk c holds band tets [band_start[c], band_start[c + 1]) and starts
    // at output tetrahedron out_start[c].
    std::vector<std::size_t> band_start(chunks + 1), out_start(chunks + 1, mesh_.tetrahedra.size());
    for (std::size_t c = 0; c <= chunks; ++c)
      band_start[c] = first_band_at_or_after(first + std::min(n, c * grain));
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t plain =
          std::min(n, (c + 1) * grain) - c * grain - (band_start[c + 1] - band_start[c]);
      out_start[c + 1] = out_start[c] + plain + cone_start(band_start[c + 1]) - cone_start(band_start[c]);
    }
    points_.number_first_uses(chunks, [&](std::size_t c, const auto& use) {
      for (std::size_t i = cone_start(band_start[c]); i < cone_start(band_start[c + 1]); ++i)
        for (std::int32_t p : block_.tets[i].p) use(p);
    });
    mesh_.tetrahedra.resize(out_start[chunks]);
    mesh_.materials.resize(out_start[chunks]);
    std::vector<Part> parts(chunks);
    std::vector<std::size_t> unresolved(chunks, 0);
    parallel_chunks(n, grain, [&](std::size_t b, std::size_t e) {
      const std::size_t c = b / grain;
      unresolved[c] = write_chunk(first + b, first + e, band_start[c], out_start[c], parts[c]);
    });
    faces_.append(parts);
    for (std::size_t u : unresolved) stats_.unresolved_tetrahedra += u;
    next_band_ = band_start[chunks];
  }

  /// Index of the first band tet of id t or more, among those not streamed.
  std::size_t first_band_at_or_after(Tet_id t) const {
    const auto b = band_.tets.begin() + std::ptrdiff_t(next_band_),
               e = band_.tets.begin() + std::ptrdiff_t(block_.first + block_.count);
    return std::size_t(std::lower_bound(b, e, t, [](const Band_tet& x, Tet_id id) { return x.id < id; }) -
                       band_.tets.begin());
  }

  /// First stencil tetrahedron of band tet bt (or the end of the block).
  std::size_t cone_start(std::size_t bt) const {
    return block_.start.empty() ? 0 : block_.start[bt - block_.first];  // empty: no band at all
  }

  /// Writes background tetrahedra [first, last) from output tetrahedron out
  /// on; returns the number of unresolved band tetrahedra. The face pairing
  /// reads back only tetrahedra this chunk wrote, so chunks never race.
  std::size_t write_chunk(Tet_id first, Tet_id last, std::size_t bt, std::size_t out, Part& part) {
    std::size_t unresolved = 0;
    for (Tet_id t = first; t < last; ++t) {
      if (bt < block_.first + block_.count && band_.tets[bt].id == t) {
        unresolved += write_band_tet(bt++, out, part);
        continue;
      }
      const std::array<Vertex_id, 4> lv = lattice_.tetrahedron(t);
      const Index tet = Index(out++);
      mesh_.tetrahedra[tet] = {Index(lv[0]), Index(lv[1]), Index(lv[2]), Index(lv[3])};
      const auto m = material_of_(labels_[std::size_t(lv[0])]);
      mesh_.materials[tet] = m;
      const int box_face = lattice_.box_face(t, lv);
      if (box_face != no_box_face) faces_.emit_box(part, tet, box_face, m);
    }
    return unresolved;
  }

  /// Writes the stencil of band tet bt from output tetrahedron out on (and
  /// advances out); returns 1 if the stencil is unresolved.
  std::size_t write_band_tet(std::size_t bt, std::size_t& out, Part& part) {
    const std::size_t i = bt - block_.first;
    const Band_tet& B = band_.tets[bt];
    for (std::uint32_t c = block_.start[i]; c < block_.start[i + 1]; ++c) {
      const Stencil_tet& st = block_.tets[c];
      const Index tet = Index(out++);
      for (int v = 0; v < 4; ++v)
        mesh_.tetrahedra[tet][std::size_t(v)] = points_.index_of(st.p[std::size_t(v)]);
      mesh_.materials[tet] = material_of_(band_.vertices[st.material_vertex].label);
      for (std::uint8_t fo = 0; fo < 4; ++fo) {
        if (st.on_lattice_face & (1u << fo)) {
          const int l = st.lattice_face[fo];
          faces_.add_on_background_face(part, tet, fo, material_of_(band_.vertices[B.v[(l + 1) % 4]].label));
        } else {
          faces_.add_inside(part, tet, fo);
        }
      }
    }
    faces_.pair_inside(part);
    return block_.resolved[i] ? 0 : 1;
  }

  const Background_mesh& lattice_;
  const std::vector<Label>& labels_;
  Band_complex& band_;
  const Material_of& material_of_;
  Point_assembly<K, Background_mesh>& points_;
  Face_pairing<K>& faces_;
  Mesh& mesh_;
  Cleaving_statistics& stats_;
  Stencil_block block_;
  std::size_t next_band_ = 0;  // the first band tet not streamed yet
};

template <class K, class Background_mesh, class Material_of>
void stream_tetrahedra(const Background_mesh& lattice, const std::vector<Label>& labels, Band_complex& band,
                       const Material_of& material_of, Point_assembly<K, Background_mesh>& points,
                       Face_pairing<K>& faces, Cleaved_mesh_3<K>& mesh, Cleaving_statistics& stats,
                       const std::function<void(double)>& progress) {
  Tetrahedron_stream<K, Background_mesh, Material_of>(lattice, labels, band, material_of, points, faces, mesh,
                                                      stats)
      .run(progress);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_TETRAHEDRON_STREAM_H
