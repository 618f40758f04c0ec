// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Output points: background vertex v is mesh vertex v (every background
// vertex is used by some output tetrahedron), at its warped position if it
// is a band vertex; the interface points that survive snapping are
// appended after them in order of first use.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_POINT_ASSEMBLY_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_POINT_ASSEMBLY_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/geometry.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

template <class K, class Background_mesh>
class Point_assembly {
 public:
  using Index = typename Cleaved_mesh_3<K>::Index;

  Point_assembly(const Background_mesh& lattice, const Band_complex& band)
      : lattice_(lattice), band_(band), nv_(lattice.number_of_vertices()) {}

  /// Numbers the interface points that a part of the stream uses for the
  /// first time, in order of first use, as a serial walk would. The part is
  /// cut into `chunks` in stream order; `uses(c, f)` calls f(p) for every
  /// resolved band point that chunk c uses, in order. A point belongs to the
  /// first chunk that uses it (an atomic minimum of chunk numbers that grow
  /// over the whole stream, so a number left from an earlier part never
  /// matches); each chunk lists its own points, and a prefix sum over the
  /// chunks turns list positions into mesh indices.
  template <class Uses>
  void number_first_uses(std::size_t chunks, const Uses& uses) {
    grow_to_band();
    const std::uint32_t base = next_chunk_;
    next_chunk_ += std::uint32_t(chunks);
    parallel_chunks(chunks, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) uses(c, [&](std::int32_t p) { claim(p, base + std::uint32_t(c)); });
    });
    std::vector<std::vector<std::int32_t>> own(chunks);
    parallel_chunks(chunks, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c)
        uses(c, [&](std::int32_t p) { list_if_owned(p, base + std::uint32_t(c), own[c]); });
    });
    std::vector<std::size_t> offset(chunks + 1, extra_.size());
    for (std::size_t c = 0; c < chunks; ++c) offset[c + 1] = offset[c] + own[c].size();
    extra_.resize(offset.back());
    parallel_chunks(chunks, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c)
        for (std::size_t i = 0; i < own[c].size(); ++i) {
          const std::int32_t p = own[c][i];
          out_index_[std::size_t(p)] = std::int32_t(offset[c] + i);
          extra_[offset[c] + i] = band_.points[std::size_t(p)].pos;
        }
    });
  }

  /// Mesh index of resolved band point p, once numbered.
  Index index_of(std::int32_t p) const {
    const Band_point& bp = band_.points[std::size_t(p)];
    if (bp.kind == Point_kind::VERTEX) return Index(band_.vertices[bp.owner].id);
    return Index(nv_ + std::uint64_t(out_index_[std::size_t(p)]));
  }

  /// Current position of a mesh index.
  Vec3 position(Index v) const {
    if (v >= nv_) return extra_[std::size_t(v - nv_)];
    const std::int64_t b = band_.band_vertex(v);
    return b >= 0 ? band_.points[std::size_t(b)].pos : lattice_.position(v);
  }

  /// Writes every point into mesh.points.
  void assemble(Cleaved_mesh_3<K>& mesh) const {
    using Point_3 = typename K::Point_3;
    mesh.points.resize(std::size_t(nv_ + extra_.size()));
    // Three passes with disjoint writes each (band vertices are distinct);
    // in parallel for kernels of plain doubles (a lazy exact kernel's
    // points share reference-counted state).
    auto parallel_chunks = [](std::size_t n, std::size_t grain, auto&& f) {
      if constexpr (std::is_same<typename K::FT, double>::value)
        internal::parallel_chunks(n, grain, f);
      else if (n > 0)
        f(std::size_t(0), n);
    };
    parallel_chunks(std::size_t(nv_), std::size_t(1) << 14, [&](std::size_t b, std::size_t e) {
      for (std::size_t v = b; v < e; ++v) {
        const Vec3 p = lattice_.position(Vertex_id(v));
        mesh.points[v] = Point_3(p[0], p[1], p[2]);
      }
    });
    parallel_chunks(band_.vertices.size(), std::size_t(1) << 14, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const Vec3& p = band_.points[i].pos;
        mesh.points[std::size_t(band_.vertices[i].id)] = Point_3(p[0], p[1], p[2]);
      }
    });
    parallel_chunks(extra_.size(), std::size_t(1) << 14, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
        mesh.points[std::size_t(nv_ + i)] = Point_3(extra_[i][0], extra_[i][1], extra_[i][2]);
    });
  }

 private:
  const Background_mesh& lattice_;
  const Band_complex& band_;
  std::uint64_t nv_;
  /// Steiner points are appended to the band between parts of the stream.
  /// The chunk numbers restart at "none" on growth: only points already
  /// numbered (and so never claimed again) carry one across parts.
  void grow_to_band() {
    const std::size_t n = band_.points.size();
    if (n <= out_index_.size()) return;
    out_index_.resize(n, -1);
    if (n > first_chunk_size_) {
      first_chunk_size_ = n + n / 8;  // Steiner points are few: grow rarely
      first_chunk_.reset(new std::atomic<std::uint32_t>[first_chunk_size_]);
      parallel_chunks(first_chunk_size_, std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) first_chunk_[i].store(no_chunk, std::memory_order_relaxed);
      });
    }
  }

  bool needs_number(std::int32_t p) const {
    return band_.points[std::size_t(p)].kind != Point_kind::VERTEX && out_index_[std::size_t(p)] < 0;
  }

  /// First pass: chunk c uses p (only out_index_ is read).
  void claim(std::int32_t p, std::uint32_t c) {
    if (!needs_number(p)) return;
    std::atomic<std::uint32_t>& f = first_chunk_[std::size_t(p)];
    std::uint32_t old = f.load(std::memory_order_relaxed);
    while (c < old && !f.compare_exchange_weak(old, c, std::memory_order_relaxed)) {
    }
  }

  /// Second pass: lists p at its first use in its own chunk c; only the
  /// owner reads or writes out_index_[p] (marked -2: listed).
  void list_if_owned(std::int32_t p, std::uint32_t c, std::vector<std::int32_t>& own) {
    if (band_.points[std::size_t(p)].kind == Point_kind::VERTEX) return;
    if (first_chunk_[std::size_t(p)].load(std::memory_order_relaxed) != c) return;
    std::int32_t& o = out_index_[std::size_t(p)];
    if (o != -1) return;
    o = -2;
    own.push_back(p);
  }

  static constexpr std::uint32_t no_chunk = 0xffffffffu;

  std::vector<Vec3> extra_;
  std::vector<std::int32_t> out_index_;  // index among the extra points, or -1
  std::unique_ptr<std::atomic<std::uint32_t>[]> first_chunk_;
  std::size_t first_chunk_size_ = 0;
  std::uint32_t next_chunk_ = 0;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_POINT_ASSEMBLY_H
