// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The band: the explicit, sparse part of the lattice where materials change.
//
// Only lattice tetrahedra whose four vertex labels are not all equal ("cut"
// tetrahedra) are stored, with their edges, faces and vertices, plus the
// interface points (cuts on edges, triples on faces, quadruples in
// tetrahedra). Everything else stays implicit in BCC_lattice_3. Records are
// flat arrays indexed by 32-bit integers; adjacency is in CSR arrays.
//
// Interface points live in one table. A point is either a root (it has its
// own position) or snapped: `parent` names the lower-order point it was
// merged into, and find() follows the chain. Lattice vertices are roots
// forever (they warp, they never snap).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_BAND_COMPLEX_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_BAND_COMPLEX_H

#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>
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
  std::uint32_t v[2];          // band vertices, v[0] has the smaller lattice id
  std::int32_t cut = no_point;  // real cut point, or no_point when both ends agree
  float alpha = 0;              // violation threshold of this edge type
};

struct Band_face {
  std::uint32_t v[3];             // band vertices in increasing lattice id
  std::uint32_t e[3];             // e[i] is the edge opposite v[i]
  std::int32_t triple = no_point;  // real triple point (three labels), else no_point
};

// Local edge i of a tetrahedron joins local vertices tet_edge[i][0..1].
constexpr int tet_edge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
inline int local_edge(int i, int j) {
  if (i > j) std::swap(i, j);
  static const int table[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
  return table[i][j];
}

struct Band_tet {
  Tet_id id = 0;
  std::uint32_t v[4];  // band vertices, positively oriented
  std::uint32_t e[6];  // local edge order tet_edge
  std::uint32_t f[4];  // f[i] is the face opposite v[i]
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
  std::unordered_map<Vertex_id, std::uint32_t> vertex_index;  // lattice id -> band vertex

  Csr vertex_edges, vertex_faces, vertex_tets, edge_faces, edge_tets;

  std::int32_t find(std::int32_t p) const {
    while (points[std::size_t(p)].parent != no_point) p = points[std::size_t(p)].parent;
    return p;
  }
  const Vec3& position(std::int32_t p) const { return points[std::size_t(find(p))].pos; }
  bool is_root(std::int32_t p) const { return points[std::size_t(p)].parent == no_point; }
  Label label(std::uint32_t band_vertex) const { return vertices[band_vertex].label; }
  Vertex_id lattice_id(std::uint32_t band_vertex) const { return vertices[band_vertex].id; }

  std::size_t memory_bytes() const {
    auto csr = [](const Csr& c) { return (c.start.capacity() + c.data.capacity()) * sizeof(std::uint32_t); };
    return vertices.capacity() * sizeof(Band_vertex) + edges.capacity() * sizeof(Band_edge) +
           faces.capacity() * sizeof(Band_face) + tets.capacity() * sizeof(Band_tet) +
           points.capacity() * sizeof(Band_point) + vertex_index.size() * 32 + csr(vertex_edges) +
           csr(vertex_faces) + csr(vertex_tets) + csr(edge_faces) + csr(edge_tets);
  }
};

struct Face_key_hash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
    std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (k[1] + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
    h ^= (k[2] + 0x85EBCA77C2B2AE63ull + (h << 6) + (h >> 2));
    return std::size_t(h);
  }
};

/// Builds the band from the vertex labels: collects the cut lattice
/// tetrahedra (in increasing lattice id, so everything downstream is
/// deterministic), their vertices, edges and faces, and the adjacency.
inline void build_band(const BCC_lattice_3& lattice, const std::vector<Label>& labels, double alpha_short,
                       double alpha_long, Band_complex& band) {
  const auto& n = lattice.cells();
  std::vector<Tet_id> cut_tets;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (std::uint64_t iv = 0; iv < n[w]; ++iv)
      for (std::uint64_t iu = 0; iu < n[u]; ++iu)
        for (std::uint64_t ca = 0; ca <= n[a]; ++ca)
          for (int e = 0; e < 4; ++e) {
            const auto t = lattice.tetrahedron(a, ca, iu, iv, e);
            const Label l0 = labels[t[0]];
            if (labels[t[1]] != l0 || labels[t[2]] != l0 || labels[t[3]] != l0)
              cut_tets.push_back(lattice.tet_id(a, ca, iu, iv, e));
          }
  }
  std::sort(cut_tets.begin(), cut_tets.end());

  // Band vertices, sorted by lattice id.
  std::vector<Vertex_id> vids;
  vids.reserve(cut_tets.size() * 4);
  for (Tet_id t : cut_tets)
    for (Vertex_id v : lattice.tetrahedron(t)) vids.push_back(v);
  std::sort(vids.begin(), vids.end());
  vids.erase(std::unique(vids.begin(), vids.end()), vids.end());
  band.vertices.resize(vids.size());
  band.points.resize(vids.size());
  band.vertex_index.reserve(vids.size() * 2);
  for (std::size_t i = 0; i < vids.size(); ++i) {
    Band_vertex& bv = band.vertices[i];
    bv.id = vids[i];
    bv.original = lattice.position(vids[i]);
    bv.label = labels[vids[i]];
    bv.fixed_axes = std::uint8_t(lattice.fixed_axes(vids[i]));
    band.points[i].pos = bv.original;
    band.points[i].owner = std::uint32_t(i);
    band.points[i].kind = Point_kind::VERTEX;
    band.vertex_index.emplace(vids[i], std::uint32_t(i));
  }

  std::unordered_map<std::uint64_t, std::uint32_t> edge_index;
  std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, Face_key_hash> face_index;
  edge_index.reserve(cut_tets.size() * 3);
  face_index.reserve(cut_tets.size() * 3);
  auto get_edge = [&](std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);  // band indices follow lattice id order
    const std::uint64_t key = (std::uint64_t(a) << 32) | b;
    auto it = edge_index.find(key);
    if (it != edge_index.end()) return it->second;
    Band_edge e;
    e.v[0] = a;
    e.v[1] = b;
    e.alpha = float(lattice.is_long_edge(band.vertices[a].id, band.vertices[b].id) ? alpha_long : alpha_short);
    band.edges.push_back(e);
    const std::uint32_t idx = std::uint32_t(band.edges.size() - 1);
    edge_index.emplace(key, idx);
    return idx;
  };
  auto get_face = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    std::array<std::uint32_t, 3> k{a, b, c};
    std::sort(k.begin(), k.end());
    auto it = face_index.find(k);
    if (it != face_index.end()) return it->second;
    Band_face f;
    for (int i = 0; i < 3; ++i) f.v[i] = k[std::size_t(i)];
    for (int i = 0; i < 3; ++i) f.e[i] = get_edge(k[std::size_t((i + 1) % 3)], k[std::size_t((i + 2) % 3)]);
    band.faces.push_back(f);
    const std::uint32_t idx = std::uint32_t(band.faces.size() - 1);
    face_index.emplace(k, idx);
    return idx;
  };

  band.tets.resize(cut_tets.size());
  for (std::size_t ti = 0; ti < cut_tets.size(); ++ti) {
    Band_tet& bt = band.tets[ti];
    bt.id = cut_tets[ti];
    const auto lv = lattice.tetrahedron(cut_tets[ti]);
    for (int i = 0; i < 4; ++i) bt.v[i] = band.vertex_index.at(lv[std::size_t(i)]);
    for (int i = 0; i < 6; ++i) bt.e[i] = get_edge(bt.v[tet_edge[i][0]], bt.v[tet_edge[i][1]]);
    for (int i = 0; i < 4; ++i) bt.f[i] = get_face(bt.v[(i + 1) % 4], bt.v[(i + 2) % 4], bt.v[(i + 3) % 4]);
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const std::size_t nv = band.vertices.size();
  pairs.clear();
  for (std::uint32_t e = 0; e < band.edges.size(); ++e)
    for (int i = 0; i < 2; ++i) pairs.emplace_back(band.edges[e].v[i], e);
  band.vertex_edges.build(nv, pairs);
  pairs.clear();
  for (std::uint32_t f = 0; f < band.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) pairs.emplace_back(band.faces[f].v[i], f);
  band.vertex_faces.build(nv, pairs);
  pairs.clear();
  for (std::uint32_t t = 0; t < band.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) pairs.emplace_back(band.tets[t].v[i], t);
  band.vertex_tets.build(nv, pairs);
  pairs.clear();
  for (std::uint32_t f = 0; f < band.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) pairs.emplace_back(band.faces[f].e[i], f);
  band.edge_faces.build(band.edges.size(), pairs);
  pairs.clear();
  for (std::uint32_t t = 0; t < band.tets.size(); ++t)
    for (int i = 0; i < 6; ++i) pairs.emplace_back(band.tets[t].e[i], t);
  band.edge_tets.build(band.edges.size(), pairs);
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_BAND_COMPLEX_H
