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

#include <cstdint>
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
      : lattice_(lattice),
        band_(band),
        nv_(lattice.number_of_vertices()),
        out_index_(band.points.size(), -1) {}

  /// Mesh index of resolved band point p (numbered at first use).
  Index index_of(std::int32_t p) {
    const Band_point& bp = band_.points[std::size_t(p)];
    if (bp.kind == Point_kind::VERTEX) return Index(band_.vertices[bp.owner].id);
    if (std::size_t(p) >= out_index_.size()) out_index_.resize(band_.points.size(), -1);
    std::int32_t& o = out_index_[std::size_t(p)];
    if (o < 0) {
      o = std::int32_t(extra_.size());
      extra_.push_back(bp.pos);
    }
    return Index(nv_ + std::uint64_t(o));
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
  std::vector<Vec3> extra_;
  std::vector<std::int32_t> out_index_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_POINT_ASSEMBLY_H
