// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Interface point computation and the three snap-and-warp phases of
// section 3.8.
//
// Phase 1 (vertices): every lattice vertex violated by interface points on
// its incident edges, faces or tetrahedra snaps them and warps to their
// centre of mass, at most once. The remaining interface points on the warped
// simplices are re-placed with the oracle on the warped geometry; one that
// now violates a vertex snaps to it (a vertex that has not warped yet is
// queued and warps in turn). Unlike a single pass, the work queue also
// catches violations created after a vertex was first visited.
// Phase 2 (edges): triples and quadruples violating an edge snap to the
// edge's cut, wherever it went. Phase 3 (faces): quadruples violating a face
// snap to that face's triple. Phase 1 is serial (its result depends on the
// order of the vertices); phases 2 and 3 run point by point in parallel,
// with the serial loops' result (doc/algorithm.md, section 3.8).
//
// Two safeguards the paper leaves implicit: a vertex on the box boundary
// warps within its boundary plane (edge, corner: not at all) so the mesh
// keeps filling the box, and a warp is shortened when it would leave an
// incident lattice tetrahedron inverted or with a dihedral angle below the
// guard angle (exact orientation predicate); the snapped points then sit at
// the shortened position.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_SNAP_AND_WARP_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_SNAP_AND_WARP_H

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/background_mesh.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/geometry.h>
#include <CGAL/Lattice_cleaving_3/internal/interface_points.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/internal/violations.h>
#include <CGAL/Lattice_cleaving_3/quality.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

template <class Domain, class Background_mesh>
class Snap_and_warp {
 public:
  Snap_and_warp(const Background_mesh& lattice, Band_complex& band, const Interface_oracle<Domain>& oracle,
                const Cleaving_parameters& params, Cleaving_statistics& stats)
      : lattice_(lattice), band_(band), oracle_(oracle), params_(params), stats_(stats) {}

  /// The interface points: numbered serially (cuts, triples, quadruples,
  /// each in record order), then placed kind by kind in parallel. A point
  /// reads only the band vertices and, for a triple without a solution,
  /// the cuts of its face, which the kind before it placed.
  void compute_interface_points() {
    auto& B = band_;
    B.points.reserve(B.points.size() + B.edges.size() + B.faces.size() + B.tets.size() / 8 + 1024);
    std::vector<std::int32_t> cuts, triples, quads;
    for (std::uint32_t e = 0; e < B.edges.size(); ++e) {
      const Band_edge& be = B.edges[e];
      if (B.label(be.v[0]) == B.label(be.v[1])) continue;
      cuts.push_back(B.edges[e].cut = new_point(Point_kind::CUT, e));
    }
    for (std::uint32_t f = 0; f < B.faces.size(); ++f) {
      const Band_face& bf = B.faces[f];
      const Label a = B.label(bf.v[0]), b = B.label(bf.v[1]), c = B.label(bf.v[2]);
      if (a == b || b == c || a == c) continue;
      triples.push_back(B.faces[f].triple = new_point(Point_kind::TRIPLE, f));
    }
    for (std::uint32_t t = 0; t < B.tets.size(); ++t) {
      const Band_tet& bt = B.tets[t];
      bool distinct = true;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (B.label(bt.v[i]) == B.label(bt.v[j])) distinct = false;
      if (!distinct) continue;
      quads.push_back(B.tets[t].quad = new_point(Point_kind::QUAD, t));
    }
    stats_.cuts += cuts.size();
    stats_.triples += triples.size();
    stats_.quadruples += quads.size();
    for (const auto* points : {&cuts, &triples, &quads})
      parallel_chunks(points->size(), 512, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) solve((*points)[i]);
      });
  }

  void vertex_phase() {
    const std::uint32_t nv = std::uint32_t(band_.vertices.size());
    for (std::uint32_t u = 0; u < nv; ++u) {
      process_vertex(u);
      while (!queue_.empty()) {
        const std::uint32_t x = queue_.front();
        queue_.pop_front();
        process_vertex(x);
      }
    }
  }

  /// Phase 2, point by point in parallel. The serial rule (edges in order,
  /// each snapping the root triples and quadruples around it that violate
  /// it to its cut) snaps a point by the first of its simplex's edges, in
  /// edge order, that it violates: a snap changes only the snapped point,
  /// and no cut moves in this phase (the targets are the cuts' roots, fixed
  /// by phase 1). So each point finds that edge itself, with the same result.
  void edge_phase() {
    auto& B = band_;
    std::atomic<std::uint64_t> snaps{0};
    // Among the candidate edges of a point, the first in edge order that
    // `violates(local a, local b)`; no_record if none.
    auto first_violated = [&](const std::uint32_t* v, int n, const std::uint32_t* edges, int ne,
                              auto&& violates) {
      std::uint32_t best = no_record;
      for (int i = 0; i < ne; ++i) {
        const std::uint32_t e = edges[i];
        if (e == no_record || (best != no_record && e > best) || B.edges[e].cut == no_point) continue;
        if (violates(local_index(v, n, B.edges[e].v[0]), local_index(v, n, B.edges[e].v[1]))) best = e;
      }
      return best;
    };
    parallel_chunks(B.faces.size(), 1 << 12, [&](std::size_t fb, std::size_t fe) {
      std::uint64_t n = 0;
      for (std::size_t f = fb; f < fe; ++f) {
        const Band_face& bf = B.faces[f];
        const std::int32_t p = bf.triple;
        if (p == no_point || !B.is_root(p)) continue;
        const std::array<double, 3> bary{B.points[std::size_t(p)].bary[0], B.points[std::size_t(p)].bary[1],
                                         B.points[std::size_t(p)].bary[2]};
        const Ratio_matrix<3> ratios = face_ratios(bf);
        const std::uint32_t e = first_violated(
            bf.v, 3, bf.e, 3, [&](int a, int b) { return violates_edge<3>(bary, ratios, a, b); });
        if (e == no_record) continue;
        snap(p, B.find(B.edges[e].cut));
        ++n;
      }
      snaps += n;
    });
    parallel_chunks(B.tets.size(), 1 << 12, [&](std::size_t tb, std::size_t te) {
      std::uint64_t n = 0;
      for (std::size_t t = tb; t < te; ++t) {
        const Band_tet& bt = B.tets[t];
        const std::int32_t p = bt.quad;
        if (p == no_point || !B.is_root(p)) continue;
        const auto& bary = B.points[std::size_t(p)].bary;
        const Ratio_matrix<4> ratios = tet_ratios(bt);
        const std::uint32_t e = first_violated(
            bt.v, 4, bt.e, 6, [&](int a, int b) { return violates_edge<4>(bary, ratios, a, b); });
        if (e == no_record) continue;
        snap(p, B.find(B.edges[e].cut));
        ++n;
      }
      snaps += n;
    });
    stats_.edge_snaps += snaps;
  }

  /// Phase 3, tetrahedron by tetrahedron in parallel: a quadruple that
  /// violates a face snaps to that face's triple (wherever it went); it
  /// reads only its own point and the triples, which this phase does not
  /// move.
  void face_phase() {
    auto& B = band_;
    std::atomic<std::uint64_t> snaps{0};
    parallel_chunks(B.tets.size(), 1 << 12, [&](std::size_t tb, std::size_t te) {
      std::uint64_t n = 0;
      for (std::size_t t = tb; t < te; ++t) {
        const std::int32_t p = B.tets[t].quad;
        if (p == no_point || !B.is_root(p)) continue;
        const int l = violated_face(B.points[std::size_t(p)].bary, tet_ratios(B.tets[t]));
        if (l < 0) continue;
        const std::int32_t tri = B.faces[B.tets[t].f[l]].triple;
        if (tri == no_point) continue;
        snap(p, B.find(tri));
        ++n;
      }
      snaps += n;
    });
    stats_.face_snaps += snaps;
  }

 private:
  std::int32_t new_point(Point_kind kind, std::uint32_t owner) {
    Band_point p;
    p.kind = kind;
    p.owner = owner;
    band_.points.push_back(p);
    return std::int32_t(band_.points.size() - 1);
  }

  void snap(std::int32_t p, std::int32_t target) { band_.points[std::size_t(p)].parent = band_.find(target); }

  static int local_index(const std::uint32_t* v, int n, std::uint32_t x) {
    for (int i = 0; i < n; ++i)
      if (v[i] == x) return i;
    return -1;
  }

  Ratio_matrix<2> edge_ratios(const Band_edge& e) const {
    const double r = alpha_ratio(e.alpha);
    return {{{0, r}, {r, 0}}};
  }
  Ratio_matrix<3> face_ratios(const Band_face& f) const {
    Ratio_matrix<3> r{};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        if (i != k) r[std::size_t(i)][std::size_t(k)] = alpha_ratio(band_.edges[f.e[3 - i - k]].alpha);
    return r;
  }
  Ratio_matrix<4> tet_ratios(const Band_tet& t) const {
    Ratio_matrix<4> r{};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k)
        if (i != k) r[std::size_t(i)][std::size_t(k)] = alpha_ratio(band_.edges[t.e[local_edge(i, k)]].alpha);
    return r;
  }

  const Vec3& vpos(std::uint32_t v) const { return band_.points[v].pos; }
  int vlabel(std::uint32_t v) const { return int(band_.vertices[v].label); }

  /// (Re)places interface point p on its simplex with the current vertex
  /// positions, and updates its position.
  void solve(std::int32_t p) {
    auto& B = band_;
    Band_point& bp = B.points[std::size_t(p)];
    if (bp.kind == Point_kind::CUT) {
      const Band_edge& e = B.edges[bp.owner];
      const double s = oracle_.cut_parameter(vpos(e.v[0]), vpos(e.v[1]), vlabel(e.v[0]), vlabel(e.v[1]));
      bp.bary = {1 - s, s, 0, 0};
    } else if (bp.kind == Point_kind::TRIPLE) {
      const Band_face& f = B.faces[bp.owner];
      std::array<Vec3, 3> x{vpos(f.v[0]), vpos(f.v[1]), vpos(f.v[2])};
      std::array<int, 3> l{vlabel(f.v[0]), vlabel(f.v[1]), vlabel(f.v[2])};
      std::array<double, 3> b{};
      if (!oracle_.template junction<3>(x, l, b)) {
        // Singular system: the centre of the three cuts.
        b = {0, 0, 0};
        for (int m = 0; m < 3; ++m) {
          const Band_edge& e = B.edges[f.e[m]];
          const auto& cb = B.points[std::size_t(e.cut)].bary;
          b[std::size_t(local_index(f.v, 3, e.v[0]))] += cb[0] / 3;
          b[std::size_t(local_index(f.v, 3, e.v[1]))] += cb[1] / 3;
        }
      }
      clamp_barycentric(b);
      bp.bary = {b[0], b[1], b[2], 0};
    } else if (bp.kind == Point_kind::QUAD) {
      const Band_tet& t = B.tets[bp.owner];
      std::array<Vec3, 4> x{vpos(t.v[0]), vpos(t.v[1]), vpos(t.v[2]), vpos(t.v[3])};
      std::array<int, 4> l{vlabel(t.v[0]), vlabel(t.v[1]), vlabel(t.v[2]), vlabel(t.v[3])};
      std::array<double, 4> b{};
      if (!oracle_.template junction<4>(x, l, b)) b = {0.25, 0.25, 0.25, 0.25};
      clamp_barycentric(b);
      bp.bary = b;
    }
    update_position(p);
  }

  void update_position(std::int32_t p) {
    auto& B = band_;
    Band_point& bp = B.points[std::size_t(p)];
    const std::uint32_t* v = nullptr;
    int n = 0;
    if (bp.kind == Point_kind::CUT) {
      v = B.edges[bp.owner].v;
      n = 2;
    } else if (bp.kind == Point_kind::TRIPLE) {
      v = B.faces[bp.owner].v;
      n = 3;
    } else if (bp.kind == Point_kind::QUAD) {
      v = B.tets[bp.owner].v;
      n = 4;
    } else {
      return;
    }
    Vec3 x{0, 0, 0};
    for (int i = 0; i < n; ++i) x = x + bp.bary[std::size_t(i)] * vpos(v[i]);
    // A point on a simplex lying in a box plane (or any axis plane) keeps
    // that coordinate exactly: boundary faces must stay exactly on the box.
    for (std::size_t a = 0; a < 3; ++a) {
      bool same = true;
      for (int i = 1; i < n && same; ++i) same = vpos(v[i])[a] == vpos(v[0])[a];
      if (same) x[a] = vpos(v[0])[a];
    }
    bp.pos = x;
  }

  /// The band vertex that root point p violates, or -1.
  std::int64_t violated_band_vertex(std::int32_t p) const {
    const auto& B = band_;
    const Band_point& bp = B.points[std::size_t(p)];
    if (bp.kind == Point_kind::CUT) {
      const Band_edge& e = B.edges[bp.owner];
      const int i = violated_vertex<2>({bp.bary[0], bp.bary[1]}, edge_ratios(e));
      return i < 0 ? -1 : std::int64_t(e.v[i]);
    }
    if (bp.kind == Point_kind::TRIPLE) {
      const Band_face& f = B.faces[bp.owner];
      const int i = violated_vertex<3>({bp.bary[0], bp.bary[1], bp.bary[2]}, face_ratios(f));
      return i < 0 ? -1 : std::int64_t(f.v[i]);
    }
    if (bp.kind == Point_kind::QUAD) {
      const Band_tet& t = B.tets[bp.owner];
      const int i = violated_vertex<4>(bp.bary, tet_ratios(t));
      return i < 0 ? -1 : std::int64_t(t.v[i]);
    }
    return -1;
  }

  template <class F>
  void for_each_incident_point(std::uint32_t u, F&& f) {
    auto& B = band_;
    for (const std::uint32_t* e = B.vertex_edges.begin(u); e != B.vertex_edges.end(u); ++e) {
      const std::int32_t p = B.edges[*e].cut;
      if (p != no_point && B.is_root(p)) f(p);
    }
    for (const std::uint32_t* fa = B.vertex_faces.begin(u); fa != B.vertex_faces.end(u); ++fa) {
      const std::int32_t p = B.faces[*fa].triple;
      if (p != no_point && B.is_root(p)) f(p);
    }
    for (const std::uint32_t* t = B.vertex_tets.begin(u); t != B.vertex_tets.end(u); ++t) {
      const std::int32_t p = B.tets[*t].quad;
      if (p != no_point && B.is_root(p)) f(p);
    }
  }

  void process_vertex(std::uint32_t u) {
    auto& B = band_;
    if (B.vertices[u].warped) return;
    violators_.clear();
    for_each_incident_point(u, [&](std::int32_t p) {
      if (violated_band_vertex(p) == std::int64_t(u)) violators_.push_back(p);
    });
    if (violators_.empty()) return;

    Vec3 target{0, 0, 0};
    for (std::int32_t p : violators_) target = target + B.points[std::size_t(p)].pos;
    target = (1.0 / double(violators_.size())) * target;
    const Vec3 origin = B.vertices[u].original;
    for (int a = 0; a < 3; ++a)
      if (B.vertices[u].fixed_axes & (1u << a)) target[std::size_t(a)] = origin[std::size_t(a)];

    Vec3 accepted = origin;
    bool moved = false;
    for (double scale : {1.0, 0.5, 0.25}) {
      const Vec3 candidate = origin + scale * (target - origin);
      if (warp_is_safe(u, candidate)) {
        accepted = candidate;
        moved = true;
        if (scale < 1) ++stats_.shortened_warps;
        break;
      }
    }
    if (!moved) ++stats_.refused_warps;
    B.points[u].pos = accepted;
    B.vertices[u].warped = true;
    ++stats_.warps;
    for (std::int32_t p : violators_) {
      snap(p, std::int32_t(u));
      ++stats_.vertex_snaps;
    }
    // Re-place what is left on the warped simplices; snap what now violates.
    moved_.clear();
    for_each_incident_point(u, [&](std::int32_t p) { moved_.push_back(p); });
    for (std::int32_t p : moved_) solve(p);
    for (std::int32_t p : moved_) {
      const std::int64_t x = violated_band_vertex(p);
      if (x < 0) continue;
      if (B.vertices[std::size_t(x)].warped) {
        snap(p, std::int32_t(x));
        ++stats_.vertex_snaps;
      } else {
        queue_.push_back(std::uint32_t(x));
      }
    }
  }

  Vec3 current_position(Vertex_id v) const {
    const std::int64_t b = band_.band_vertex(v);
    if (b >= 0) return band_.points[std::size_t(b)].pos;
    return lattice_.position(v);
  }

  /// Every background tetrahedron around u stays positively oriented, with
  /// a minimum dihedral angle above the guard, when u moves to x.
  bool warp_is_safe(std::uint32_t u, const Vec3& x) {
    incident_.clear();
    const Vertex_id uid = band_.vertices[u].id;
    lattice_.incident_tetrahedra(uid, incident_);
    for (Tet_id t : incident_) {
      const auto tv = lattice_.tetrahedron(t);
      std::array<Vec3, 4> p;
      for (int i = 0; i < 4; ++i)
        p[std::size_t(i)] = tv[std::size_t(i)] == uid ? x : current_position(tv[std::size_t(i)]);
      if (orientation_3(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE) return false;
      if (guard_sin2_ > 0 && min_sin2_dihedral(p[0], p[1], p[2], p[3]) < guard_sin2_) return false;
    }
    return true;
  }

  const Background_mesh& lattice_;
  Band_complex& band_;
  const Interface_oracle<Domain>& oracle_;
  const Cleaving_parameters& params_;
  Cleaving_statistics& stats_;
  std::deque<std::uint32_t> queue_;
  std::vector<std::int32_t> violators_, moved_;
  std::vector<Tet_id> incident_;
  // sin^2 of the guard angle: min(theta, 180 - theta) >= guard for all six
  // dihedral angles iff min sin^2 >= this (no atan2 on the hot path).
  const double guard_sin2_ = std::pow(std::sin(params_.warp_guard_angle_ * 3.14159265358979323846 / 180), 2);
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_SNAP_AND_WARP_H
