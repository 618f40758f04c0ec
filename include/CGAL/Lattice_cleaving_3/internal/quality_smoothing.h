// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The engine of improve_quality() (doc/quality.md): constrained,
// optimisation-based vertex smoothing of a Cleaved_mesh_3 that never changes
// the interface triangles and accepts a vertex move only when every
// tetrahedron around the vertex stays positively oriented under the exact
// orientation predicate of EPICK; then 2-3 / 3-2 flips inside one material
// (new tetrahedra positive under the same predicate) and smoothing again.
//
// Vertex classes (from the labels of the incident tetrahedra and the box):
//  - free: all incident tetrahedra of one material, not on the box: moves in
//    3D (the union of its star is unchanged, so no volume changes);
//  - box face / box edge: one material, on one (two) box planes: slides in
//    that plane (along that line), the box coordinates kept exactly;
//  - interface: two materials whose interface faces around the vertex form
//    one disk, not on the box: slides on the interface, i.e. every candidate
//    position is projected onto the current interface fan; the volume this
//    sweeps is charged to a per-material budget;
//  - fixed: box corners, triple lines and quadruple points (three or more
//    materials), interface vertices on the box, and anything non-manifold.
//
// Threads: the vertex visits are serial (each move changes the stars of its
// neighbours), but the loops over the whole mesh (the copy of the points,
// the screen of every tetrahedron, the material volumes, the incidence from
// 8 threads on, the final write) run with internal::parallel_chunks at fixed
// grains, their per-chunk results merged in chunk order: the same result,
// bit for bit, on any number of threads. They are most of the time of a
// pass with few bad tetrahedra (the sliver pass at the end of every mesh).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_QUALITY_SMOOTHING_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_QUALITY_SMOOTHING_H

#include <CGAL/Bbox_3.h>
#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Lattice_cleaving_3/Quality_options.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/internal/tetrahedron_incidence.h>
#include <CGAL/Lattice_cleaving_3/mesh_faces.h>
#include <CGAL/Lattice_cleaving_3/quality.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

using Q_vec = std::array<double, 3>;

inline Q_vec q_add(const Q_vec& a, const Q_vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Q_vec q_scale(const Q_vec& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double q_norm(const Q_vec& a) { return std::sqrt(dot(a, a)); }

/// Signed volume of (a, b, c, d), positive for a positively oriented tetrahedron.
inline double q_volume(const Q_vec& a, const Q_vec& b, const Q_vec& c, const Q_vec& d) {
  return dot(cross(sub(b, a), sub(c, a)), sub(d, a)) / 6.0;
}

/// Closest point to p on the triangle (a, b, c) (Ericson, Real-Time Collision
/// Detection, 5.1.5).
inline Q_vec closest_point_on_triangle(const Q_vec& p, const Q_vec& a, const Q_vec& b, const Q_vec& c) {
  const Q_vec ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Q_vec bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return q_add(a, q_scale(ab, d1 / (d1 - d3)));
  const Q_vec cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return q_add(a, q_scale(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return q_add(b, q_scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return q_add(a, q_add(q_scale(ab, v), q_scale(ac, w)));
}

/// Scores of a set of tetrahedra: the smallest and largest dihedral angle
/// and the worst "badness-free" angle value g (see Quality_smoother::g()).
struct Star_score {
  double g = std::numeric_limits<double>::infinity();
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  std::uint32_t worst_tet = 0;  ///< position in the star of the worst angle
  int worst_edge = 0;
  double g2 = std::numeric_limits<double>::infinity();  ///< second worst (another tet or edge)
  std::uint32_t second_tet = 0;
  int second_edge = -1;
  std::uint32_t bad = 0;  ///< tetrahedra with an angle outside the targets
};

enum class Vertex_class : std::int8_t {
  unknown = -1,
  fixed = 0,
  free = 1,
  box_face = 2,
  box_edge = 3,
  interface = 4,
  curve = 5,
  feature = 6
};

template <class K>
class Quality_smoother {
 public:
  using Mesh = Cleaved_mesh_3<K>;
  using Index = std::uint32_t;
  using Epoint = CGAL::Epick::Point_3;

  /// `s` checked by check_quality_options(); `box` the domain box.
  Quality_smoother(Mesh& mesh, const Quality_options& s, const CGAL::Bbox_3& box)
      : mesh_(mesh), s_(s), box_(box) {
    set_targets(s_.min_dihedral_target, s_.max_dihedral_target);
  }

  void set_targets(double lo, double hi) {
    s_.min_dihedral_target = lo;
    s_.max_dihedral_target = hi;
    // g(angle) = min(angle, c (180 - angle)): both kinds of bad angle on one
    // scale, so that min_target and max_target map to the same value.
    c_ = s_.min_dihedral_target / std::max(1e-9, 180.0 - s_.max_dihedral_target);
    g_target_ = s_.min_dihedral_target;
    constexpr double deg = 3.14159265358979323846 / 180.0;
    cos_min_target_ = std::cos(s_.min_dihedral_target * deg);
    cos_max_target_ = std::cos(s_.max_dihedral_target * deg);
  }

  Quality_statistics run() {
    Quality_statistics r;
    const std::size_t nv = mesh_.points.size(), nt = mesh_.tetrahedra.size();
    if (nt == 0) return r;
    p_.resize(nv);
    parallel_chunks(nv, vertex_grain, [&](std::size_t b, std::size_t e) {
      for (std::size_t v = b; v < e; ++v) p_[v] = to_double_point(mesh_.points[v]);
    });
    box_lo_ = {box_.xmin(), box_.ymin(), box_.zmin()};
    box_hi_ = {box_.xmax(), box_.ymax(), box_.zmax()};
    r.volume_before = material_volumes();
    for (const auto& mv : r.volume_before) {
      budget_[mv.first] = s_.max_relative_volume_change * std::abs(mv.second);
      used_[mv.first] = 0;
    }
    tet_g_.resize(nt);
    screen_all(&r.dihedral_min_before, &r.dihedral_max_before, &r.bad_tetrahedra_before);
    if (r.bad_tetrahedra_before == 0) {
      r.dihedral_min_after = r.dihedral_min_before, r.dihedral_max_after = r.dihedral_max_before;
      r.volume_after = r.volume_before;
      r.volume_budget = budget_;
      return r;
    }
    // The floor of the budgets: volume_budget_floor cubed mean interface
    // edges of the material (only a pass that has work needs it).
    if (s_.volume_budget_floor > 0 && s_.max_relative_volume_change > 0)
      for (const auto& h : interface_edge_means()) {
        const auto b = budget_.find(h.first);
        if (b != budget_.end())
          b->second = std::max(b->second, s_.volume_budget_floor * h.second * h.second * h.second);
      }
    r.volume_budget = budget_;
    // The global extremes never get worse.
    min_guard_ = r.dihedral_min_before;
    max_guard_ = r.dihedral_max_before;
    std::vector<char> moved(nv, 0);
    visit_budget_ = s_.max_visits_per_tetrahedron > 0
                        ? std::max(1000.0, s_.max_visits_per_tetrahedron * double(nt))
                        : std::numeric_limits<double>::infinity();
    // The worst first: stages at targets [10, 165] and then [15, 165] (those
    // looser than the given ones), each with a cheap, small set of bad
    // tetrahedra, then the given targets. The stages end in different local
    // optima: [10, 165] alone reaches the maximum target where [15, 165]
    // does not, [15, 165] raises the minimum further.
    const double lo = s_.min_dihedral_target, hi = s_.max_dihedral_target;
    for (const double stage_lo : {10.0, 15.0}) {
      constexpr double stage_hi = 165.0;
      if (!(lo > stage_lo || hi < stage_hi)) continue;
      double a, b;
      std::size_t n;
      set_targets(std::min(lo, stage_lo), std::max(hi, stage_hi));
      screen_all(&a, &b, &n);
      if (n > 0) smooth(&r, &moved, s_.max_passes);
      set_targets(lo, hi);
      screen_all(&a, &b, &n);
      // What a stage reached is not given back.
      min_guard_ = std::max(min_guard_, a);
      max_guard_ = std::min(max_guard_, b);
    }
    smooth(&r, &moved, s_.max_passes);
    if (s_.flips) {
      flip(&r);
      // The connectivity changed: smooth the new stars too.
      if (r.flips > 0) smooth(&r, &moved, s_.max_passes);
    }

    // The moved vertices back into the mesh (disjoint writes; the count is
    // an integer sum, exact in any order).
    std::atomic<std::size_t> vertices_moved{0};
    parallel_chunks(nv, vertex_grain, [&](std::size_t b, std::size_t e) {
      std::size_t n = 0;
      for (std::size_t v = b; v < e; ++v)
        if (moved[v]) {
          ++n;
          mesh_.points[v] = typename Mesh::Point_3(p_[v][0], p_[v][1], p_[v][2]);
        }
      vertices_moved.fetch_add(n, std::memory_order_relaxed);
    });
    r.vertices_moved = vertices_moved.load(std::memory_order_relaxed);
    screen_all(&r.dihedral_min_after, &r.dihedral_max_after, &r.bad_tetrahedra_after);
    r.volume_after = material_volumes();
    for (const auto& mv : r.volume_before) {
      const double v0 = std::abs(mv.second);
      if (v0 > 0) {
        r.max_relative_volume_change =
            std::max(r.max_relative_volume_change, std::abs(r.volume_after[mv.first] - mv.second) / v0);
        r.max_relative_swept_volume = std::max(r.max_relative_swept_volume, used_[mv.first] / v0);
      }
    }
    return r;
  }

  /// Smoothing passes over the vertices of the bad tetrahedra (incidence
  /// rebuilt when the tetrahedra changed: smoothing moves only points, so
  /// the stages share one build until a flip).
  void smooth(Quality_statistics* r, std::vector<char>* moved, unsigned passes) {
    const std::size_t nv = p_.size(), nt = mesh_.tetrahedra.size();
    if (!incidence_current_) build_incidence();
    classes_.assign(nv, Vertex_class::unknown);
    touched_.assign(nv, 0);
    settled_.assign(nv, 0);
    // The tetrahedra that can be bad: the bad ones now and every one whose
    // score is recomputed later (optimise_vertex() adds them), so that a
    // pass costs nothing per good tetrahedron of the mesh.
    watched_.assign(nt, 0);
    watch_ =
        parallel_gather<Index>(nt, tet_grain, [&](std::size_t b, std::size_t e, std::vector<Index>& out) {
          for (std::size_t t = b; t < e; ++t)
            if (tet_g_[t] < g_target_) out.push_back(Index(t)), watched_[t] = 1;
        });
    for (unsigned pass = 0; pass < passes; ++pass) {
      // Vertices of the bad tetrahedra, worst first (ties by index: the
      // order, and so the result, is fixed).
      std::vector<std::pair<float, Index>> queue;
      for (Index t : watch_)
        if (tet_g_[t] < g_target_)
          for (Index v : mesh_.tetrahedra[t]) queue.emplace_back(tet_g_[t], v);
      // Each vertex once, with its worst tetrahedron.
      std::sort(queue.begin(), queue.end(), [](const auto& a, const auto& b) {
        return std::tie(a.second, a.first) < std::tie(b.second, b.first);
      });
      queue.erase(std::unique(queue.begin(), queue.end(),
                              [](const auto& a, const auto& b) { return a.second == b.second; }),
                  queue.end());
      // Worst first; with budget_aware_moves, among the vertices of equally
      // bad tetrahedra those of fewer materials first (one material sweeps
      // nothing, two slide on a surface, three or more sweep several
      // sheets), then by index.
      std::vector<std::tuple<float, std::size_t, Index>> order;
      order.reserve(queue.size());
      for (const auto& item : queue)
        order.emplace_back(item.first, s_.budget_aware_moves ? sweep_rank(item.second) : 0, item.second);
      std::sort(order.begin(), order.end());
      std::size_t accepted = 0;
      for (const auto& item : order) {
        const Index v = std::get<2>(item);
        // A vertex whose last visit ended without a possible move, and whose
        // star has not changed since, would fail again (the volume budgets
        // only shrink): skip it. This changes nothing in the result.
        if (settled_[v] != 0 && touched_[v] <= settled_[v]) continue;
        if (double(r->visits) >= visit_budget_) {
          r->work_limit_reached = true;
          r->moves += accepted;  // the moves of this unfinished pass count too
          return;
        }
        ++r->visits;
        const int m = optimise_vertex(v);
        if (m < 0) {
          ++r->fixed_visits;
          continue;
        }
        if (m > 0) {
          accepted += std::size_t(m);
          (*moved)[v] = 1;
        }
      }
      ++r->passes;
      r->moves += accepted;
      if (accepted == 0) break;
    }
  }

  // ---- Flips inside one material (2-3 and 3-2), guarded by exact orientation.

  /// The live tetrahedra around v (incidence of the last build, updated by
  /// the flips).
  std::vector<Index> around(Index v) const {
    std::vector<Index> out;
    auto it = overlay_.find(v);
    if (it != overlay_.end()) {
      out = it->second;
    } else {
      for (std::size_t i = offsets_[v]; i < offsets_[v + 1]; ++i) out.push_back(incident_[i]);
    }
    return out;
  }

  bool has_vertex(Index t, Index v) const {
    const auto& c = mesh_.tetrahedra[t];
    return c[0] == v || c[1] == v || c[2] == v || c[3] == v;
  }

  CGAL::Orientation orient(Index a, Index b, Index c, Index d) const {
    auto P = [&](Index v) { return Epoint(p_[v][0], p_[v][1], p_[v][2]); };
    return CGAL::orientation(P(a), P(b), P(c), P(d));
  }

  struct Tet_quality {
    double g = std::numeric_limits<double>::infinity();
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
    int bad = 0;
  };

  void add_quality(const std::array<Index, 4>& c, Tet_quality* q) const {
    const auto a = dihedral_angles(p_[c[0]], p_[c[1]], p_[c[2]], p_[c[3]]);
    double w = std::numeric_limits<double>::infinity();
    for (double x : a) {
      w = std::min(w, g(x));
      q->min = std::min(q->min, x);
      q->max = std::max(q->max, x);
    }
    q->g = std::min(q->g, w);
    q->bad += w < g_target_ ? 1 : 0;
  }

  /// Replaces the tetrahedra `old` by `fresh` (all of material m) when that
  /// raises the worst g, adds no bad tetrahedron and keeps the extremes.
  bool try_replace(const std::vector<Index>& old, const std::vector<std::array<Index, 4>>& fresh, int m) {
    Tet_quality before, after;
    for (Index t : old) add_quality(mesh_.tetrahedra[t], &before);
    for (const auto& c : fresh) {
      if (orient(c[0], c[1], c[2], c[3]) != CGAL::POSITIVE) return false;
      add_quality(c, &after);
    }
    if (!(after.g > before.g + 1e-9) || after.bad > before.bad) return false;
    if (after.min < min_guard_ || after.max > max_guard_) return false;
    std::vector<Index> added;
    for (const auto& c : fresh) {
      added.push_back(Index(mesh_.tetrahedra.size()));
      mesh_.tetrahedra.push_back(c);
      mesh_.materials.push_back(m);
      dead_.push_back(0);
      tet_g_.push_back(tet_score(added.back()));
    }
    std::vector<Index> touched;
    for (Index t : old) {
      dead_[t] = 1;
      for (Index v : mesh_.tetrahedra[t]) touched.push_back(v);
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (Index v : touched) {
      std::vector<Index> list;
      for (Index t : around(v))
        if (!dead_[t]) list.push_back(t);
      for (Index t : added)
        if (has_vertex(t, v)) list.push_back(t);
      overlay_[v] = std::move(list);
    }
    return true;
  }

  /// 2-3 flip of the face of t opposite its vertex f.
  bool flip23(Index t, int f) {
    const auto c = mesh_.tetrahedra[t];
    const auto face = tetrahedron_face({c[0], c[1], c[2], c[3]}, f);  // normal out of t
    const Index d = c[std::size_t(f)];
    Index u = Index(-1);
    for (Index x : around(face[0]))
      if (x != t && !dead_[x] && has_vertex(x, face[1]) && has_vertex(x, face[2])) u = x;
    if (u == Index(-1) || mesh_.materials[u] != mesh_.materials[t]) return false;
    Index e = 0;
    for (Index v : mesh_.tetrahedra[u])
      if (v != face[0] && v != face[1] && v != face[2]) e = v;
    const std::vector<std::array<Index, 4>> fresh = {
        {face[0], face[1], d, e}, {face[1], face[2], d, e}, {face[2], face[0], d, e}};
    return try_replace({t, u}, fresh, mesh_.materials[t]);
  }

  /// 3-2 flip of the edge (a, b) of t, when exactly three tetrahedra of t's
  /// material surround it.
  bool flip32(Index t, Index a, Index b) {
    std::vector<Index> ring;
    for (Index x : around(a))
      if (!dead_[x] && has_vertex(x, b)) ring.push_back(x);
    if (ring.size() != 3) return false;
    std::vector<Index> others;
    for (Index x : ring) {
      if (mesh_.materials[x] != mesh_.materials[t]) return false;
      for (Index v : mesh_.tetrahedra[x])
        if (v != a && v != b) others.push_back(v);
    }
    std::sort(others.begin(), others.end());
    // A closed ring: three vertices, each in two of the tetrahedra.
    if (others.size() != 6 || others[0] != others[1] || others[2] != others[3] || others[4] != others[5] ||
        others[1] == others[2] || others[3] == others[4])
      return false;
    Index x = others[0], y = others[2], z = others[4];
    const CGAL::Orientation o = orient(x, y, z, a);
    if (o == CGAL::COPLANAR) return false;
    if (o == CGAL::NEGATIVE) std::swap(x, y);
    const std::vector<std::array<Index, 4>> fresh = {{x, y, z, a}, {y, x, z, b}};
    return try_replace(ring, fresh, mesh_.materials[t]);
  }

  /// One sweep of flips over the bad tetrahedra, worst first, then the
  /// removal of the replaced tetrahedra (the order of the others is kept).
  void flip(Quality_statistics* r) {
    const std::size_t nt = mesh_.tetrahedra.size();
    // (The incidence of the last smoothing is current: smoothing does not
    // change the tetrahedra.)
    overlay_.clear();
    dead_.assign(nt, 0);
    std::vector<std::pair<float, Index>> queue;
    for (std::size_t t = 0; t < nt; ++t)
      if (tet_g_[t] < g_target_) queue.emplace_back(tet_g_[t], Index(t));
    std::sort(queue.begin(), queue.end());
    for (const auto& item : queue) {
      const Index t = item.second;
      if (dead_[t]) continue;
      bool done = false;
      for (int e = 0; e < 6 && !done; ++e) {
        const auto& te = tetrahedron_edges[std::size_t(e)];
        done = flip32(t, mesh_.tetrahedra[t][std::size_t(te[0])], mesh_.tetrahedra[t][std::size_t(te[1])]);
      }
      for (int f = 0; f < 4 && !done; ++f) done = flip23(t, f);
      if (done) ++r->flips;
    }
    if (r->flips == 0) return;
    incidence_current_ = false;  // the tetrahedra are renumbered below
    std::size_t k = 0;
    for (std::size_t t = 0; t < mesh_.tetrahedra.size(); ++t) {
      if (dead_[t]) continue;
      mesh_.tetrahedra[k] = mesh_.tetrahedra[t];
      mesh_.materials[k] = mesh_.materials[t];
      tet_g_[k] = tet_g_[t];
      ++k;
    }
    mesh_.tetrahedra.resize(k);
    mesh_.materials.resize(k);
    tet_g_.resize(k);
    overlay_.clear();
    dead_.clear();
  }

 private:
  double g(double angle) const { return std::min(angle, c_ * (180.0 - angle)); }

  /// Per material, the mean edge length of its interface triangles (boundary
  /// triangles of the box excluded), over the triangles of the mesh in
  /// their order (serial: the same sum on any number of threads).
  std::map<int, double> interface_edge_means() const {
    std::map<int, std::pair<double, std::size_t>> sum;
    const auto outside = Mesh::outside_material;
    for (std::size_t i = 0; i < mesh_.triangles.size() && i < mesh_.triangle_materials.size(); ++i) {
      const auto& pair = mesh_.triangle_materials[i];
      if (pair[0] == outside || pair[1] == outside) continue;
      const auto& t = mesh_.triangles[i];
      if (t[0] >= p_.size() || t[1] >= p_.size() || t[2] >= p_.size()) continue;
      const double l =
          q_norm(sub(p_[t[0]], p_[t[1]])) + q_norm(sub(p_[t[1]], p_[t[2]])) + q_norm(sub(p_[t[2]], p_[t[0]]));
      for (int m : pair) {
        auto& x = sum[m];
        x.first += l, x.second += 3;
      }
    }
    std::map<int, double> mean;
    for (const auto& x : sum)
      mean.emplace_hint(mean.end(), x.first, x.second.first / double(x.second.second));
    return mean;
  }

  /// How much volume a move of v tends to sweep, by its class: 0 for the
  /// vertices inside one material (nothing), 1 on an interface (a surface
  /// it slides on), 2 on a curve (it slides along it, several sheets), 3
  /// for the other vertices of several materials (they leave their sheets),
  /// 4 for the vertices that may not move.
  std::size_t sweep_rank(Index v) {
    if (!make_star(v, &rank_star_)) return 4;
    switch (rank_star_.cls) {
      case Vertex_class::interface:
        return 1;
      case Vertex_class::curve:
        return 2;
      case Vertex_class::feature:
        return 3;
      default:
        return 0;
    }
  }

  /// CSR incidence, vertex -> tetrahedra in increasing tetrahedron order
  /// (tetrahedron_incidence.h).
  void build_incidence() {
    incidence_current_ = true;
    tetrahedron_incidence(p_.size(), mesh_.tetrahedra, offsets_, incident_);
  }

  /// The signed volume of every material. A floating sum depends on its
  /// order, so the order is fixed by the grain, not by the threads: each
  /// chunk sums its tetrahedra in index order into a small table of its
  /// labels (sorted), then the chunks' sums are added per label in chunk
  /// order, through a dense id of the label. (One chunk gives the serial
  /// loop's sum; more chunks may differ from it in the last bits.)
  std::map<int, double> material_volumes() const {
    const std::size_t nt = mesh_.tetrahedra.size();
    using Sums = std::vector<std::pair<int, double>>;  // (label, volume), sorted by label
    std::vector<Sums> parts(number_of_chunks(nt, tet_grain));
    parallel_chunks(nt, tet_grain, [&](std::size_t b, std::size_t e) {
      Sums& sums = parts[b / tet_grain];
      std::size_t slot = 0;  // that of the previous tetrahedron's label: neighbours mostly share it
      for (std::size_t t = b; t < e; ++t) {
        const int m = mesh_.materials[t];
        if (slot >= sums.size() || sums[slot].first != m) {
          const auto it =
              std::lower_bound(sums.begin(), sums.end(), m, [](const auto& x, int l) { return x.first < l; });
          slot = std::size_t(it - sums.begin());
          if (it == sums.end() || it->first != m) sums.insert(it, {m, 0.0});
        }
        const auto& c = mesh_.tetrahedra[t];
        sums[slot].second += q_volume(p_[c[0]], p_[c[1]], p_[c[2]], p_[c[3]]);
      }
    });
    std::vector<int> labels;
    for (const Sums& sums : parts)
      for (const auto& x : sums) labels.push_back(x.first);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    std::vector<double> total(labels.size(), 0.0);
    for (const Sums& sums : parts)  // chunk order
      for (const auto& x : sums)
        total[std::size_t(std::lower_bound(labels.begin(), labels.end(), x.first) - labels.begin())] +=
            x.second;
    std::map<int, double> vol;
    for (std::size_t i = 0; i < labels.size(); ++i) vol.emplace_hint(vol.end(), labels[i], total[i]);
    return vol;
  }

  /// Exact dihedral angles (the checker's formula) of tetrahedron t with
  /// vertex v at q.
  std::array<double, 6> angles(Index t, Index v, const Q_vec& q) const {
    const auto& c = mesh_.tetrahedra[t];
    std::array<const Q_vec*, 4> x;
    for (int i = 0; i < 4; ++i) x[std::size_t(i)] = c[std::size_t(i)] == v ? &q : &p_[c[std::size_t(i)]];
    return dihedral_angles(*x[0], *x[1], *x[2], *x[3]);
  }

  double edge_angle(Index t, int e, Index v, const Q_vec& q) const {
    const auto& c = mesh_.tetrahedra[t];
    std::array<const Q_vec*, 4> x;
    for (int i = 0; i < 4; ++i) x[std::size_t(i)] = c[std::size_t(i)] == v ? &q : &p_[c[std::size_t(i)]];
    const auto& ed = tetrahedron_edges[std::size_t(e)];
    return dihedral_angle(*x[std::size_t(ed[0])], *x[std::size_t(ed[1])], *x[std::size_t(ed[2])],
                          *x[std::size_t(ed[3])]);
  }

  float tet_score(Index t) const {
    const auto& c = mesh_.tetrahedra[t];
    const auto a = dihedral_angles(p_[c[0]], p_[c[1]], p_[c[2]], p_[c[3]]);
    double w = std::numeric_limits<double>::infinity();
    for (double x : a) w = std::min(w, g(x));
    return float(w);
  }

  /// Screens every tetrahedron with the cheap face-normal cosines, computes
  /// the checker's angles for the ones near or beyond the targets, fills
  /// tet_g_ (infinity for good tetrahedra) and the global extremes.
  void screen_all(double* mn, double* mx, std::size_t* bad) {
    const std::size_t nt = mesh_.tetrahedra.size();
    constexpr double deg = 3.14159265358979323846 / 180.0;
    // A margin of 0.5 degree around the targets: the cosine screen and the
    // checker's atan2 formula agree to far better than that.
    const double cos_lo = std::cos((s_.min_dihedral_target + 0.5) * deg);
    const double cos_hi = std::cos((s_.max_dihedral_target - 0.5) * deg);
    constexpr double inf = std::numeric_limits<double>::infinity();
    // What a chunk finds; merged in chunk order below, the result is the
    // serial loop's (exact: integer counts, min / max, first index on ties).
    struct Part {
      double best_small = -2, best_large = 2;  // largest cos (smallest angle), smallest cos
      std::size_t t_small = 0, t_large = 0;
      std::size_t bad = 0;
      double lo = inf, hi = -inf;  // checker's angles of the flagged tetrahedra
    };
    std::vector<Part> parts(number_of_chunks(nt, tet_grain));
    parallel_chunks(nt, tet_grain, [&](std::size_t b, std::size_t e) {
      Part& part = parts[b / tet_grain];
      for (std::size_t t = b; t < e; ++t) {
        const auto& c = mesh_.tetrahedra[t];
        const Q_vec &a = p_[c[0]], &pb = p_[c[1]], &d = p_[c[2]], &pe = p_[c[3]];
        // Outward face normals (up to a common sign).
        std::array<Q_vec, 4> n = {cross(sub(d, pb), sub(pe, pb)), cross(sub(pe, a), sub(d, a)),
                                  cross(sub(pb, a), sub(pe, a)), cross(sub(d, a), sub(pb, a))};
        std::array<double, 4> len;
        for (std::size_t i = 0; i < 4; ++i) len[i] = q_norm(n[i]);
        double cmax = -2, cmin = 2;
        for (std::size_t i = 0; i < 4; ++i)
          for (std::size_t j = i + 1; j < 4; ++j) {
            const double l = len[i] * len[j];
            const double cs = l > 0 ? -dot(n[i], n[j]) / l : 1.0;
            cmax = std::max(cmax, cs);
            cmin = std::min(cmin, cs);
          }
        if (cmax > part.best_small) part.best_small = cmax, part.t_small = t;
        if (cmin < part.best_large) part.best_large = cmin, part.t_large = t;
        if (!(cmax > cos_lo || cmin < cos_hi)) {
          tet_g_[t] = std::numeric_limits<float>::infinity();
          continue;
        }
        // The checker's angles, once for the score, the count and the
        // extremes (tet_score() computes the same from the same points).
        const auto an = dihedral_angles(a, pb, d, pe);
        double w = inf;
        for (double x : an) w = std::min(w, g(x));
        tet_g_[t] = float(w);
        if (tet_g_[t] < g_target_) {
          const auto mm = std::minmax_element(an.begin(), an.end());
          if (*mm.first < s_.min_dihedral_target || *mm.second > s_.max_dihedral_target) ++part.bad;
        }
        if (tet_g_[t] < std::numeric_limits<float>::infinity())
          for (double x : an) part.lo = std::min(part.lo, x), part.hi = std::max(part.hi, x);
      }
    });
    // Strict comparisons in chunk order: the first chunk with the extreme
    // cosine, and in it the first tetrahedron, as in one serial loop.
    Part all;
    for (const Part& part : parts) {
      if (part.best_small > all.best_small) all.best_small = part.best_small, all.t_small = part.t_small;
      if (part.best_large < all.best_large) all.best_large = part.best_large, all.t_large = part.t_large;
      all.bad += part.bad;
      all.lo = std::min(all.lo, part.lo), all.hi = std::max(all.hi, part.hi);
    }
    // The extremes with the checker's formula, on the tetrahedra the
    // screen found (and every tetrahedron the screen flagged, above).
    auto consider = [&](std::size_t t) {
      const auto& c = mesh_.tetrahedra[t];
      const auto an = dihedral_angles(p_[c[0]], p_[c[1]], p_[c[2]], p_[c[3]]);
      for (double x : an) all.lo = std::min(all.lo, x), all.hi = std::max(all.hi, x);
    };
    consider(all.t_small);
    consider(all.t_large);
    *bad = all.bad;
    *mn = all.lo;
    *mx = all.hi;
  }

  bool on_box(const Q_vec& x, std::size_t axis, double* value) const {
    if (x[axis] == box_lo_[axis]) return *value = box_lo_[axis], true;
    if (x[axis] == box_hi_[axis]) return *value = box_hi_[axis], true;
    return false;
  }

  /// The faces around v: (a, b) with (v, a, b) oriented out of the tetrahedron
  /// at position `tet` of the star.
  struct Star_face {
    Index lo, hi;  // sorted pair, the key
    Index a, b;    // oriented
    std::uint32_t tet;
  };

  /// An interface face (v, a, b) around v, oriented out of material m0 < m1.
  struct Fan_face {
    Index a, b;
    int m0, m1;
  };

  /// Per-visit data of vertex v.
  struct Star {
    Index v = 0;
    std::vector<Index> tets;
    Vertex_class cls = Vertex_class::fixed;
    std::size_t axis = 0;                  // box_face, curve on the box: fixed axis; box_edge: the free axis
    bool keep_axis = false;                // curve: keep the coordinate `axis` exactly
    std::vector<Fan_face> fan;             // every interface face around v
    std::vector<int> materials;            // the labels around v
    std::array<Index, 2> ends = {{0, 0}};  // curve: the two neighbours along the curve
    std::vector<Index> neighbours;         // for the Laplacian target and the step length
    // How the box lets v move (free, box_face, box_edge; fixed at a corner)
    // and the axis (box_face: the kept one, box_edge: the free one): the
    // constraint of the moves that leave the interface (move_feature_vertices).
    Vertex_class box_motion = Vertex_class::free;
    std::size_t box_axis = 0;
  };

  /// Classifies v and fills its star; returns false for a fixed vertex.
  bool make_star(Index v, Star* st) {
    if (classes_[v] == Vertex_class::fixed) return false;
    st->v = v;
    st->tets.assign(incident_.begin() + std::ptrdiff_t(offsets_[v]),
                    incident_.begin() + std::ptrdiff_t(offsets_[v + 1]));
    st->fan.clear();
    st->neighbours.clear();
    st->cls = Vertex_class::fixed;
    std::vector<int>& labels = st->materials;
    labels.clear();
    for (Index t : st->tets) labels.push_back(mesh_.materials[t]);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    auto fixed = [&]() {
      classes_[v] = Vertex_class::fixed;
      return false;
    };
    if (labels.size() > 3 && !s_.move_feature_vertices) return fixed();

    std::vector<Star_face> faces;
    faces.reserve(3 * st->tets.size());
    for (std::uint32_t k = 0; k < st->tets.size(); ++k) {
      const auto& c = mesh_.tetrahedra[st->tets[k]];
      for (int f = 0; f < 4; ++f) {
        if (c[std::size_t(f)] == v) continue;
        const auto tri = tetrahedron_face({c[0], c[1], c[2], c[3]}, f);
        std::size_t i = 0;  // rotate so that v comes first
        while (tri[i] != v) ++i;
        const Index a = tri[(i + 1) % 3], b = tri[(i + 2) % 3];
        faces.push_back({std::min(a, b), std::max(a, b), a, b, k});
      }
    }
    std::sort(faces.begin(), faces.end(), [](const Star_face& x, const Star_face& y) {
      return std::tie(x.lo, x.hi, x.tet) < std::tie(y.lo, y.hi, y.tet);
    });
    bool boundary = false;
    for (std::size_t i = 0; i < faces.size();) {
      std::size_t j = i;
      while (j < faces.size() && faces[j].lo == faces[i].lo && faces[j].hi == faces[i].hi) ++j;
      if (j - i > 2) return fixed();
      if (j - i == 1) {
        // A boundary face: it must lie in a box plane.
        boundary = true;
        bool in_plane = false;
        for (std::size_t axis = 0; axis < 3 && !in_plane; ++axis) {
          double val;
          if (on_box(p_[v], axis, &val) && p_[faces[i].a][axis] == val && p_[faces[i].b][axis] == val)
            in_plane = true;
        }
        if (!in_plane) return fixed();
      } else {
        const int la = mesh_.materials[st->tets[faces[i].tet]];
        const int lb = mesh_.materials[st->tets[faces[i + 1].tet]];
        if (la != lb) {
          const Star_face& f = la < lb ? faces[i] : faces[i + 1];  // oriented out of the lower label
          st->fan.push_back({f.a, f.b, std::min(la, lb), std::max(la, lb)});
        }
      }
      i = j;
    }
    for (const Star_face& f : faces) st->neighbours.push_back(f.lo), st->neighbours.push_back(f.hi);
    std::sort(st->neighbours.begin(), st->neighbours.end());
    st->neighbours.erase(std::unique(st->neighbours.begin(), st->neighbours.end()), st->neighbours.end());

    std::size_t box_axes = 0, last_on = 0, last_off = 0;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      double val;
      if (on_box(p_[v], axis, &val))
        ++box_axes, last_on = axis;
      else
        last_off = axis;
    }
    if (box_axes > 0 && !s_.move_box_vertices) return fixed();
    st->box_motion = box_axes == 0   ? Vertex_class::free
                     : box_axes == 1 ? Vertex_class::box_face
                     : box_axes == 2 ? Vertex_class::box_edge
                                     : Vertex_class::fixed;
    st->box_axis = box_axes == 1 ? last_on : last_off;
    // The neighbours on the same box plane / line (the Laplacian target of
    // a vertex that the box constrains).
    auto keep_box_neighbours = [&]() {
      if (box_axes == 0) return;
      std::vector<Index> same;
      for (Index w : st->neighbours) {
        bool ok = true;
        for (std::size_t axis = 0; axis < 3; ++axis) {
          const bool fixed_axis =
              st->box_motion == Vertex_class::box_face ? axis == st->box_axis : axis != st->box_axis;
          if (fixed_axis && p_[w][axis] != p_[v][axis]) ok = false;
        }
        if (ok) same.push_back(w);
      }
      st->neighbours.swap(same);
    };
    if (labels.size() == 1) {
      if (box_axes == 0) {
        st->cls = Vertex_class::free;
      } else {
        if (box_axes == 3) return fixed();
        st->cls = box_axes == 1 ? Vertex_class::box_face : Vertex_class::box_edge;
        st->axis = st->box_axis;
        keep_box_neighbours();
      }
      classes_[v] = st->cls;
      return true;
    }
    if (!s_.move_interface_vertices) return fixed();
    // A vertex of more than one material that fits none of the sliding
    // classes below (a triple line that is not a simple curve, a quadruple
    // point, a non-manifold interface, an interface on a box edge): with
    // move_feature_vertices it moves as the box lets it, its interface
    // faces' sweep charged like any other; else it stays.
    auto feature = [&]() {
      if (!s_.move_feature_vertices || st->box_motion == Vertex_class::fixed) return fixed();
      st->cls = Vertex_class::feature;
      keep_box_neighbours();
      classes_[v] = st->cls;
      return true;
    };

    // The outer edges a -> b of the interface faces.
    std::vector<std::array<Index, 2>> e;
    for (const Fan_face& f : st->fan) e.push_back({f.a, f.b});
    std::sort(e.begin(), e.end());
    if (labels.size() == 2 && box_axes == 0 && !boundary) {
      // A surface vertex: its interface faces form one disk, their outer
      // edges one directed cycle.
      for (std::size_t i = 1; i < e.size(); ++i)
        if (e[i][0] == e[i - 1][0]) return feature();
      if (e.size() < 3) return feature();
      std::size_t steps = 0;
      Index cur = e[0][1];
      while (steps < e.size()) {
        auto it = std::lower_bound(e.begin(), e.end(), std::array<Index, 2>{cur, 0});
        if (it == e.end() || (*it)[0] != cur) return feature();
        cur = (*it)[1];
        ++steps;
        if (cur == e[0][1]) break;
      }
      if (steps != e.size() || cur != e[0][1]) return feature();
      st->cls = Vertex_class::interface;
      st->neighbours.clear();
      for (const auto& ab : e) st->neighbours.push_back(ab[0]);
      classes_[v] = st->cls;
      return true;
    }

    // A curve vertex: where an interface meets a box face (two materials,
    // one box plane), or on a triple line (three materials, inside the box).
    // It slides along the two edges of its curve.
    std::vector<Index> ends;
    if (labels.size() == 2 && box_axes == 1) {
      // The interface faces form one open fan whose two end vertices lie on
      // the same box plane as v.
      std::vector<Index> outs, ins;
      for (const auto& ab : e) outs.push_back(ab[0]), ins.push_back(ab[1]);
      std::sort(ins.begin(), ins.end());
      for (std::size_t i = 1; i < e.size(); ++i)
        if (outs[i] == outs[i - 1]) return feature();
      for (std::size_t i = 1; i < ins.size(); ++i)
        if (ins[i] == ins[i - 1]) return feature();
      Index start = 0, end = 0;
      std::size_t starts = 0, endings = 0;
      for (Index a : outs)
        if (!std::binary_search(ins.begin(), ins.end(), a)) start = a, ++starts;
      for (Index b : ins)
        if (!std::binary_search(outs.begin(), outs.end(), b)) end = b, ++endings;
      if (starts != 1 || endings != 1) return feature();
      std::size_t steps = 0;
      Index cur = start;
      while (cur != end && steps <= e.size()) {
        auto it = std::lower_bound(e.begin(), e.end(), std::array<Index, 2>{cur, 0});
        if (it == e.end() || (*it)[0] != cur) return feature();
        cur = (*it)[1];
        ++steps;
      }
      if (cur != end || steps != e.size()) return feature();
      if (p_[start][last_on] != p_[v][last_on] || p_[end][last_on] != p_[v][last_on]) return feature();
      ends = {start, end};
      st->keep_axis = true;
      st->axis = last_on;
    } else if (labels.size() == 3 && box_axes == 0 && !boundary) {
      // The triple line: the edges (v, w) with three materials around them.
      for (Index w : st->neighbours) {
        std::array<int, 3> seen = {{0, 0, 0}};
        for (Index t : st->tets) {
          const auto& c = mesh_.tetrahedra[t];
          if (c[0] != w && c[1] != w && c[2] != w && c[3] != w) continue;
          for (std::size_t m = 0; m < 3; ++m)
            if (mesh_.materials[t] == labels[m]) seen[m] = 1;
        }
        if (seen[0] + seen[1] + seen[2] == 3) ends.push_back(w);
      }
      if (ends.size() != 2) return feature();
      st->keep_axis = false;
    } else {
      return feature();
    }
    st->cls = Vertex_class::curve;
    st->ends = {ends[0], ends[1]};
    st->neighbours = ends;
    classes_[v] = st->cls;
    return true;
  }

  /// Moves a candidate into the box plane / onto the box line of v (a move
  /// that may leave the interface).
  Q_vec constrain_box(const Star& st, const Q_vec& q) const {
    const Q_vec& x = p_[st.v];
    Q_vec r = q;
    if (st.box_motion == Vertex_class::box_face) {
      r[st.box_axis] = x[st.box_axis];
    } else if (st.box_motion == Vertex_class::box_edge) {
      r = x;
      r[st.box_axis] = q[st.box_axis];
    } else if (st.box_motion == Vertex_class::fixed) {
      r = x;
    }
    return r;
  }

  Q_vec project_box(const Star& st, const Q_vec& d) const {
    Q_vec r = d;
    if (st.box_motion == Vertex_class::box_face) {
      r[st.box_axis] = 0;
    } else if (st.box_motion == Vertex_class::box_edge) {
      r = {0, 0, 0};
      r[st.box_axis] = d[st.box_axis];
    } else if (st.box_motion == Vertex_class::fixed) {
      r = {0, 0, 0};
    }
    return r;
  }

  /// Moves a candidate onto the vertex's constraint.
  Q_vec constrain(const Star& st, const Q_vec& q) const {
    const Q_vec& x = p_[st.v];
    switch (st.cls) {
      case Vertex_class::feature:
        return constrain_box(st, q);
      case Vertex_class::box_face: {
        Q_vec r = q;
        r[st.axis] = x[st.axis];
        return r;
      }
      case Vertex_class::box_edge: {
        Q_vec r = x;
        r[st.axis] = q[st.axis];
        return r;
      }
      case Vertex_class::interface: {
        Q_vec best = x;
        double best_d = std::numeric_limits<double>::infinity();
        for (const auto& f : st.fan) {
          const Q_vec c = closest_point_on_triangle(q, x, p_[f.a], p_[f.b]);
          const Q_vec d = sub(c, q);
          const double dd = dot(d, d);
          if (dd < best_d) best_d = dd, best = c;
        }
        // An axis-aligned planar fan stays exactly in its plane.
        for (std::size_t axis = 0; axis < 3; ++axis) {
          bool same = true;
          for (const auto& f : st.fan)
            if (p_[f.a][axis] != x[axis] || p_[f.b][axis] != x[axis]) same = false;
          if (same) best[axis] = x[axis];
        }
        return best;
      }
      case Vertex_class::curve: {
        Q_vec best = x;
        double best_d = std::numeric_limits<double>::infinity();
        for (Index w : st.ends) {
          const Q_vec s = sub(p_[w], x);
          const double ss = dot(s, s);
          const double t = ss > 0 ? std::clamp(dot(sub(q, x), s) / ss, 0.0, 1.0) : 0.0;
          const Q_vec c = q_add(x, q_scale(s, t));
          const Q_vec d = sub(c, q);
          const double dd = dot(d, d);
          if (dd < best_d) best_d = dd, best = c;
        }
        for (std::size_t axis = 0; axis < 3; ++axis)
          if ((st.keep_axis && axis == st.axis) ||
              (p_[st.ends[0]][axis] == x[axis] && p_[st.ends[1]][axis] == x[axis]))
            best[axis] = x[axis];
        return best;
      }
      default:
        return q;
    }
  }

  /// Removes from d what the constraint forbids (the tangent part for an
  /// interface vertex).
  Q_vec project_direction(const Star& st, const Q_vec& d, const Q_vec& normal) const {
    switch (st.cls) {
      case Vertex_class::box_face: {
        Q_vec r = d;
        r[st.axis] = 0;
        return r;
      }
      case Vertex_class::box_edge: {
        Q_vec r = {0, 0, 0};
        r[st.axis] = d[st.axis];
        return r;
      }
      case Vertex_class::interface:
        return sub(d, q_scale(normal, dot(d, normal)));
      case Vertex_class::feature:
        return project_box(st, d);
      default:
        return d;
    }
  }

  /// The score of the star with v at q. Stops early, with g = -infinity,
  /// as soon as an angle's g is at most `give_up` (the candidate cannot win).
  ///
  /// Works on the cosines of the dihedral angles (outward face normals): g
  /// rises and then falls with the angle, so the worst g is at the smallest
  /// or the largest angle and only the two smallest and two largest angles
  /// need an acos. The extremes differ from the checker's atan2 formula by
  /// rounding only; the guards leave a margin for that.
  Star_score score(const Star& st, const Q_vec& q,
                   double give_up = -std::numeric_limits<double>::infinity()) const {
    constexpr double deg = 3.14159265358979323846 / 180.0;
    Star_score s;
    const bool early = give_up > -std::numeric_limits<double>::infinity();
    const double cos_small = early ? std::cos(std::max(0.0, give_up) * deg) : 2.0;
    const double cos_large = early ? std::cos(std::min(180.0, 180.0 - give_up / c_) * deg) : -2.0;
    struct Extreme {
      double cos;
      std::uint32_t tet;
      int edge;
    };
    Extreme hi1{-3, 0, -1}, hi2{-3, 0, -1}, lo1{3, 0, -1}, lo2{3, 0, -1};  // largest / smallest cosines
    for (std::uint32_t k = 0; k < st.tets.size(); ++k) {
      const auto& c = mesh_.tetrahedra[st.tets[k]];
      std::array<const Q_vec*, 4> x;
      for (std::size_t i = 0; i < 4; ++i) x[i] = c[i] == st.v ? &q : &p_[c[i]];
      const Q_vec &a = *x[0], &b = *x[1], &d = *x[2], &e = *x[3];
      const std::array<Q_vec, 4> n = {cross(sub(d, b), sub(e, b)), cross(sub(e, a), sub(d, a)),
                                      cross(sub(b, a), sub(e, a)), cross(sub(d, a), sub(b, a))};
      std::array<double, 4> len;
      for (std::size_t i = 0; i < 4; ++i) len[i] = q_norm(n[i]);
      bool bad = false;
      for (int ed = 0; ed < 6; ++ed) {
        const auto& te = tetrahedron_edges[std::size_t(ed)];
        const std::size_t i = std::size_t(te[2]), j = std::size_t(te[3]);
        const double l = len[i] * len[j];
        const double cs = l > 0 ? std::clamp(-dot(n[i], n[j]) / l, -1.0, 1.0) : 1.0;
        if (cs >= cos_small || cs <= cos_large) {
          s.g = -std::numeric_limits<double>::infinity();
          return s;
        }
        bad = bad || cs > cos_min_target_ || cs < cos_max_target_;
        if (cs > hi2.cos) {
          if (cs > hi1.cos)
            hi2 = hi1, hi1 = {cs, k, ed};
          else
            hi2 = {cs, k, ed};
        }
        if (cs < lo2.cos) {
          if (cs < lo1.cos)
            lo2 = lo1, lo1 = {cs, k, ed};
          else
            lo2 = {cs, k, ed};
        }
      }
      s.bad += bad ? 1 : 0;
    }
    if (hi1.edge < 0) return s;
    s.min = std::acos(hi1.cos) / deg;
    s.max = std::acos(lo1.cos) / deg;
    // The two worst g among the four extreme angles.
    std::array<Extreme, 4> ext = {hi1, hi2, lo1, lo2};
    for (std::size_t i = 0; i < 4; ++i) {
      const Extreme& x = ext[i];
      if (x.edge < 0) continue;
      bool seen = false;
      for (std::size_t j = 0; j < i; ++j) seen = seen || (ext[j].tet == x.tet && ext[j].edge == x.edge);
      if (seen) continue;
      const double gx = g(std::acos(x.cos) / deg);
      if (gx < s.g) {
        s.g2 = s.g, s.second_tet = s.worst_tet, s.second_edge = s.worst_edge;
        s.g = gx, s.worst_tet = x.tet, s.worst_edge = x.edge;
      } else if (gx < s.g2) {
        s.g2 = gx, s.second_tet = x.tet, s.second_edge = x.edge;
      }
    }
    return s;
  }

  bool positive(const Star& st, const Q_vec& q) const {
    const Epoint pq(q[0], q[1], q[2]);
    for (Index t : st.tets) {
      const auto& c = mesh_.tetrahedra[t];
      std::array<Epoint, 4> x;
      for (std::size_t i = 0; i < 4; ++i)
        x[i] = c[i] == st.v ? pq : Epoint(p_[c[i]][0], p_[c[i]][1], p_[c[i]][2]);
      if (CGAL::orientation(x[0], x[1], x[2], x[3]) != CGAL::POSITIVE) return false;
    }
    return true;
  }

  /// Volume swept by the interface faces of each material around v when v
  /// moves from x to q (an upper bound of the symmetric difference of the
  /// material's region before and after), per material of the star. Returns
  /// false when a material would exceed its budget.
  bool charge(const Star& st, const Q_vec& x, const Q_vec& q, std::vector<double>* swept) const {
    swept->assign(st.materials.size(), 0.0);
    auto slot = [&](int m) {
      std::size_t i = 0;
      while (st.materials[i] != m) ++i;
      return i;
    };
    for (const auto& f : st.fan) {
      const double s = std::abs(q_volume(x, q, p_[f.a], p_[f.b]));
      (*swept)[slot(f.m0)] += s;
      (*swept)[slot(f.m1)] += s;
    }
    for (std::size_t i = 0; i < st.materials.size(); ++i)
      if (used_.at(st.materials[i]) + (*swept)[i] > budget_.at(st.materials[i])) return false;
    return true;
  }

  /// The share of the remaining budget that `swept` spends: the largest
  /// over the materials of swept / (budget - used); 0 for a move that sweeps
  /// nothing.
  double budget_share(const Star& st, const std::vector<double>& swept) const {
    double share = 0;
    for (std::size_t i = 0; i < st.materials.size(); ++i)
      if (swept[i] > 0) {
        const double left = budget_.at(st.materials[i]) - used_.at(st.materials[i]);
        share = std::max(share, left > 0 ? swept[i] / left : std::numeric_limits<double>::infinity());
      }
    return share;
  }

  /// Gradient of g at the angle (star tet k, edge e), by central differences.
  Q_vec gradient(const Star& st, std::uint32_t k, int e, const Q_vec& x, double h) const {
    Q_vec grad;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      Q_vec a = x, b = x;
      a[axis] += h;
      b[axis] -= h;
      grad[axis] = (g(edge_angle(st.tets[k], e, st.v, a)) - g(edge_angle(st.tets[k], e, st.v, b))) / (2 * h);
    }
    return grad;
  }

  /// Tries to improve the star of v. Returns -1 for a vertex that may not
  /// move, else the number of accepted moves.
  int optimise_vertex(Index v) {
    Star& st = star_;
    if (!make_star(v, &st)) return -1;
    Q_vec x = p_[v];
    if (!positive(st, x)) return 0;
    int accepted = 0;
    // Candidates, each with whether it is projected onto the vertex's
    // constraint (false: only onto the box, a move off the interface).
    std::vector<std::pair<Q_vec, bool>> candidates;
    std::vector<double> swept, best_swept;
    const bool off_interface =
        s_.move_feature_vertices && (st.cls == Vertex_class::interface || st.cls == Vertex_class::curve);
    for (int iteration = 0; iteration < 4; ++iteration) {
      const Star_score cur = score(st, x);
      if (!(cur.g < g_target_)) {
        settled_[v] = ++clock_;
        break;
      }
      double lmin = std::numeric_limits<double>::infinity();
      for (Index w : st.neighbours) lmin = std::min(lmin, q_norm(sub(p_[w], x)));
      if (st.neighbours.empty() || !(lmin > 0)) break;
      candidates.clear();
      // Ascent steps along the direction of the worst angle, or the smallest
      // combination of the two worst gradients when both are nearly active,
      // after `project` (what the constraint allows of a direction).
      auto ascent = [&](auto project, bool constrained) {
        const double h = 1e-6 * lmin;
        const Q_vec g1 = project(gradient(st, cur.worst_tet, cur.worst_edge, x, h));
        Q_vec d = g1;
        if (cur.second_edge >= 0 && cur.g2 - cur.g < 1.0) {
          const Q_vec g2 = project(gradient(st, cur.second_tet, cur.second_edge, x, h));
          const Q_vec diff = sub(g1, g2);
          const double dd = dot(diff, diff);
          const double lambda = dd > 0 ? std::clamp(dot(g1, diff) / dd, 0.0, 1.0) : 0.0;
          d = sub(g1, q_scale(diff, lambda));  // min-norm point of [g1, g2]
          if (!(q_norm(d) > 1e-12 * q_norm(g1))) d = g1;
        }
        const double dn = q_norm(d);
        if (dn > 0)
          for (double step : {0.4, 0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625})
            candidates.emplace_back(q_add(x, q_scale(d, step * lmin / dn)), constrained);
      };
      if (st.cls == Vertex_class::curve) {
        for (Index w : st.ends)
          for (double t : {0.4, 0.25, 0.15, 0.08, 0.04, 0.02})
            candidates.emplace_back(q_add(x, q_scale(sub(p_[w], x), t)), true);
      } else {
        Q_vec normal = {0, 0, 0};
        if (st.cls == Vertex_class::interface) {
          for (const auto& f : st.fan) normal = q_add(normal, cross(sub(p_[f.a], x), sub(p_[f.b], x)));
          const double nn = q_norm(normal);
          if (!(nn > 0)) break;
          normal = q_scale(normal, 1.0 / nn);
        }
        ascent([&](const Q_vec& d) { return project_direction(st, d, normal); }, true);
      }
      // Off the interface (move_feature_vertices): what the box allows.
      if (off_interface) ascent([&](const Q_vec& d) { return project_box(st, d); }, false);
      // Smart Laplacian.
      Q_vec centre = {0, 0, 0};
      for (Index w : st.neighbours) centre = q_add(centre, p_[w]);
      centre = q_scale(centre, 1.0 / double(st.neighbours.size()));
      for (double beta : {1.0, 0.5, 0.25})
        candidates.emplace_back(q_add(x, q_scale(sub(centre, x), beta)), true);

      // The choice (budget_aware_moves): the most angle per share of the
      // remaining volume budget, the gain counted up to the target only;
      // else the best worst angle.
      Star_score best = cur;
      Q_vec best_q = x;
      double best_value = 0;
      bool found = false;
      for (const auto& cand : candidates) {
        const Q_vec q = cand.second ? constrain(st, cand.first) : constrain_box(st, cand.first);
        if (q == x) continue;
        const double give_up = s_.budget_aware_moves ? cur.g + 1e-9 : best.g + 1e-9;
        const Star_score sc = score(st, q, give_up);
        // A better worst angle, and at most one more bad tetrahedron in the
        // star (without that slack, good moves are blocked; with none at all,
        // high targets can multiply the bad tetrahedra).
        if (!(sc.g > give_up) || sc.bad > cur.bad + 1) continue;
        // The global extremes never get worse (with a margin for the
        // rounding of the cosine formula).
        if (sc.min < min_guard_ + 1e-7 || sc.max > max_guard_ - 1e-7) continue;
        if (!charge(st, x, q, &swept)) continue;
        double value = sc.g;
        if (s_.budget_aware_moves) {
          const double gain = std::min(sc.g, g_target_) - cur.g;
          value = gain / std::max(budget_share(st, swept), free_share);
          if (found && !(value > best_value || (value == best_value && sc.g > best.g))) continue;
        }
        if (!positive(st, q)) continue;
        best = sc, best_q = q, best_swept = swept, best_value = value, found = true;
      }
      if (!found) {
        settled_[v] = ++clock_;
        break;
      }
      x = best_q;
      p_[v] = x;
      ++clock_;
      for (Index t : st.tets)
        for (Index w : mesh_.tetrahedra[t]) touched_[w] = clock_;
      for (std::size_t i = 0; i < st.materials.size(); ++i) used_[st.materials[i]] += best_swept[i];
      for (Index t : st.tets) {
        tet_g_[t] = tet_score(t);
        if (!watched_[t]) watched_[t] = 1, watch_.push_back(t);
      }
      ++accepted;
    }
    return accepted;
  }

  // budget_aware_moves: a move that spends less than this share of the
  // remaining budget counts as spending this share, so that among nearly
  // free moves (a flat fan, a material far from its budget) the largest gain
  // wins, as without the option.
  static constexpr double free_share = 1.0 / 64;
  Mesh& mesh_;
  Quality_options s_;  // a copy: the first stage changes the targets
  CGAL::Bbox_3 box_;
  double c_ = 1, g_target_ = 30;
  double visit_budget_ = std::numeric_limits<double>::infinity();
  double cos_min_target_ = 1, cos_max_target_ = -1;
  double min_guard_ = 0, max_guard_ = 180;
  Q_vec box_lo_{}, box_hi_{};
  std::vector<Q_vec> p_;
  // Grains of the whole-mesh loops: fixed, so that the chunks (and every
  // floating result merged from them) do not depend on the threads.
  static constexpr std::size_t tet_grain = std::size_t(1) << 12, vertex_grain = std::size_t(1) << 14;
  std::vector<std::size_t> offsets_;
  std::vector<Index> incident_;
  bool incidence_current_ = false;  // offsets_ / incident_ match mesh_.tetrahedra
  std::vector<float> tet_g_;
  std::map<Index, std::vector<Index>> overlay_;  // flips: changed incidences
  std::vector<char> dead_;                       // flips: replaced tetrahedra
  std::vector<Index> watch_;                     // smoothing: tetrahedra that can be bad
  std::vector<char> watched_;
  std::vector<Vertex_class> classes_;
  std::map<int, double> budget_, used_;
  Star star_;       // reused by every visit
  Star rank_star_;  // sweep_rank()
  // Move clock: touched_[w], the clock of the last move of a vertex sharing
  // a tetrahedron with w; settled_[w], the clock when a visit of w ended
  // without a possible move (0: never).
  std::uint64_t clock_ = 0;
  std::vector<std::uint64_t> touched_, settled_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_QUALITY_SMOOTHING_H
