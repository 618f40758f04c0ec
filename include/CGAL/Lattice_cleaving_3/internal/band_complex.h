// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The band: the explicit, sparse part of the lattice where materials change.
//
// Only lattice tetrahedra whose four vertex labels are not all equal ("cut"
// tetrahedra) are stored, with their vertices, the edges that carry a cut
// (ends with different labels) and the faces that carry a triple (three
// labels), plus the interface points (cuts, triples, quadruples).
// Everything else stays in the background mesh (implicit for the BCC
// lattice, explicit for the octree lattice): an uncut edge's virtual
// cut and a face's virtual triple are derived from the tetrahedron when the
// stencil needs them. Records are flat arrays indexed by 32-bit integers;
// adjacency is in CSR arrays.
//
// Interface points live in one table. A point is either a root (it has its
// own position) or snapped: `parent` names the lower-order point it was
// merged into, and find() follows the chain. Lattice vertices are roots
// forever (they warp, they never snap).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_BAND_COMPLEX_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_BAND_COMPLEX_H

#include <CGAL/Lattice_cleaving_3/internal/background_mesh.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

using Label = std::uint16_t;
constexpr std::int32_t no_point = -1;

enum class Point_kind : std::uint8_t { VERTEX, CUT, TRIPLE, QUAD, STEINER };

struct Band_point {
  Vec3 pos{};
  // Barycentric coordinates on the owner simplex (edge, face or tet, in the
  // owner's vertex order); pos is recomputed from them after warps.
  std::array<double, 4> bary{};
  std::int32_t parent = no_point;  // snapped into this point (no_point: root)
  std::uint32_t owner = 0;         // band vertex / edge / face / tet index
  Point_kind kind = Point_kind::VERTEX;
};

struct Band_vertex {
  Vertex_id id = 0;  // lattice vertex id
  Vec3 original{};   // lattice position before warping
  Label label = 0;
  std::uint8_t fixed_axes = 0;
  bool warped = false;
};

struct Band_edge {
  std::uint32_t v[2];           // band vertices, v[0] has the smaller lattice id
  std::int32_t cut = no_point;  // real cut point, or no_point when both ends agree
  float alpha = 0;              // violation threshold of this edge type
};

struct Band_face {
  std::uint32_t v[3];              // band vertices in increasing lattice id
  std::uint32_t e[3];              // e[i] is the edge opposite v[i]
  std::int32_t triple = no_point;  // real triple point (three labels), else no_point
};

// Local edge i of a tetrahedron joins local vertices tet_edge[i][0..1].
constexpr int tet_edge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
inline int local_edge(int i, int j) {
  if (i > j) std::swap(i, j);
  static const int table[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
  return table[i][j];
}

constexpr std::uint32_t no_record = 0xffffffffu;

struct Band_tet {
  Tet_id id = 0;
  std::uint32_t v[4];  // band vertices, positively oriented
  std::uint32_t e[6];  // cut edge record in local edge order tet_edge, no_record if uncut
  std::uint32_t f[4];  // f[i]: record of the face opposite v[i] if it has three labels, else no_record
  std::int32_t quad = no_point;
};

/// Compressed adjacency: items of key k are data[start[k] .. start[k+1]).
struct Csr {
  std::vector<std::uint32_t> start, data;
  template <class Pairs>
  void build(std::size_t keys, const Pairs& pairs) {
    start.assign(keys + 1, 0);
    for (const auto& p : pairs) ++start[p.first + 1];
    for (std::size_t k = 0; k < keys; ++k) start[k + 1] += start[k];
    data.resize(pairs.size());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& p : pairs) data[fill[p.first]++] = p.second;
  }
  const std::uint32_t* begin(std::size_t k) const { return data.data() + start[k]; }
  const std::uint32_t* end(std::size_t k) const { return data.data() + start[k + 1]; }
};

struct Band_complex {
  std::vector<Band_vertex> vertices;  // band vertex i is point i
  std::vector<Band_edge> edges;
  std::vector<Band_face> faces;
  std::vector<Band_tet> tets;
  std::vector<Band_point> points;

  // Records around each vertex, for snap-and-warp only (released after it).
  Csr vertex_edges, vertex_faces, vertex_tets;

  /// Frees the vertex adjacency once snap-and-warp is done: the output
  /// stage, the memory peak of a run, reads the records only.
  void release_vertex_adjacency() {
    for (Csr* c : {&vertex_edges, &vertex_faces, &vertex_tets}) {
      std::vector<std::uint32_t>().swap(c->start);
      std::vector<std::uint32_t>().swap(c->data);
    }
  }

  std::int32_t find(std::int32_t p) const {
    while (points[std::size_t(p)].parent != no_point) p = points[std::size_t(p)].parent;
    return p;
  }
  const Vec3& position(std::int32_t p) const { return points[std::size_t(find(p))].pos; }
  bool is_root(std::int32_t p) const { return points[std::size_t(p)].parent == no_point; }
  Label label(std::uint32_t band_vertex) const { return vertices[band_vertex].label; }
  /// Band vertex of a lattice vertex, or -1: a bitmap over the lattice
  /// vertices with a rank per 64-bit word (0.19 bytes per lattice vertex,
  /// O(1) per query; band vertices are numbered in lattice order).
  std::int64_t band_vertex(Vertex_id v) const {
    const std::uint64_t word = bits[std::size_t(v >> 6)], bit = std::uint64_t(1) << (v & 63);
    if (!(word & bit)) return -1;
    return std::int64_t(rank[std::size_t(v >> 6)]) + __builtin_popcountll(word & (bit - 1));
  }
  std::vector<std::uint64_t> bits;
  std::vector<std::uint32_t> rank;

  std::size_t memory_bytes() const {
    auto csr = [](const Csr& c) { return (c.start.capacity() + c.data.capacity()) * sizeof(std::uint32_t); };
    return bits.capacity() * 8 + rank.capacity() * 4 + vertices.capacity() * sizeof(Band_vertex) +
           edges.capacity() * sizeof(Band_edge) + faces.capacity() * sizeof(Band_face) +
           tets.capacity() * sizeof(Band_tet) + points.capacity() * sizeof(Band_point) + csr(vertex_edges) +
           csr(vertex_faces) + csr(vertex_tets);
  }
};

/// Builds the band from the vertex labels: collects the cut lattice
/// tetrahedra (in increasing lattice id, so everything downstream is
/// deterministic), their vertices, edges and faces, and the adjacency.
/// Edges and faces are numbered by sorting their keys (pairs and triples of
/// band vertex indices): deterministic, and several times faster than
/// hashing the millions of entries of a large band.
template <class Background_mesh>
void build_band(const Background_mesh& lattice, const std::vector<Label>& labels,
                const Violation_alphas& alphas, Band_complex& band) {
  // Cut tetrahedra, in id order (chunks of ids, concatenated in order).
  const std::vector<Tet_id> cut_tets =
      parallel_gather<Tet_id>(std::size_t(lattice.number_of_tetrahedra()), std::size_t(1) << 14,
                              [&](std::size_t b, std::size_t e, std::vector<Tet_id>& out) {
                                for (std::size_t t = b; t < e; ++t) {
                                  const std::array<Vertex_id, 4> tv = lattice.tetrahedron(Tet_id(t));
                                  const Label l0 = labels[std::size_t(tv[0])];
                                  if (labels[std::size_t(tv[1])] != l0 || labels[std::size_t(tv[2])] != l0 ||
                                      labels[std::size_t(tv[3])] != l0)
                                    out.push_back(Tet_id(t));
                                }
                              });

  // Band vertices, sorted by lattice id.
  band.bits.assign(std::size_t((lattice.number_of_vertices() + 63) / 64), 0);
  for (Tet_id t : cut_tets)
    for (Vertex_id v : lattice.tetrahedron(t)) band.bits[std::size_t(v >> 6)] |= std::uint64_t(1) << (v & 63);
  band.rank.resize(band.bits.size());
  std::vector<Vertex_id> vids;
  for (std::size_t w = 0; w < band.bits.size(); ++w) {
    band.rank[w] = std::uint32_t(vids.size());
    for (std::uint64_t x = band.bits[w]; x; x &= x - 1)
      vids.push_back(Vertex_id(w * 64 + std::uint64_t(__builtin_ctzll(x))));
  }
  band.vertices.resize(vids.size());
  band.points.resize(vids.size());
  parallel_chunks(vids.size(), 1 << 12, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Band_vertex& bv = band.vertices[i];
      bv.id = vids[i];
      bv.original = lattice.position(vids[i]);
      bv.label = labels[vids[i]];
      bv.fixed_axes = std::uint8_t(lattice.fixed_axes(vids[i]));
      band.points[i].pos = bv.original;
      band.points[i].owner = std::uint32_t(i);
      band.points[i].kind = Point_kind::VERTEX;
    }
  });

  band.tets.resize(cut_tets.size());
  parallel_chunks(cut_tets.size(), 1 << 12, [&](std::size_t b, std::size_t e) {
    for (std::size_t ti = b; ti < e; ++ti) {
      Band_tet& bt = band.tets[ti];
      bt.id = cut_tets[ti];
      const auto lv = lattice.tetrahedron(cut_tets[ti]);
      for (int i = 0; i < 4; ++i) bt.v[i] = std::uint32_t(band.band_vertex(lv[std::size_t(i)]));
    }
  });
  {
    struct Slot {
      std::uint64_t key;
      std::uint32_t slot;  // tet * 6 + local edge
      bool operator<(const Slot& o) const { return key != o.key ? key < o.key : slot < o.slot; }
    };
    // Slots are unique (tet, local edge), so the sorted order is too.
    std::vector<Slot> slots = parallel_gather<Slot>(
        band.tets.size(), 1 << 12, [&](std::size_t tb, std::size_t te, std::vector<Slot>& out) {
          for (std::size_t t = tb; t < te; ++t)
            for (int e = 0; e < 6; ++e) {
              std::uint32_t a = band.tets[t].v[tet_edge[e][0]], b = band.tets[t].v[tet_edge[e][1]];
              band.tets[t].e[e] = no_record;
              if (band.vertices[a].label == band.vertices[b].label) continue;  // virtual cut: no record
              if (a > b) std::swap(a, b);  // band indices follow lattice id order
              out.push_back({(std::uint64_t(a) << 32) | b, std::uint32_t(t) * 6 + std::uint32_t(e)});
            }
        });
    tbb::parallel_sort(slots.begin(), slots.end());
    band.edges.reserve(slots.size() / 3);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (i == 0 || slots[i].key != slots[i - 1].key) {
        Band_edge e;
        e.v[0] = std::uint32_t(slots[i].key >> 32);
        e.v[1] = std::uint32_t(slots[i].key & 0xffffffffu);
        e.alpha = float(alphas.of(lattice.edge_class(band.vertices[e.v[0]].id, band.vertices[e.v[1]].id)));
        band.edges.push_back(e);
      }
      band.tets[slots[i].slot / 6].e[slots[i].slot % 6] = std::uint32_t(band.edges.size() - 1);
    }
  }
  {
    struct Slot {
      std::array<std::uint32_t, 3> key;
      std::uint32_t slot;  // tet * 4 + local face
      bool operator<(const Slot& o) const {
        if (key[0] != o.key[0]) return key[0] < o.key[0];
        if (key[1] != o.key[1]) return key[1] < o.key[1];
        if (key[2] != o.key[2]) return key[2] < o.key[2];
        return slot < o.slot;
      }
      bool same_key(const Slot& o) const {
        return key[0] == o.key[0] && key[1] == o.key[1] && key[2] == o.key[2];
      }
    };
    std::vector<Slot> slots = parallel_gather<Slot>(
        band.tets.size(), 1 << 12, [&](std::size_t tb, std::size_t te, std::vector<Slot>& out) {
          for (std::size_t t = tb; t < te; ++t)
            for (int i = 0; i < 4; ++i) {
              Band_tet& bt = band.tets[t];
              bt.f[i] = no_record;
              std::array<std::uint32_t, 3> k{bt.v[(i + 1) % 4], bt.v[(i + 2) % 4], bt.v[(i + 3) % 4]};
              const Label la = band.vertices[k[0]].label, lb = band.vertices[k[1]].label,
                          lc = band.vertices[k[2]].label;
              if (la == lb || lb == lc || la == lc) continue;  // no triple: the stencil picks a virtual one
              std::sort(k.begin(), k.end());
              out.push_back({k, std::uint32_t(t) * 4 + std::uint32_t(i)});
            }
        });
    tbb::parallel_sort(slots.begin(), slots.end());
    band.faces.reserve(slots.size() / 2 + 1);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (i == 0 || !slots[i].same_key(slots[i - 1])) {
        Band_face f;
        for (int j = 0; j < 3; ++j) f.v[j] = slots[i].key[std::size_t(j)];
        const Band_tet& bt = band.tets[slots[i].slot / 4];
        // e[j] is the edge opposite v[j]: one of the tet's edges.
        for (int j = 0; j < 3; ++j) {
          const std::uint32_t a = f.v[(j + 1) % 3], b = f.v[(j + 2) % 3];
          for (int e = 0; e < 6; ++e) {
            const std::uint32_t x = bt.v[tet_edge[e][0]], y = bt.v[tet_edge[e][1]];
            if ((x == a && y == b) || (x == b && y == a)) f.e[j] = bt.e[e];
          }
        }
        band.faces.push_back(f);
      }
      band.tets[slots[i].slot / 4].f[slots[i].slot % 4] = std::uint32_t(band.faces.size() - 1);
    }
  }

  // Adjacency of the vertices (what snap-and-warp's vertex phase visits),
  // only where interface points can be: cut edges, faces with three labels
  // (the only records), tetrahedra with four labels.
  auto distinct = [&](const std::uint32_t* v, int n) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (band.vertices[v[i]].label == band.vertices[v[j]].label) return false;
    return true;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const std::size_t nv = band.vertices.size();
  for (std::uint32_t e = 0; e < band.edges.size(); ++e)
    for (int i = 0; i < 2; ++i) pairs.emplace_back(band.edges[e].v[i], e);
  band.vertex_edges.build(nv, pairs);
  pairs.clear();
  for (std::uint32_t f = 0; f < band.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) pairs.emplace_back(band.faces[f].v[i], f);
  band.vertex_faces.build(nv, pairs);
  pairs.clear();
  for (std::uint32_t t = 0; t < band.tets.size(); ++t)
    if (distinct(band.tets[t].v, 4))
      for (int i = 0; i < 4; ++i) pairs.emplace_back(band.tets[t].v[i], t);
  band.vertex_tets.build(nv, pairs);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_BAND_COMPLEX_H
