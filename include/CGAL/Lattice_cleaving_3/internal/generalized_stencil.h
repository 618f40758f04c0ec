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

#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/geometry.h>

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
  // Bit f set: the face opposite p[f] lies on a face of the lattice
  // tetrahedron (always for f = 3, the base); lattice_face[f] says which.
  std::uint8_t on_lattice_face;
  std::array<std::uint8_t, 4> lattice_face;
};

class Generalized_stencil {
 public:
  Generalized_stencil(Band_complex& band, Cleaving_statistics& stats) : band_(band), stats_(stats) {}

  /// Steiner points go to `list` instead of the band, with the provisional
  /// ids band.points.size() + their index in `list`: stencils of different
  /// tetrahedra can then be computed concurrently (the band is only read),
  /// and the caller appends the points in tetrahedron order and renumbers.
  void collect_steiner_points(std::vector<Band_point>* list) { steiner_list_ = list; }

  /// Resolved cut point of local edge e of band tet t: the cut (real,
  /// possibly snapped), or, on an edge whose ends agree, the virtual cut at
  /// the end with the smaller lattice id (band indices follow lattice ids).
  std::int32_t cut(const Band_tet& t, int e) const {
    if (t.e[e] != no_record) return band_.find(band_.edges[t.e[e]].cut);
    return std::int32_t(std::min(t.v[tet_edge[e][0]], t.v[tet_edge[e][1]]));
  }

  /// The face opposite local vertex l of a band tet, in the face's own terms:
  /// its vertices in increasing lattice id, and C[m], the resolved cut of the
  /// edge opposite v[m]. Both tets on either side of the face compute the
  /// same, so the face's triple is chosen from face data only.
  struct Face_view {
    std::uint32_t v[3];
    std::int32_t C[3];
    bool cut_edge[3];  // the edge opposite v[m] has a (real) cut
    std::int32_t triple = no_point;
  };
  Face_view face_view(const Band_tet& t, int l) const {
    Face_view f;
    int li[3], n = 0;
    for (int i = 0; i < 4; ++i)
      if (i != l) li[n++] = i;
    std::sort(li, li + 3, [&](int a, int b) { return t.v[a] < t.v[b]; });
    for (int m = 0; m < 3; ++m) {
      f.v[m] = t.v[li[m]];
      const int e = local_edge(li[(m + 1) % 3], li[(m + 2) % 3]);
      f.C[m] = cut(t, e);
      f.cut_edge[m] = t.e[e] != no_record;
    }
    if (t.f[l] != no_record) f.triple = band_.faces[t.f[l]].triple;
    return f;
  }

  /// The triple of a face: the real one (or, Fig. 7, the vertex two of its
  /// cuts went to), else the virtual one (Cleaver's rule); if that gives no
  /// valid fan, an interior cut (always valid), else a vertex.
  std::int32_t face_point(const Face_view& f) {
    // A face without cuts (one label): every cut is virtual, at a vertex,
    // and the fan from v[0] is the face itself: nothing to check.
    if (!f.cut_edge[0] && !f.cut_edge[1] && !f.cut_edge[2]) return std::int32_t(f.v[0]);
    std::int32_t cand[12];
    int nc = 0;
    if (f.triple != no_point) {
      // Fig. 7: when two cuts of the face went to the same vertex, one
      // material has vanished from the face and the triple joins them.
      for (int m = 0; m < 3; ++m)
        for (int n = m + 1; n < 3; ++n)
          if (f.C[m] == f.C[n] && band_.points[std::size_t(f.C[m])].kind == Point_kind::VERTEX)
            cand[nc++] = f.C[m];
      cand[nc++] = band_.find(f.triple);
    } else {
      int virtual_edges = 0, m0 = -1;
      for (int m = 0; m < 3; ++m)
        if (!f.cut_edge[m]) {
          ++virtual_edges;
          m0 = m;
        }
      if (virtual_edges == 1) {
        // The virtual cut went to the smaller end of edge m0: v[(m0+1)%3]
        // or v[(m0+2)%3], whichever is smaller, i.e. the first in order.
        const std::uint32_t x = std::min(f.v[(m0 + 1) % 3], f.v[(m0 + 2) % 3]);
        // The other edge through x is the edge opposite the third vertex.
        for (int m = 0; m < 3; ++m)
          if (m != m0 && f.v[m] != x) cand[nc++] = f.C[m];
        for (int m = 0; m < 3; ++m)
          if (m != m0) cand[nc++] = f.C[m];
      } else {
        cand[nc++] = std::int32_t(f.v[0]);
      }
    }
    const int preferred = nc;
    for (int m = 0; m < 3; ++m)
      if (band_.points[std::size_t(f.C[m])].kind != Point_kind::VERTEX) cand[nc++] = f.C[m];
    for (int i = 0; i < 3; ++i) cand[nc++] = std::int32_t(f.v[i]);
    // A real triple is kept when valid. A virtual one is a free choice
    // among the preferred candidates: take the valid one whose fan has the
    // best worst triangle angle (face data only, so both sides agree).
    const bool free_choice = f.triple == no_point;
    int best = -1;
    double best_quality = -1;
    for (int c = 0; c < nc; ++c) {
      if (best >= 0 && (c >= preferred || !free_choice)) break;
      if (std::find(cand, cand + c, cand[c]) != cand + c) continue;
      // The fan from a cut inside an edge is a proper triangulation by
      // construction (its triangles join that cut to the other two edges,
      // which it is not on); everything else is checked exactly.
      if (!is_interior_cut(cand[c]) && !fan_is_valid(f, cand[c])) continue;
      const double q = free_choice && c < preferred ? fan_quality(f, cand[c]) : 0.0;
      if (best < 0 || q > best_quality) {
        best = c;
        best_quality = q;
      }
    }
    if (best < 0) {
      ++stats_.face_fallbacks;
      return cand[0];
    }
    if (best >= preferred) ++stats_.face_fallbacks;
    return cand[best];
  }

  bool is_interior_cut(std::int32_t p) const {
    const Band_point& bp = band_.points[std::size_t(p)];
    return bp.kind == Point_kind::CUT && bp.parent == no_point && bp.bary[0] > 0 && bp.bary[1] > 0;
  }

  /// Smallest sin^2 of the angles of the fan's non-degenerate triangles.
  double fan_quality(const Face_view& f, std::int32_t T) const {
    double worst = 1;
    const Vec3& pt = band_.position(T);
    for (int m = 0; m < 3; ++m) {
      const std::int32_t c = f.C[m];
      for (int side = 1; side <= 2; ++side) {
        const std::int32_t x = std::int32_t(f.v[(m + side) % 3]);
        if (x == c || c == T || x == T) continue;
        worst = std::min(worst, min_sin2_angle(band_.position(x), band_.position(c), pt));
      }
    }
    return worst;
  }

  /// Chooses the quadruple of band tet t and appends its stencil tetrahedra.
  /// Returns false when no candidate gives a valid cone (then the preferred
  /// candidate is used and the mesh checker will see the bad tetrahedra).
  bool stencil(std::uint32_t t, std::vector<Stencil_tet>& out) {
    const Band_tet& bt = band_.tets[t];
    std::int32_t V[4], C[6], T[4];
    for (int i = 0; i < 4; ++i) V[i] = std::int32_t(bt.v[i]);
    for (int e = 0; e < 6; ++e) C[e] = cut(bt, e);
    for (int l = 0; l < 4; ++l) T[l] = face_point(face_view(bt, l));
    // Carriers of the boundary points, once per tetrahedron.
    for (int e = 0; e < 6; ++e) mC_[e] = carrier(C[e], bt.v, 4);
    for (int l = 0; l < 4; ++l) mT_[l] = carrier(T[l], bt.v, 4);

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

    // The first valid candidate wins when its worst stencil tetrahedron is
    // good; otherwise every valid candidate (and tet-local Steiner points)
    // is scored by its worst dihedral angle and the best one wins. Only a
    // small fraction of band tetrahedra takes the slow path.
    std::int32_t best = no_point;
    double best_quality = -1;
    std::size_t best_index = 0;
    for (std::size_t c = 0; c < cand_.size(); ++c) {
      if (std::find(cand_.begin(), cand_.begin() + std::ptrdiff_t(c), cand_[c]) !=
          cand_.begin() + std::ptrdiff_t(c))
        continue;
      const Vec3& q = band_.position(cand_[c]);
      if (!cone_is_valid(V, C, T, cand_[c], q)) continue;
      const double quality = cone_quality(V, C, T, cand_[c], q);
      if (quality > best_quality) {
        best = cand_[c];
        best_quality = quality;
        best_index = c;
      }
      if (best_quality >= good_enough_sin2_) break;
    }
    Vec3 steiner{0, 0, 0};
    bool use_steiner = false;
    if (best_quality < good_enough_sin2_) {
      // Tet-local Steiner points: the centroid of the distinct boundary
      // points, then of the tetrahedron. Taken only when clearly better.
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
        const std::int32_t fresh =
            std::int32_t(band_.points.size() + (steiner_list_ ? steiner_list_->size() : 0));
        if (!cone_is_valid(V, C, T, fresh, x)) continue;
        const double quality = cone_quality(V, C, T, fresh, x);
        if (best == no_point ||
            degrees_of_sin2(quality) > degrees_of_sin2(best_quality) + steiner_margin_angle) {
          steiner = x;
          use_steiner = true;
          best_quality = quality;
          best = fresh;
        }
      }
    }
    if (use_steiner) {
      Band_point sp;
      sp.pos = steiner;
      sp.kind = Point_kind::STEINER;
      sp.owner = t;
      (steiner_list_ ? *steiner_list_ : band_.points).push_back(sp);
      ++stats_.steiner_points;
    } else if (best != no_point && best_index >= preferred) {
      ++stats_.quad_fallbacks;
    }
    if (best != no_point) {
      emit(V, C, T, best, out);
      return true;
    }
    emit(V, C, T, cand_.front(), out);
    return false;
  }

 private:
  /// Carrier of resolved point p on the simplex with band vertices v[0..n):
  /// bit i is set when p lies on a face of the simplex containing v[i]
  /// (from its barycentric coordinates, so a point clamped onto an edge
  /// counts as on the edge). Points on or near a common sub-simplex are
  /// collinear or coplanar by construction, whatever rounding says.
  unsigned carrier(std::int32_t p, const std::uint32_t* v, int n) const {
    if (std::size_t(p) >= band_.points.size()) return (1u << n) - 1;  // a collected Steiner point
    const Band_point& bp = band_.points[std::size_t(p)];
    auto bit = [&](std::uint32_t x) {
      for (int i = 0; i < n; ++i)
        if (v[i] == x) return 1u << i;
      return 0u;
    };
    switch (bp.kind) {
      case Point_kind::VERTEX:
        return bit(bp.owner);
      case Point_kind::CUT: {
        const Band_edge& e = band_.edges[bp.owner];
        return (bp.bary[0] > 0 ? bit(e.v[0]) : 0u) | (bp.bary[1] > 0 ? bit(e.v[1]) : 0u);
      }
      case Point_kind::TRIPLE: {
        const Band_face& f = band_.faces[bp.owner];
        unsigned m = 0;
        for (int i = 0; i < 3; ++i)
          if (bp.bary[std::size_t(i)] > 0) m |= bit(f.v[i]);
        return m;
      }
      case Point_kind::QUAD: {
        const Band_tet& t = band_.tets[bp.owner];
        unsigned m = 0;
        for (int i = 0; i < 4; ++i)
          if (bp.bary[std::size_t(i)] > 0) m |= bit(t.v[i]);
        return m;
      }
      default:
        return (1u << n) - 1;  // Steiner points are tet-local and interior
    }
  }

  /// Hall's condition for four 4-bit carriers packed in 16 bits, tabulated.
  static bool independent4(unsigned packed) {
    static const std::vector<std::uint8_t> table = [] {
      std::vector<std::uint8_t> t(1u << 16);
      for (unsigned x = 0; x < t.size(); ++x) {
        const unsigned m[4] = {x & 15u, (x >> 4) & 15u, (x >> 8) & 15u, (x >> 12) & 15u};
        t[x] = independent(m, 4) ? 1 : 0;
      }
      return t;
    }();
    return table[packed] != 0;
  }

  static int popcount(unsigned m) {
    int c = 0;
    for (; m; m &= m - 1) ++c;
    return c;
  }

  /// Hall's condition: generic points on these carriers are affinely
  /// independent iff every k of them span at least k simplex vertices.
  static bool independent(const unsigned* m, int n) {
    for (unsigned subset = 1; subset < (1u << n); ++subset) {
      unsigned u = 0;
      int k = 0;
      for (int i = 0; i < n; ++i)
        if (subset & (1u << i)) {
          u |= m[i];
          ++k;
        }
      if (popcount(u) < k) return false;
    }
    return true;
  }

  bool fan_is_valid(const Face_view& f, std::int32_t T) const {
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
      const std::int32_t c = f.C[m];
      const int i = (m + 1) % 3, j = (m + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        const int a = side == 0 ? i : j, b = side == 0 ? j : i;
        const std::int32_t x = V[a];
        if (x == c || c == T || x == T) continue;
        // (a, b, m) is an even permutation of (0,1,2) iff it is a rotation.
        const unsigned m[3] = {carrier(x, f.v, 3), carrier(c, f.v, 3), carrier(T, f.v, 3)};
        if (!independent(m, 3)) return false;
        const bool even = (b == (a + 1) % 3);
        const CGAL::Orientation expected = even ? s0 : CGAL::opposite(s0);
        if (orientation_2(band_.position(x), band_.position(c), pt, drop) != expected) return false;
      }
    }
    return true;
  }

  /// Worst stencil tetrahedron of the cone from q, as min sin^2 of its
  /// dihedral angles.
  double cone_quality(const std::int32_t V[4], const std::int32_t C[6], const std::int32_t T[4],
                      std::int32_t Q, const Vec3& q) const {
    double worst = 1;
    for (const Flag& fl : flags()) {
      const std::int32_t a = V[fl.i], b = C[local_edge(fl.i, fl.j)], c = T[fl.l];
      if (a == b || a == c || b == c || a == Q || b == Q || c == Q) continue;
      worst = std::min(worst, min_sin2_dihedral(band_.position(a), band_.position(b), band_.position(c), q));
    }
    return worst;
  }

  static constexpr double good_enough_angle = 12.0;
  static constexpr double steiner_margin_angle = 2.0;

  bool cone_is_valid(const std::int32_t V[4], const std::int32_t C[6], const std::int32_t T[4],
                     std::int32_t Q, const Vec3& q) const {
    const std::uint32_t tv[4] = {std::uint32_t(V[0]), std::uint32_t(V[1]), std::uint32_t(V[2]),
                                 std::uint32_t(V[3])};
    const unsigned mq = std::size_t(Q) < band_.points.size() ? carrier(Q, tv, 4) : 15u;
    for (const Flag& fl : flags()) {
      const int e = local_edge(fl.i, fl.j);
      const std::int32_t a = V[fl.i], b = C[e], c = T[fl.l];
      if (a == b || a == c || b == c || a == Q || b == Q || c == Q) continue;
      if (!independent4((1u << fl.i) | (mC_[e] << 4) | (mT_[fl.l] << 8) | (mq << 12))) return false;
      const CGAL::Orientation o = orientation_3(band_.position(a), band_.position(b), band_.position(c), q);
      if (o != (fl.odd ? CGAL::NEGATIVE : CGAL::POSITIVE)) return false;
    }
    return true;
  }

  void emit(const std::int32_t V[4], const std::int32_t C[6], const std::int32_t T[4], std::int32_t Q,
            std::vector<Stencil_tet>& out) const {
    const std::uint32_t tv[4] = {std::uint32_t(V[0]), std::uint32_t(V[1]), std::uint32_t(V[2]),
                                 std::uint32_t(V[3])};
    const unsigned mq = carrier(Q, tv, 4);
    for (const Flag& fl : flags()) {
      const std::int32_t a = V[fl.i], b = C[local_edge(fl.i, fl.j)], c = T[fl.l];
      if (a == b || a == c || b == c || a == Q || b == Q || c == Q) continue;
      Stencil_tet st;
      st.p = fl.odd ? std::array<std::int32_t, 4>{b, a, c, Q} : std::array<std::int32_t, 4>{a, b, c, Q};
      st.material_vertex = std::uint32_t(a);
      st.face = fl.l;
      unsigned m[4] = {carrier(st.p[0], tv, 4), carrier(st.p[1], tv, 4), carrier(st.p[2], tv, 4), mq};
      st.on_lattice_face = 0;
      st.lattice_face = {0, 0, 0, 0};
      for (int f = 0; f < 4; ++f) {
        const unsigned u = m[(f + 1) % 4] | m[(f + 2) % 4] | m[(f + 3) % 4];
        if (u != 15u)
          for (int l = 0; l < 4; ++l)
            if (!(u & (1u << l))) {
              st.on_lattice_face |= std::uint8_t(1u << f);
              st.lattice_face[std::size_t(f)] = std::uint8_t(l);
              break;
            }
      }
      out.push_back(st);
    }
  }

  Band_complex& band_;
  Cleaving_statistics& stats_;
  const double good_enough_sin2_ = sin2_of_degrees(good_enough_angle);
  std::vector<std::int32_t> cand_;
  std::vector<Band_point>* steiner_list_ = nullptr;
  unsigned mC_[6] = {}, mT_[4] = {};  // carriers of the current tet's cuts and triples
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_GENERALIZED_STENCIL_H
