// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Grading (section 3.7): a balanced octree over the cells of the fine BCC
// lattice. Cells near material interfaces stay at the finest level, where
// the uniform cleaving machinery runs unchanged; homogeneous regions are
// filled with octree cells as coarse as the 2:1 balance and the sizing field
// allow, joined by the bisected and quadrisected BCC tetrahedra of
// Isosurface Stuffing (Labelle and Shewchuk 2007).
//
// Every vertex of a graded tetrahedron is a vertex of the fine lattice
// (octree cell centres, face centres and edge midpoints of cells of level
// >= 1 are fine primal points), so vertex sharing stays free: lattice
// vertex v is mesh vertex v.
//
// Which cells are fine: the cells on either side of every cut lattice
// tetrahedron, and of every lattice tetrahedron incident to a warped
// vertex. So warps never move a vertex of a coarse or transition
// tetrahedron, and every tetrahedron the warp guard checked stays as it
// was. A fine cell next to a coarser one is cut into six pyramids from its
// centre over its faces; the lateral faces (centre, fine edge) are faces of
// the uniform lattice too, so band tetrahedra fit next to transition ones.
//
// Leaf levels are a function L on the fine cells: L[c] = level of the leaf
// holding c. The octree is strongly balanced (leaves sharing a face, an
// edge or a corner differ by at most one level) iff L is 1-Lipschitz over
// the 26 neighbours and constant on the aligned block of each leaf. We take
// the largest such L below the per-cell limit (interfaces, sizing field),
// by alternating a two-pass chamfer (min-plus closure) and block
// consistency until nothing changes.
//
// Transition tetrahedra, for a leaf B of level l with centre c, per face F:
//   - neighbour leaf of the same level D: BCC tetrahedra (c, c_D, edge of F),
//     bisected at the midpoint of an edge that a finer leaf touches;
//   - finer neighbours (four leaves of level l-1): quadrisected BCC
//     tetrahedra (c, centre of F, P, m) for every half edge (P, m) of F;
//   - coarser neighbour (F is a quarter of its face F'): F is split by the
//     diagonal through the centre of F', two tetrahedra from c; these match
//     the neighbour's quadrisected tetrahedra;
//   - the box: (c, centre of F, edge or half edge of F): the box-clipped
//     BCC tetrahedra.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_GRADED_OCTREE_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_GRADED_OCTREE_H

#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

struct Grading_options {
  double max_cell_size = 0;  // physical units, 0: no cap
  double rate = 1.0;         // allowed size <= h + rate * distance to the interface cells
  int fine_margin = 0;       // cells within this Chebyshev distance of a fine cell stay fine too
  std::function<double(double, double, double)> sizing;  // optional cap, physical units
};

class Graded_octree {
 public:
  Graded_octree(const BCC_lattice_3& lattice, const Band_complex& band, const Grading_options& options)
      : lattice_(lattice), n_(lattice.cells()) {
    const std::size_t N = std::size_t(n_[0] * n_[1] * n_[2]);
    level_.assign(N, 0);
    // Fine cells: both cells on either side of every cut lattice tet, and
    // of every lattice tet incident to a warped vertex (the warp guard
    // checked exactly those tets, so they must stay in the mesh as they are).
    std::vector<std::uint8_t> dist(N, 255);
    auto mark = [&](Tet_id id) {
      const auto r = lattice.address(id);
      const int u = (r.a + 1) % 3, w = (r.a + 2) % 3;
      for (std::int64_t side : {std::int64_t(r.ca) - 1, std::int64_t(r.ca)}) {
        if (side < 0 || side >= std::int64_t(n_[std::size_t(r.a)])) continue;
        std::uint64_t idx[3];
        idx[r.a] = std::uint64_t(side);
        idx[u] = r.iu;
        idx[w] = r.iv;
        dist[cell(idx[0], idx[1], idx[2])] = 0;
      }
    };
    for (const Band_tet& t : band.tets) mark(t.id);
    std::vector<Tet_id> incident;
    for (const Band_vertex& v : band.vertices)
      if (v.warped) {
        incident.clear();
        lattice.incident_tetrahedra(v.id, incident);
        for (Tet_id t : incident) mark(t);
      }
    chamfer(dist);

    // Per-level admissibility, bottom-up.
    const Vec3& h = lattice.spacing();
    const double hmax = std::max({h[0], h[1], h[2]});
    int lmax = 0;
    while ((std::uint64_t(1) << (lmax + 1)) <= std::min({n_[0], n_[1], n_[2]})) {
      if (options.max_cell_size > 0 &&
          double(std::uint64_t(1) << (lmax + 1)) * hmax > options.max_cell_size * (1 + 1e-12))
        break;
      ++lmax;
    }
    lmax = std::min(lmax, 20);
    std::vector<std::uint8_t> ok_prev, ok, dmin_prev, dmin;
    for (int l = 1; l <= lmax; ++l) {
      const std::uint64_t m[3] = {n_[0] >> l, n_[1] >> l, n_[2] >> l};
      ok.assign(std::size_t(m[0] * m[1] * m[2]), 0);
      dmin.assign(ok.size(), 255);
      const std::uint64_t pm[3] = {n_[0] >> (l - 1), n_[1] >> (l - 1), n_[2] >> (l - 1)};
      const double size = double(std::uint64_t(1) << l) * hmax;
      for (std::uint64_t k = 0; k < m[2]; ++k)
        for (std::uint64_t j = 0; j < m[1]; ++j)
          for (std::uint64_t i = 0; i < m[0]; ++i) {
            bool all = true;
            std::uint8_t d = 255;
            for (int c = 0; c < 8; ++c) {
              const std::uint64_t ci = 2 * i + (c & 1), cj = 2 * j + ((c >> 1) & 1), ck = 2 * k + (c >> 2);
              if (l == 1) {
                const std::uint8_t dc = dist[cell(ci, cj, ck)];
                d = std::min(d, dc);
                all = all && dc > options.fine_margin;
              } else {
                const std::size_t pc = std::size_t(ci + pm[0] * (cj + pm[1] * ck));
                d = std::min(d, dmin_prev[pc]);
                all = all && ok_prev[pc];
              }
            }
            const std::size_t b = std::size_t(i + m[0] * (j + m[1] * k));
            dmin[b] = d;
            if (!all) continue;
            // The data-driven sizing field: h + rate * distance.
            if (size > hmax + options.rate * double(d) * hmax * (1 + 1e-12)) continue;
            if (options.sizing) {
              const std::uint64_t s = std::uint64_t(1) << l;
              const Vec3 lo = lattice.lo();
              const double x = lo[0] + (double(i * s) + 0.5 * double(s)) * h[0];
              const double y = lo[1] + (double(j * s) + 0.5 * double(s)) * h[1];
              const double z = lo[2] + (double(k * s) + 0.5 * double(s)) * h[2];
              const double cap = options.sizing(x, y, z);
              if (!(size <= cap * (1 + 1e-12))) continue;
            }
            ok[b] = 1;
          }
      // Leaves of level l where admissible (children were set before).
      const std::uint64_t s = std::uint64_t(1) << l;
      for (std::uint64_t k = 0; k < m[2]; ++k)
        for (std::uint64_t j = 0; j < m[1]; ++j)
          for (std::uint64_t i = 0; i < m[0]; ++i)
            if (ok[std::size_t(i + m[0] * (j + m[1] * k))])
              fill_block(i * s, j * s, k * s, s, std::uint8_t(l));
      ok_prev.swap(ok);
      dmin_prev.swap(dmin);
      if (!std::any_of(ok_prev.begin(), ok_prev.end(), [](std::uint8_t x) { return x != 0; })) {
        lmax = l;
        break;
      }
    }
    lmax_ = lmax;
    balance();
    used_levels_ = level_.empty() ? 0 : int(*std::max_element(level_.begin(), level_.end()));
    for (std::uint8_t l : level_) {
      if (l == 0)
        ++fine_cells_;
      else
        coarse_leaves_ += 1.0 / double(std::uint64_t(1) << (3 * l));  // a leaf of level l has 8^l cells
    }
  }

  std::uint64_t fine_cells() const { return fine_cells_; }

  /// Upper estimate of the number of output tetrahedra (to reserve memory).
  std::uint64_t estimated_tetrahedra(std::uint64_t cut_tetrahedra) const {
    return 12 * fine_cells_ + 12 * cut_tetrahedra + std::uint64_t(48 * coarse_leaves_);
  }

  /// The coarsest level of a leaf (0: the mesh is uniform).
  int max_level() const { return used_levels_; }

  /// Leaf level of fine cell (i,j,k), -1 outside the lattice.
  int level(std::int64_t i, std::int64_t j, std::int64_t k) const {
    if (i < 0 || j < 0 || k < 0 || i >= std::int64_t(n_[0]) || j >= std::int64_t(n_[1]) ||
        k >= std::int64_t(n_[2]))
      return -1;
    return level_[cell(std::uint64_t(i), std::uint64_t(j), std::uint64_t(k))];
  }

  /// True when lattice tetrahedron (face a, ca, iu, iv) joins finest cells
  /// (or a finest cell and the box): it is output by the uniform machinery.
  bool is_fine(int a, std::uint64_t ca, std::uint64_t iu, std::uint64_t iv) const {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    std::uint64_t idx[3];
    idx[u] = iu;
    idx[w] = iv;
    if (ca > 0) {
      idx[a] = ca - 1;
      if (level_[cell(idx[0], idx[1], idx[2])] > 0) return false;
    }
    if (ca < n_[std::size_t(a)]) {
      idx[a] = ca;
      if (level_[cell(idx[0], idx[1], idx[2])] > 0) return false;
    }
    return true;
  }

  /// Appends the coarse and transition tetrahedra (lattice vertex ids, any
  /// orientation) and the box triangles of their faces on the box (with the
  /// index of the tetrahedron they bound).
  template <class Tet_out, class Box_out>
  void tetrahedra(Tet_out&& tet_out, Box_out&& box_out) const {
    for (std::uint64_t k = 0; k < n_[2]; ++k)
      for (std::uint64_t j = 0; j < n_[1]; ++j)
        for (std::uint64_t i = 0; i < n_[0]; ++i) {
          const int l = level_[cell(i, j, k)];
          const std::uint64_t s = std::uint64_t(1) << l;
          if (i % s || j % s || k % s) continue;
          leaf(i, j, k, l, tet_out, box_out);
        }
  }

 private:
  std::size_t cell(std::uint64_t i, std::uint64_t j, std::uint64_t k) const {
    return std::size_t(i + n_[0] * (j + n_[1] * k));
  }

  void fill_block(std::uint64_t i0, std::uint64_t j0, std::uint64_t k0, std::uint64_t s, std::uint8_t l) {
    for (std::uint64_t k = k0; k < k0 + s; ++k)
      for (std::uint64_t j = j0; j < j0 + s; ++j)
        for (std::uint64_t i = i0; i < i0 + s; ++i) level_[cell(i, j, k)] = l;
  }

  /// Two-pass 26-neighbour chamfer: v[c] = min(v[c], v[d] + 1) closed over
  /// all neighbours d (exact for the Chebyshev distance). Returns whether
  /// anything changed.
  bool chamfer(std::vector<std::uint8_t>& v) const {
    bool changed = false;
    const std::int64_t nx = std::int64_t(n_[0]), ny = std::int64_t(n_[1]), nz = std::int64_t(n_[2]);
    auto relax = [&](std::int64_t i, std::int64_t j, std::int64_t k, int sign) {
      std::uint8_t& x = v[cell(std::uint64_t(i), std::uint64_t(j), std::uint64_t(k))];
      for (int dk = -1; dk <= 0; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (dk == 0 && (dj > 0 || (dj == 0 && di >= 0))) continue;  // the 13 causal neighbours
            const std::int64_t a = i + sign * di, b = j + sign * dj, c = k + sign * dk;
            if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
            const std::uint8_t y = v[cell(std::uint64_t(a), std::uint64_t(b), std::uint64_t(c))];
            if (y < 255 && y + 1 < x) {
              x = std::uint8_t(y + 1);
              changed = true;
            }
          }
    };
    for (std::int64_t k = 0; k < nz; ++k)
      for (std::int64_t j = 0; j < ny; ++j)
        for (std::int64_t i = 0; i < nx; ++i) relax(i, j, k, 1);
    for (std::int64_t k = nz - 1; k >= 0; --k)
      for (std::int64_t j = ny - 1; j >= 0; --j)
        for (std::int64_t i = nx - 1; i >= 0; --i) relax(i, j, k, -1);
    return changed;
  }

  void balance() {
    for (;;) {
      bool changed = chamfer(level_);
      for (int l = lmax_; l >= 1; --l) {
        const std::uint64_t s = std::uint64_t(1) << l;
        const std::uint64_t m[3] = {n_[0] >> l, n_[1] >> l, n_[2] >> l};
        for (std::uint64_t bk = 0; bk < m[2]; ++bk)
          for (std::uint64_t bj = 0; bj < m[1]; ++bj)
            for (std::uint64_t bi = 0; bi < m[0]; ++bi) {
              std::uint8_t lo = 255, hi = 0;
              for (std::uint64_t k = bk * s; k < bk * s + s; ++k)
                for (std::uint64_t j = bj * s; j < bj * s + s; ++j)
                  for (std::uint64_t i = bi * s; i < bi * s + s; ++i) {
                    const std::uint8_t x = level_[cell(i, j, k)];
                    lo = std::min(lo, x);
                    hi = std::max(hi, x);
                  }
              if (lo >= l || hi < l) continue;
              // Not a leaf of level >= l: everything inside drops below l.
              for (std::uint64_t k = bk * s; k < bk * s + s; ++k)
                for (std::uint64_t j = bj * s; j < bj * s + s; ++j)
                  for (std::uint64_t i = bi * s; i < bi * s + s; ++i) {
                    std::uint8_t& x = level_[cell(i, j, k)];
                    if (x >= l) {
                      x = std::uint8_t(l - 1);
                      changed = true;
                    }
                  }
            }
      }
      if (!changed) return;
    }
  }

  /// Lattice vertex at half-cell coordinates (even: primal plane, odd: dual).
  Vertex_id vertex(std::int64_t X, std::int64_t Y, std::int64_t Z) const {
    const std::int64_t c[3] = {X, Y, Z};
    const bool even[3] = {X % 2 == 0, Y % 2 == 0, Z % 2 == 0};
    if (even[0] && even[1] && even[2])
      return lattice_.primal(std::uint64_t(X / 2), std::uint64_t(Y / 2), std::uint64_t(Z / 2));
    if (!even[0] && !even[1] && !even[2])
      return lattice_.dual(std::uint64_t(X / 2), std::uint64_t(Y / 2), std::uint64_t(Z / 2));
    for (int a = 0; a < 3; ++a)
      if (even[a]) {
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        return lattice_.boundary_centre(a, c[a] == 0 ? 0 : 1, std::uint64_t(c[u] / 2),
                                        std::uint64_t(c[w] / 2));
      }
    return 0;
  }

  /// A finer leaf touches the edge from half-coordinates P to Q (an edge of
  /// a level-l cell face) iff one of the fine cells around its midpoint is
  /// finer than l.
  bool edge_is_split(const std::int64_t P[3], const std::int64_t Q[3], int l) const {
    std::int64_t M[3];
    int t = 0;
    for (int a = 0; a < 3; ++a) {
      M[a] = (P[a] + Q[a]) / 2;
      if (P[a] != Q[a]) t = a;
    }
    const int r1 = (t + 1) % 3, r2 = (t + 2) % 3;
    for (int dt = -1; dt <= 0; ++dt)
      for (int d1 = -1; d1 <= 0; ++d1)
        for (int d2 = -1; d2 <= 0; ++d2) {
          std::int64_t c[3];
          c[t] = M[t] / 2 + dt;
          c[r1] = M[r1] / 2 + d1;
          c[r2] = M[r2] / 2 + d2;
          const int lc = level(c[0], c[1], c[2]);
          if (lc >= 0 && lc < l) return true;
        }
    return false;
  }

  template <class Tet_out, class Box_out>
  void leaf(std::uint64_t i0, std::uint64_t j0, std::uint64_t k0, int l, Tet_out& tet_out,
            Box_out& box_out) const {
    const std::int64_t S = std::int64_t(1) << l;  // cell size in fine cells = half extent in half units
    const std::int64_t O[3] = {2 * std::int64_t(i0), 2 * std::int64_t(j0), 2 * std::int64_t(k0)};
    const std::int64_t E = 2 * S;  // extent in half units
    const Vertex_id centre = vertex(O[0] + S, O[1] + S, O[2] + S);
    static const int cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        // The fine cell across the face, at the face's low corner.
        std::int64_t nb[3] = {std::int64_t(i0), std::int64_t(j0), std::int64_t(k0)};
        nb[a] = side == 0 ? nb[a] - 1 : nb[a] + S;
        const int ln = level(nb[0], nb[1], nb[2]);
        if (l == 0 && !(ln > 0)) continue;  // fine faces: the uniform machinery
        auto corner = [&](int c, std::int64_t* P) {
          P[a] = O[a] + side * E;
          P[u] = O[u] + cu[c & 3] * E;
          P[w] = O[w] + cv[c & 3] * E;
        };
        std::int64_t F[3];  // face centre
        F[a] = O[a] + side * E;
        F[u] = O[u] + S;
        F[w] = O[w] + S;
        if (ln < 0 || ln == l) {
          // Box face, or a neighbour of the same size.
          if (ln == l && side == 0) continue;  // emitted by the neighbour
          Vertex_id apex;
          if (ln < 0) {
            apex = vertex(F[0], F[1], F[2]);
          } else {
            std::int64_t C[3] = {O[0] + S, O[1] + S, O[2] + S};
            C[a] += E;
            apex = vertex(C[0], C[1], C[2]);
          }
          for (int e = 0; e < 4; ++e) {
            std::int64_t P[3], Q[3];
            corner(e, P);
            corner(e + 1, Q);
            const Vertex_id p = vertex(P[0], P[1], P[2]), q = vertex(Q[0], Q[1], Q[2]);
            if (l > 0 && edge_is_split(P, Q, l)) {
              const Vertex_id m = vertex((P[0] + Q[0]) / 2, (P[1] + Q[1]) / 2, (P[2] + Q[2]) / 2);
              tet_out(centre, apex, p, m);
              if (ln < 0) box_out(apex, p, m, centre);
              tet_out(centre, apex, m, q);
              if (ln < 0) box_out(apex, m, q, centre);
            } else {
              tet_out(centre, apex, p, q);
              if (ln < 0) box_out(apex, p, q, centre);
            }
          }
        } else if (ln < l) {
          // Finer neighbours: quadrisected tetrahedra over every half edge.
          const Vertex_id f = vertex(F[0], F[1], F[2]);
          for (int e = 0; e < 4; ++e) {
            std::int64_t P[3], Q[3];
            corner(e, P);
            corner(e + 1, Q);
            const Vertex_id p = vertex(P[0], P[1], P[2]), q = vertex(Q[0], Q[1], Q[2]);
            const Vertex_id m = vertex((P[0] + Q[0]) / 2, (P[1] + Q[1]) / 2, (P[2] + Q[2]) / 2);
            tet_out(centre, f, p, m);
            tet_out(centre, f, m, q);
          }
        } else {
          // Coarser neighbour: split by the diagonal through its face centre.
          const std::int64_t base_u = (std::int64_t(u == 0 ? i0 : u == 1 ? j0 : k0) >> (l + 1)) << (l + 1);
          const std::int64_t base_w = (std::int64_t(w == 0 ? i0 : w == 1 ? j0 : k0) >> (l + 1)) << (l + 1);
          const int ccu = (O[u] / 2 == base_u) ? 1 : 0, ccv = (O[w] / 2 == base_w) ? 1 : 0;
          auto at = [&](int x, int y) {
            std::int64_t P[3];
            P[a] = O[a] + side * E;
            P[u] = O[u] + x * E;
            P[w] = O[w] + y * E;
            return vertex(P[0], P[1], P[2]);
          };
          const Vertex_id b = at(ccu, ccv), opp = at(1 - ccu, 1 - ccv);
          tet_out(centre, b, at(ccu, 1 - ccv), opp);
          tet_out(centre, b, opp, at(1 - ccu, ccv));
        }
      }
  }

  const BCC_lattice_3& lattice_;
  std::array<std::uint64_t, 3> n_;
  std::vector<std::uint8_t> level_;
  int lmax_ = 0, used_levels_ = 0;
  std::uint64_t fine_cells_ = 0;
  double coarse_leaves_ = 0;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_GRADED_OCTREE_H
