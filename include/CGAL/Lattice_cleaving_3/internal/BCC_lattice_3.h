// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Implicit body-centred cubic lattice clipped to an axis-aligned box.
//
// Vertices: primal grid points P(i,j,k) (cube corners), dual points D(i,j,k)
// (cube centres) and, on the box boundary, the centres B of the boundary
// cube faces. Every lattice tetrahedron spans one square face of the primal
// grid: its vertices are the two dual points on either side of the face (a
// boundary-face centre replaces the missing one outside the box) and the two
// ends of one of the face's four edges. So a tetrahedron is indexed by
// (square face, edge of the face) and everything is arithmetic: no vertex,
// edge or tetrahedron is stored. The clipped lattice fills the box exactly.
// A model of BackgroundMesh_3 (doc/concepts/BackgroundMesh_3.md).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_BCC_LATTICE_3_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_BCC_LATTICE_3_H

#include <CGAL/Lattice_cleaving_3/internal/background_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

class BCC_lattice_3 {
 public:
  enum class Kind : std::uint8_t { PRIMAL, DUAL, BOUNDARY_CENTRE };

  BCC_lattice_3() = default;

  /// ceil(extent / h) cells per axis (at least 1).
  static std::array<std::uint64_t, 3> cells_for(const Vec3& lo, const Vec3& hi, double h) {
    std::array<std::uint64_t, 3> n{};
    for (int a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      if (!(extent > 0)) throw std::invalid_argument("BCC lattice: empty box");
      const double cells = std::ceil(extent / h * (1 - 1e-12));
      if (!(cells < 2e6)) throw std::length_error("BCC lattice: too many cells along one axis");
      n[std::size_t(a)] = std::max<std::uint64_t>(1, std::uint64_t(cells));
    }
    return n;
  }

  /// The number of cells per axis is ceil(extent / h); the cell is then
  /// shrunk per axis so that the lattice ends exactly on the box. Cells are
  /// never larger than requested.
  BCC_lattice_3(const Vec3& lo, const Vec3& hi, double h) : BCC_lattice_3(lo, hi, cells_for(lo, hi, h)) {}

  /// With the given number of cells per axis (e.g. the fine lattice of an
  /// Octree_lattice_3, whose counts are aligned to blocks).
  BCC_lattice_3(const Vec3& lo, const Vec3& hi, const std::array<std::uint64_t, 3>& cells)
      : lo_(lo), hi_(hi) {
    for (int a = 0; a < 3; ++a) {
      n_[a] = std::max<std::uint64_t>(1, cells[std::size_t(a)]);
      h_[a] = (hi[a] - lo[a]) / double(n_[a]);
    }
    num_primal_ = (n_[0] + 1) * (n_[1] + 1) * (n_[2] + 1);
    num_dual_ = n_[0] * n_[1] * n_[2];
    std::uint64_t off = num_primal_ + num_dual_;
    for (int a = 0; a < 3; ++a) {
      const std::uint64_t per_side = n_[(a + 1) % 3] * n_[(a + 2) % 3];
      for (int s = 0; s < 2; ++s) {
        boundary_offset_[a][s] = off;
        off += per_side;
      }
    }
    num_vertices_ = off;
    std::uint64_t foff = 0;
    for (int a = 0; a < 3; ++a) {
      face_offset_[a] = foff;
      foff += (n_[a] + 1) * n_[(a + 1) % 3] * n_[(a + 2) % 3];
    }
    num_faces_ = foff;
    // Orientation of (D-, D+, Pa, Pb) depends only on the face axis and the
    // edge of the square: compute it once on the unit lattice.
    for (int a = 0; a < 3; ++a)
      for (int e = 0; e < 4; ++e) {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        Vec3 dm{}, dp{}, pa{}, pb{};
        dm[a] = -0.5;
        dp[a] = 0.5;
        dm[u] = dp[u] = dm[v] = dp[v] = 0.5;
        pa[u] = corner_u(e);
        pa[v] = corner_v(e);
        pb[u] = corner_u(e + 1);
        pb[v] = corner_v(e + 1);
        const double det = vdot(dp - dm, vcross(pa - dm, pb - dm));
        flip_[a][e] = det < 0;
      }
  }

  const std::array<std::uint64_t, 3>& cells() const { return n_; }
  const Vec3& spacing() const { return h_; }
  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  std::uint64_t number_of_vertices() const { return num_vertices_; }
  std::uint64_t number_of_tetrahedra() const { return 4 * num_faces_; }
  std::uint64_t number_of_square_faces() const { return num_faces_; }

  Vertex_id primal(std::uint64_t i, std::uint64_t j, std::uint64_t k) const {
    return i + (n_[0] + 1) * (j + (n_[1] + 1) * k);
  }
  Vertex_id dual(std::uint64_t i, std::uint64_t j, std::uint64_t k) const {
    return num_primal_ + i + n_[0] * (j + n_[1] * k);
  }
  /// Centre of the boundary square face on side s (0: low, 1: high) of axis
  /// a, at cell (iu, iv) of the two other axes (a+1)%3, (a+2)%3.
  Vertex_id boundary_centre(int a, int s, std::uint64_t iu, std::uint64_t iv) const {
    return boundary_offset_[a][s] + iu + n_[(a + 1) % 3] * iv;
  }

  Kind kind(Vertex_id v) const {
    if (v < num_primal_) return Kind::PRIMAL;
    if (v < num_primal_ + num_dual_) return Kind::DUAL;
    return Kind::BOUNDARY_CENTRE;
  }

  /// Lattice coordinates in units of half cells: primal points have even
  /// coordinates, dual points odd ones, boundary centres mixed.
  std::array<std::int64_t, 3> half_coordinates(Vertex_id v) const {
    std::array<std::int64_t, 3> c{};
    if (v < num_primal_) {
      std::uint64_t r = v;
      for (int a = 0; a < 3; ++a) {
        c[a] = 2 * std::int64_t(r % (n_[a] + 1));
        r /= (n_[a] + 1);
      }
    } else if (v < num_primal_ + num_dual_) {
      std::uint64_t r = v - num_primal_;
      for (int a = 0; a < 3; ++a) {
        c[a] = 2 * std::int64_t(r % n_[a]) + 1;
        r /= n_[a];
      }
    } else {
      for (int a = 0; a < 3; ++a)
        for (int s = 0; s < 2; ++s) {
          const std::uint64_t per_side = n_[(a + 1) % 3] * n_[(a + 2) % 3];
          if (v >= boundary_offset_[a][s] && v < boundary_offset_[a][s] + per_side) {
            const std::uint64_t r = v - boundary_offset_[a][s];
            const int u = (a + 1) % 3, w = (a + 2) % 3;
            c[a] = s == 0 ? 0 : 2 * std::int64_t(n_[a]);
            c[u] = 2 * std::int64_t(r % n_[u]) + 1;
            c[w] = 2 * std::int64_t(r / n_[u]) + 1;
            return c;
          }
        }
    }
    return c;
  }

  Vec3 position(Vertex_id v) const {
    const auto c = half_coordinates(v);
    Vec3 p;
    for (int a = 0; a < 3; ++a) {
      // Snap the last plane exactly onto the box so boundary vertices are
      // bit-identical to the box coordinates.
      p[a] = c[a] == 2 * std::int64_t(n_[a]) ? hi_[a] : lo_[a] + 0.5 * double(c[a]) * h_[a];
    }
    return p;
  }

  /// Bit a is set when the vertex lies on a box plane normal to axis a: a
  /// warp must keep that coordinate.
  unsigned fixed_axes(Vertex_id v) const {
    const auto c = half_coordinates(v);
    unsigned m = 0;
    for (int a = 0; a < 3; ++a)
      if (c[a] == 0 || c[a] == 2 * std::int64_t(n_[a])) m |= 1u << a;
    return m;
  }

  /// True for primal-primal and dual-dual (or dual-boundary-centre) edges:
  /// the axis-parallel "long" edges of length h. Diagonals are "short".
  bool is_long_edge(Vertex_id a, Vertex_id b) const {
    return (kind(a) == Kind::PRIMAL) == (kind(b) == Kind::PRIMAL);
  }

  /// Nothing to free: the incidence is arithmetic (BackgroundMesh_3).
  void release_incidence() {}

  /// Direction class of a lattice edge, from the vertex kinds alone.
  Edge_class edge_class(Vertex_id a, Vertex_id b) const {
    if (is_long_edge(a, b)) return Edge_class::AXIS;
    return kind(a) == Kind::BOUNDARY_CENTRE || kind(b) == Kind::BOUNDARY_CENTRE ? Edge_class::FACE_DIAGONAL
                                                                                : Edge_class::BODY_DIAGONAL;
  }

  /// Local face (opposite vertex) of tetrahedron (t, lv) lying on the box, or
  /// no_box_face: a boundary-face centre replaces the dual point outside.
  int box_face(Tet_id, const std::array<Vertex_id, 4>& lv) const {
    int f = no_box_face;
    if (kind(lv[0]) == Kind::BOUNDARY_CENTRE) f = 1;
    if (kind(lv[1]) == Kind::BOUNDARY_CENTRE) f = 0;
    return f;
  }

  /// Calls f(t, vertices) for every lattice tetrahedron in increasing id
  /// (lattice order: axis, cell rows, plane index, edge; no division per
  /// tetrahedron). `progress(fraction)` is called once per row.
  template <class F, class Progress>
  void for_each_tetrahedron(F&& f, Progress&& progress) const {
    for (int a = 0; a < 3; ++a) {
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      for (std::uint64_t iv = 0; iv < n_[std::size_t(w)]; ++iv) {
        progress(double(std::uint64_t(a) * n_[std::size_t(w)] + iv) / double(3 * n_[std::size_t(w)]));
        for (std::uint64_t iu = 0; iu < n_[std::size_t(u)]; ++iu)
          for (std::uint64_t ca = 0; ca <= n_[std::size_t(a)]; ++ca)
            for (int e = 0; e < 4; ++e) f(tet_id(a, ca, iu, iv, e), tetrahedron(a, ca, iu, iv, e));
      }
    }
  }

  /// Square face and edge of lattice tetrahedron t: the face is normal to
  /// axis a at plane ca, in cell (iu, iv) of the axes (a+1)%3, (a+2)%3.
  struct Tet_address {
    int a;
    std::uint64_t ca, iu, iv;
    int e;
  };
  Tet_address address(Tet_id t) const {
    const std::uint64_t f = t / 4;
    Tet_address r{0, 0, 0, 0, int(t % 4)};
    while (r.a < 2 && f >= face_offset_[r.a + 1]) ++r.a;
    const int u = (r.a + 1) % 3;
    std::uint64_t x = f - face_offset_[r.a];
    r.ca = x % (n_[r.a] + 1);
    x /= (n_[r.a] + 1);
    r.iu = x % n_[u];
    r.iv = x / n_[u];
    return r;
  }

  /// The four vertices of lattice tetrahedron t, positively oriented.
  std::array<Vertex_id, 4> tetrahedron(Tet_id t) const {
    const Tet_address r = address(t);
    return tetrahedron(r.a, r.ca, r.iu, r.iv, r.e);
  }

  /// Tetrahedron for square face normal to axis a at plane index ca, cell
  /// (iu, iv) in the two other axes, edge e of the square.
  std::array<Vertex_id, 4> tetrahedron(int a, std::uint64_t ca, std::uint64_t iu, std::uint64_t iv,
                                       int e) const {
    const Vertex_id dm = ca == 0 ? boundary_centre(a, 0, iu, iv) : dual_at(a, ca - 1, iu, iv);
    const Vertex_id dp = ca == n_[a] ? boundary_centre(a, 1, iu, iv) : dual_at(a, ca, iu, iv);
    const Vertex_id pa = primal_at(a, ca, iu + std::uint64_t(corner_u(e)), iv + std::uint64_t(corner_v(e)));
    const Vertex_id pb =
        primal_at(a, ca, iu + std::uint64_t(corner_u(e + 1)), iv + std::uint64_t(corner_v(e + 1)));
    if (flip_[a][e]) return {dm, dp, pb, pa};
    return {dm, dp, pa, pb};
  }

  Tet_id tet_id(int a, std::uint64_t ca, std::uint64_t iu, std::uint64_t iv, int e) const {
    return 4 * (face_offset_[a] + ca + (n_[a] + 1) * (iu + n_[(a + 1) % 3] * iv)) + std::uint64_t(e);
  }

  /// All lattice tetrahedra incident to vertex v (24 inside, fewer on the
  /// boundary), appended to out.
  void incident_tetrahedra(Vertex_id v, std::vector<Tet_id>& out) const {
    const auto c = half_coordinates(v);
    const Kind k = kind(v);
    if (k == Kind::DUAL) {
      // The six faces of the cube, four edges each.
      for (int a = 0; a < 3; ++a) {
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        const std::uint64_t iu = std::uint64_t(c[u] / 2), iv = std::uint64_t(c[w] / 2);
        const std::uint64_t cell = std::uint64_t(c[a] / 2);
        for (std::uint64_t ca : {cell, cell + 1})
          for (int e = 0; e < 4; ++e) out.push_back(tet_id(a, ca, iu, iv, e));
      }
    } else if (k == Kind::BOUNDARY_CENTRE) {
      int a = 0;
      for (int b = 0; b < 3; ++b)
        if (c[b] % 2 == 0) a = b;
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      for (int e = 0; e < 4; ++e)
        out.push_back(
            tet_id(a, std::uint64_t(c[a] / 2), std::uint64_t(c[u] / 2), std::uint64_t(c[w] / 2), e));
    } else {
      // Each square face containing v, and the (one or two) edges of that
      // face through v.
      const std::int64_t p[3] = {c[0] / 2, c[1] / 2, c[2] / 2};
      for (int a = 0; a < 3; ++a) {
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        for (int du = -1; du <= 0; ++du)
          for (int dv = -1; dv <= 0; ++dv) {
            const std::int64_t iu = p[u] + du, iv = p[w] + dv;
            if (iu < 0 || iv < 0 || iu >= std::int64_t(n_[u]) || iv >= std::int64_t(n_[w])) continue;
            // Corner of v in this square.
            const int cu = int(p[u] - iu), cv = int(p[w] - iv);
            for (int e = 0; e < 4; ++e) {
              const bool has = (corner_u(e) == cu && corner_v(e) == cv) ||
                               (corner_u(e + 1) == cu && corner_v(e + 1) == cv);
              if (has) out.push_back(tet_id(a, std::uint64_t(p[a]), std::uint64_t(iu), std::uint64_t(iv), e));
            }
          }
      }
    }
  }

 private:
  static int corner_u(int e) {
    static const int cu[4] = {0, 1, 1, 0};
    return cu[e & 3];
  }
  static int corner_v(int e) {
    static const int cv[4] = {0, 0, 1, 1};
    return cv[e & 3];
  }
  Vertex_id dual_at(int a, std::uint64_t ca, std::uint64_t iu, std::uint64_t iv) const {
    std::uint64_t idx[3];
    idx[a] = ca;
    idx[(a + 1) % 3] = iu;
    idx[(a + 2) % 3] = iv;
    return dual(idx[0], idx[1], idx[2]);
  }
  Vertex_id primal_at(int a, std::uint64_t ca, std::uint64_t iu, std::uint64_t iv) const {
    std::uint64_t idx[3];
    idx[a] = ca;
    idx[(a + 1) % 3] = iu;
    idx[(a + 2) % 3] = iv;
    return primal(idx[0], idx[1], idx[2]);
  }

  Vec3 lo_{}, hi_{}, h_{};
  std::array<std::uint64_t, 3> n_{};
  std::uint64_t num_primal_ = 0, num_dual_ = 0, num_vertices_ = 0, num_faces_ = 0;
  std::uint64_t boundary_offset_[3][2] = {};
  std::uint64_t face_offset_[3] = {};
  bool flip_[3][4] = {};
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_BCC_LATTICE_3_H
