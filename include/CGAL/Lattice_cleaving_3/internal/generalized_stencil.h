// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The generalized stencil of section 3.6.
//
// Every lattice tetrahedron is treated as the 6-cut case: each flag
// (vertex v_i, edge v_i v_j, face v_i v_j v_k) gives the stencil tetrahedron
// (v_i, cut_ij, triple_ijk, quad), 24 in all, of material label(v_i); those
// whose four points are not distinct (collapsed by snaps or by virtual
// points) are skipped. Missing points are virtual, collocated with a
// lower-order point:
//   - a virtual cut sits on the edge end with the smaller lattice id;
//   - a face without a triple takes the cut on the edge through the vertex
//     that received the face's virtual cut (the rule of Cleaver), or the
//     smallest vertex when the face has no cut at all;
//   - a tetrahedron without a quadruple takes the triple shared by the most
//     faces, real triples first.
// Cuts are edge-local and triples face-local, so both lattice tetrahedra on
// either side of a face build the same triangles on it: the mesh conforms by
// construction. The stencil of one lattice tetrahedron is the cone from its
// quadruple over the triangulation of its boundary, so validity splits in
// two local questions, both answered with exact predicates on the final
// coordinates:
//   - face: the fan (v_i, cut, triple) must be a proper triangulation of the
//     (warped) face; if the preferred triple does not give one, another
//     point of the face does (an interior cut always does);
//   - tetrahedron: every cone tetrahedron must be positively oriented; if
//     the preferred quadruple does not give that, other points of the
//     tetrahedron are tried, then a tet-local Steiner point.
// The fallbacks never change anything shared with a neighbour. They are
// counted in Cleaving_statistics and are rare.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_GENERALIZED_STENCIL_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_GENERALIZED_STENCIL_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/snap_and_warp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// A flag of the tetrahedron: local vertex i, edge (i,j), face (i,j,k) which
/// is the face opposite l. `odd`: the permutation (i,j,k,l) is odd, so the
/// stencil tetrahedron (v_i, cut, triple, quad) is negatively oriented.
struct Flag {
  std::uint8_t i, j, k, l;
  bool odd;
};

inline const std::array<Flag, 24>& flags() {
  static const std::array<Flag, 24> table = [] {
    std::array<Flag, 24> t{};
    int p[4] = {0, 1, 2, 3};
    std::size_t n = 0;
    do {
      int inversions = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          if (p[a] > p[b]) ++inversions;
      t[n++] = Flag{std::uint8_t(p[0]), std::uint8_t(p[1]), std::uint8_t(p[2]), std::uint8_t(p[3]),
                    (inversions % 2) == 1};
    } while (std::next_permutation(p, p + 4));
    return t;
  }();
  return table;
}

/// One output tetrahedron of a lattice tetrahedron: band point ids,
/// positively oriented, and the band vertex that gives its material.
struct Stencil_tet {
  std::array<std::int32_t, 4> p;  // p[3] is the quadruple
  std::uint32_t material_vertex;
  std::uint8_t face;  // local lattice face (opposite vertex) holding the base p[0..2]
};

class Generalized_stencil {
 public:
  Generalized_stencil(Band_complex& band, Cleaving_statistics& stats) : band_(band), stats_(stats) {}

  /// Resolved cut point of a band edge (real, possibly snapped, or virtual).
  std::int32_t cut(std::uint32_t e) const {
    const Band_edge& be = band_.edges[e];
    return be.cut == no_point ? std::int32_t(be.v[0]) : band_.find(be.cut);
  }

  std::int32_t triple(std::uint32_t f) const { return face_point_[f]; }
  std::int32_t quad(std::uint32_t t) const { return tet_point_[t]; }

  void choose_face_points() {
    face_point_.assign(band_.faces.size(), no_point);
    std::vector<std::int32_t> cand;
    for (std::uint32_t f = 0; f < band_.faces.size(); ++f) {
      const Band_face& bf = band_.faces[f];
      cand.clear();
      if (bf.triple != no_point) {
        cand.push_back(band_.find(bf.triple));
      } else {
        int virtual_edges = 0, m0 = -1;
        for (int m = 0; m < 3; ++m)
          if (band_.edges[bf.e[m]].cut == no_point) {
            ++virtual_edges;
            m0 = m;
          }
        if (virtual_edges == 1) {
          const std::uint32_t x = band_.edges[bf.e[m0]].v[0];  // where the virtual cut went
          for (int m = 0; m < 3; ++m)
            if (m != m0 && (band_.edges[bf.e[m]].v[0] == x || band_.edges[bf.e[m]].v[1] == x))
              cand.push_back(cut(bf.e[m]));
          for (int m = 0; m < 3; ++m)
            if (m != m0) cand.push_back(cut(bf.e[m]));
        } else {
          cand.push_back(std::int32_t(bf.v[0]));
        }
      }
      const std::size_t preferred = cand.size();
      for (int m = 0; m < 3; ++m) {
        const std::int32_t c = cut(bf.e[m]);
        if (band_.points[std::size_t(c)].kind != Point_kind::VERTEX) cand.push_back(c);
      }
      for (int i = 0; i < 3; ++i) cand.push_back(std::int32_t(bf.v[i]));
      std::int32_t chosen = no_point;
      for (std::size_t c = 0; c < cand.size(); ++c)
        if (fan_is_valid(bf, cand[c])) {
          chosen = cand[c];
          if (c >= preferred) ++stats_.face_fallbacks;
          break;
        }
      if (chosen == no_point) {
        ++stats_.face_fallbacks;
        chosen = cand.front();
      }
      face_point_[f] = chosen;
    }
  }

  /// Chooses the quadruple of band tet t and appends its stencil tetrahedra.
  /// Returns false when no candidate gives a valid cone (then the preferred
  /// candidate is used and the mesh checker will see the bad tetrahedra).
  bool stencil(std::uint32_t t, std::vector<Stencil_tet>& out) {
    const Band_tet& bt = band_.tets[t];
    std::int32_t V[4], C[6], T[4];
    for (int i = 0; i < 4; ++i) V[i] = std::int32_t(bt.v[i]);
    for (int e = 0; e < 6; ++e) C[e] = cut(bt.e[e]);
    for (int l = 0; l < 4; ++l) T[l] = face_point_[bt.f[l]];

    cand_.clear();
    if (bt.quad != no_point) cand_.push_back(band_.find(bt.quad));
    {
      // Virtual quadruple: the triple shared by the most faces, real first.
      int order[4] = {0, 1, 2, 3};
      int mult[4];
      bool real[4];
      for (int l = 0; l < 4; ++l) {
        mult[l] = 0;
        for (int m = 0; m < 4; ++m) mult[l] += T[m] == T[l];
        real[l] = band_.points[std::size_t(T[l])].kind == Point_kind::TRIPLE;
      }
      std::stable_sort(order, order + 4, [&](int a, int b) {
        if (mult[a] != mult[b]) return mult[a] > mult[b];
        return real[a] && !real[b];
      });
      for (int l : order) cand_.push_back(T[l]);
    }
    const std::size_t preferred = 1;  // the real or rule-chosen quadruple
    for (int e = 0; e < 6; ++e) cand_.push_back(C[e]);
    for (int i = 0; i < 4; ++i) cand_.push_back(V[i]);

    for (std::size_t c = 0; c < cand_.size(); ++c) {
      if (std::find(cand_.begin(), cand_.begin() + std::ptrdiff_t(c), cand_[c]) != cand_.begin() + std::ptrdiff_t(c))
        continue;
      if (cone_is_valid(V, C, T, cand_[c], band_.position(cand_[c]))) {
        if (c >= preferred) ++stats_.quad_fallbacks;
        emit(V, C, T, cand_[c], out);
        tet_point_.push_back(cand_[c]);
        return true;
      }
    }
    // Tet-local Steiner points: the centroid of the distinct boundary
    // points, then of the tetrahedron.
    for (int attempt = 0; attempt < 2; ++attempt) {
      Vec3 x{0, 0, 0};
      if (attempt == 0) {
        std::int32_t ids[14];
        int n = 0;
        for (std::int32_t id : V) ids[n++] = id;
        for (std::int32_t id : C) ids[n++] = id;
        for (std::int32_t id : T) ids[n++] = id;
        std::sort(ids, ids + n);
        n = int(std::unique(ids, ids + n) - ids);
        for (int i = 0; i < n; ++i) x = x + band_.position(ids[i]);
        x = (1.0 / n) * x;
      } else {
        for (std::int32_t id : V) x = x + band_.position(id);
        x = 0.25 * x;
      }
      if (cone_is_valid(V, C, T, std::int32_t(band_.points.size()), x)) {
        Band_point sp;
        sp.pos = x;
        sp.kind = Point_kind::STEINER;
        sp.owner = t;
        band_.points.push_back(sp);
        const std::int32_t id = std::int32_t(band_.points.size() - 1);
        ++stats_.steiner_points;
        emit(V, C, T, id, out);
        tet_point_.push_back(id);
        return true;
      }
    }
    emit(V, C, T, cand_.front(), out);
    tet_point_.push_back(cand_.front());
    return false;
  }

 private:
  /// Exact 2D orientation of three points projected along the dominant axis
  /// of the face normal.
  static CGAL::Orientation orientation_2(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
    const int u = (drop + 1) % 3, w = (drop + 2) % 3;
    using P2 = Exact_kernel::Point_2;
    return CGAL::orientation(P2(a[std::size_t(u)], a[std::size_t(w)]), P2(b[std::size_t(u)], b[std::size_t(w)]),
                             P2(c[std::size_t(u)], c[std::size_t(w)]));
  }

  bool fan_is_valid(const Band_face& f, std::int32_t T) const {
    const std::int32_t V[3] = {std::int32_t(f.v[0]), std::int32_t(f.v[1]), std::int32_t(f.v[2])};
    const Vec3& p0 = band_.position(V[0]);
    const Vec3 n = vcross(band_.position(V[1]) - p0, band_.position(V[2]) - p0);
    int drop = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(n[std::size_t(a)]) > std::abs(n[std::size_t(drop)])) drop = a;
    const CGAL::Orientation s0 =
        orientation_2(band_.position(V[0]), band_.position(V[1]), band_.position(V[2]), drop);
    if (s0 == CGAL::COLLINEAR) return false;
    const Vec3& pt = band_.position(T);
    for (int m = 0; m < 3; ++m) {
      const std::int32_t c = cut(f.e[m]);
      const int i = (m + 1) % 3, j = (m + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        const int a = side == 0 ? i : j, b = side == 0 ? j : i;
        const std::int32_t x = V[a];
        if (x == c || c == T || x == T) continue;
        // (a, b, m) is an even permutation of (0,1,2) iff it is a rotation.
        const bool even = (b == (a + 1) % 3);
        const CGAL::Orientation expected = even ? s0 : CGAL::opposite(s0);
        if (orientation_2(band_.position(x), band_.position(c), pt, drop) != expected) return false;
      }
    }
    return true;
  }

  bool cone_is_valid(const std::int32_t V[4], const std::int32_t C[6], const std::int32_t T[4], std::int32_t Q,
                     const Vec3& q) const {
    for (const Flag& fl : flags()) {
      const std::int32_t a = V[fl.i], b = C[local_edge(fl.i, fl.j)], c = T[fl.l];
      if (a == b || a == c || b == c || a == Q || b == Q || c == Q) continue;
      const CGAL::Orientation o = orientation_3(band_.position(a), band_.position(b), band_.position(c), q);
      if (o != (fl.odd ? CGAL::NEGATIVE : CGAL::POSITIVE)) return false;
    }
    return true;
  }

  void emit(const std::int32_t V[4], const std::int32_t C[6], const std::int32_t T[4], std::int32_t Q,
            std::vector<Stencil_tet>& out) const {
    for (const Flag& fl : flags()) {
      const std::int32_t a = V[fl.i], b = C[local_edge(fl.i, fl.j)], c = T[fl.l];
      if (a == b || a == c || b == c || a == Q || b == Q || c == Q) continue;
      Stencil_tet st;
      st.p = fl.odd ? std::array<std::int32_t, 4>{b, a, c, Q} : std::array<std::int32_t, 4>{a, b, c, Q};
      st.material_vertex = std::uint32_t(a);
      st.face = fl.l;
      out.push_back(st);
    }
  }

  Band_complex& band_;
  Cleaving_statistics& stats_;
  std::vector<std::int32_t> face_point_, tet_point_, cand_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_GENERALIZED_STENCIL_H
