// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Output assembly: walks every lattice tetrahedron once, in lattice order.
// A tetrahedron outside the band is output as it is (its vertices may have
// warped); a band tetrahedron is replaced by its generalized stencil.
// Lattice vertex v becomes mesh vertex v, so vertex sharing is free; the
// interface points that survive are appended after them in order of first
// use. Interface triangles are found inside each band tetrahedron (they
// never lie on lattice faces: both sides of a stencil triangle (v_i, cut,
// triple) have material label(v_i)); box-boundary triangles come from the
// lattice faces on the box.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_MESH_BUILDER_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_MESH_BUILDER_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/band_complex.h>
#include <CGAL/Lattice_cleaving_3/internal/generalized_stencil.h>
#include <CGAL/Lattice_cleaving_3/internal/graded_octree.h>

#include <functional>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

template <class K, class Material_of>
void build_mesh(const BCC_lattice_3& lattice, const std::vector<Label>& labels, Band_complex& band,
                Generalized_stencil& stencil, const Material_of& material_of, const Graded_octree* octree,
                Cleaved_mesh_3<K>& mesh, Cleaving_statistics& stats,
                const std::function<void(double)>& progress) {
  using Index = typename Cleaved_mesh_3<K>::Index;
  using Point_3 = typename K::Point_3;
  mesh.clear();
  const std::uint64_t nv = lattice.number_of_vertices();
  const std::uint64_t nt = lattice.number_of_tetrahedra();

  std::vector<Vec3> extra;  // positions of the appended points
  std::vector<std::int32_t> out_index(band.points.size(), -1);
  auto index_of = [&](std::int32_t p) -> Index {
    const Band_point& bp = band.points[std::size_t(p)];
    if (bp.kind == Point_kind::VERTEX) return Index(band.vertices[bp.owner].id);
    if (std::size_t(p) >= out_index.size()) out_index.resize(band.points.size(), -1);
    std::int32_t& o = out_index[std::size_t(p)];
    if (o < 0) {
      o = std::int32_t(extra.size());
      extra.push_back(bp.pos);
    }
    return Index(nv + std::uint64_t(o));
  };

  // Reserve once: growing these arrays by doubling costs copies and, on
  // virtual machines, many page faults.
  mesh.tetrahedra.reserve(std::size_t(octree ? octree->estimated_tetrahedra(stats.cut_tetrahedra)
                                             : nt - stats.cut_tetrahedra + 12 * stats.cut_tetrahedra));
  mesh.materials.reserve(mesh.tetrahedra.capacity());

  std::vector<Stencil_tet> cone;
  // Faces of stencil tetrahedra that lie on a face of their lattice
  // tetrahedron are paired after the walk (a quadruple collapsed onto a
  // lattice face puts interface triangles there); faces inside a lattice
  // tetrahedron are paired on the spot.
  struct Half {
    std::uint64_t k0, k1;  // sorted vertex indices (a,b) and c
    Index tet;
    std::uint8_t face;                // local face (opposite vertex) of the tet
    std::int32_t neighbour_material;  // material across the lattice face if no stencil face pairs
    bool operator<(const Half& o) const {
      if (k0 != o.k0) return k0 < o.k0;
      if (k1 != o.k1) return k1 < o.k1;
      return tet < o.tet;
    }
    bool same(const Half& o) const { return k0 == o.k0 && k1 == o.k1; }
  };
  auto make_half = [](std::array<Index, 3> f, Index tet, std::uint8_t face, std::int32_t nm) {
    std::sort(f.begin(), f.end());
    return Half{(std::uint64_t(f[0]) << 32) | f[1], f[2], tet, face, nm};
  };
  static const int outward[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::vector<Half> halves, local;
  halves.reserve(std::size_t(8 * stats.cut_tetrahedra));
  // An interface triangle, oriented out of the smaller material's side.
  auto emit_interface = [&](const Half& A, std::int32_t ma, std::int32_t mb, bool flip) {
    const auto& tet = mesh.tetrahedra[A.tet];
    std::array<Index, 3> t{tet[std::size_t(outward[A.face][0])], tet[std::size_t(outward[A.face][1])],
                           tet[std::size_t(outward[A.face][2])]};
    if (flip) std::swap(t[1], t[2]);
    mesh.triangles.push_back(t);
    mesh.triangle_materials.push_back({ma, mb});
  };
  auto emit_pair = [&](const Half& x, const Half& y) {
    const auto mx = mesh.materials[x.tet], my = mesh.materials[y.tet];
    if (mx == my) return;
    if (mx < my)
      emit_interface(x, mx, my, false);
    else
      emit_interface(y, my, mx, false);
  };

  std::size_t next_band = 0;
  // Lattice order: axis, then cell rows, then the plane index, then the
  // edge; tet ids increase along this walk (no division per tetrahedron).
  auto visit = [&](std::uint64_t t, int a, std::uint64_t ca, std::uint64_t iu, std::uint64_t iv, int e) {
    const auto lv = lattice.tetrahedron(a, ca, iu, iv, e);
    int box_face = -1;  // local face of the lattice tet lying on the box
    if (lattice.kind(lv[0]) == BCC_lattice_3::Kind::BOUNDARY_CENTRE) box_face = 1;
    if (lattice.kind(lv[1]) == BCC_lattice_3::Kind::BOUNDARY_CENTRE) box_face = 0;

    if (next_band < band.tets.size() && band.tets[next_band].id == t) {
      const std::uint32_t bt = std::uint32_t(next_band++);
      cone.clear();
      if (!stencil.stencil(bt, cone)) ++stats.unresolved_tetrahedra;
      local.clear();
      const Band_tet& B = band.tets[bt];
      for (std::uint32_t c = 0; c < cone.size(); ++c) {
        const Stencil_tet& st = cone[c];
        std::array<Index, 4> ids;
        for (int i = 0; i < 4; ++i) ids[std::size_t(i)] = index_of(st.p[std::size_t(i)]);
        const Index tet = Index(mesh.tetrahedra.size());
        mesh.tetrahedra.push_back(ids);
        mesh.materials.push_back(material_of(band.vertices[st.material_vertex].label));
        for (std::uint8_t fo = 0; fo < 4; ++fo) {
          const std::array<Index, 3> f{ids[std::size_t(outward[fo][0])], ids[std::size_t(outward[fo][1])],
                                       ids[std::size_t(outward[fo][2])]};
          if (st.on_lattice_face & (1u << fo)) {
            const int l = st.lattice_face[fo];
            halves.push_back(make_half(f, tet, fo, material_of(band.vertices[B.v[(l + 1) % 4]].label)));
          } else {
            local.push_back(make_half(f, tet, fo, 0));
          }
        }
      }
      for (std::size_t h = 0; h < local.size(); ++h)
        for (std::size_t g = h + 1; g < local.size(); ++g) {
          if (!local[h].same(local[g])) continue;
          emit_pair(local[h], local[g]);
          std::swap(local[g], local.back());
          local.pop_back();
          break;
        }
      return;
    }

    std::array<Index, 4> ids{Index(lv[0]), Index(lv[1]), Index(lv[2]), Index(lv[3])};
    mesh.tetrahedra.push_back(ids);
    const auto m = material_of(labels[lv[0]]);
    mesh.materials.push_back(m);
    if (box_face >= 0)
      mesh.triangles.push_back({ids[std::size_t(outward[box_face][0])],
                                ids[std::size_t(outward[box_face][1])],
                                ids[std::size_t(outward[box_face][2])]}),
          mesh.triangle_materials.push_back({m, Cleaved_mesh_3<K>::outside_material});
  };
  const auto& n = lattice.cells();
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (std::uint64_t iv = 0; iv < n[std::size_t(w)]; ++iv) {
      if (progress) progress(double(a * n[std::size_t(w)] + iv) / double(3 * n[std::size_t(w)]));
      for (std::uint64_t iu = 0; iu < n[std::size_t(u)]; ++iu)
        for (std::uint64_t ca = 0; ca <= n[std::size_t(a)]; ++ca) {
          if (octree && !octree->is_fine(a, ca, iu, iv)) continue;  // the octree's: no band tet there
          for (int e = 0; e < 4; ++e) visit(lattice.tet_id(a, ca, iu, iv, e), a, ca, iu, iv, e);
        }
    }
  }

  // Position of a mesh index before compaction.
  auto position = [&](Index v) -> Vec3 {
    if (v >= nv) return extra[std::size_t(v - nv)];
    const std::int64_t b = band.band_vertex(v);
    return b >= 0 ? band.points[std::size_t(b)].pos : lattice.position(v);
  };

  if (octree) {
    // Coarse and transition tetrahedra; their vertices never warped.
    auto tet_out = [&](Vertex_id a, Vertex_id b, Vertex_id c, Vertex_id d) {
      std::array<Index, 4> ids{Index(a), Index(b), Index(c), Index(d)};
      if (orientation_3(lattice.position(a), lattice.position(b), lattice.position(c), lattice.position(d)) ==
          CGAL::NEGATIVE)
        std::swap(ids[2], ids[3]);
      mesh.tetrahedra.push_back(ids);
      mesh.materials.push_back(material_of(labels[a]));
    };
    auto box_out = [&](Vertex_id a, Vertex_id b, Vertex_id c, Vertex_id opposite) {
      std::array<Index, 3> t{Index(a), Index(b), Index(c)};
      if (orientation_3(lattice.position(a), lattice.position(b), lattice.position(c),
                        lattice.position(opposite)) == CGAL::POSITIVE)
        std::swap(t[1], t[2]);  // the normal points out of the box
      mesh.triangles.push_back(t);
      mesh.triangle_materials.push_back({material_of(labels[opposite]), Cleaved_mesh_3<K>::outside_material});
    };
    octree->tetrahedra(tet_out, box_out);
  }

  std::sort(halves.begin(), halves.end());
  // A lattice-face stencil face seen once lies on the box, or faces a
  // plain lattice tetrahedron (whose material is that of the lattice face).
  auto on_box = [&](const Half& x) {
    const auto& tet = mesh.tetrahedra[x.tet];
    const Index f[3] = {tet[std::size_t(outward[x.face][0])], tet[std::size_t(outward[x.face][1])],
                        tet[std::size_t(outward[x.face][2])]};
    for (int a = 0; a < 3; ++a)
      for (double c : {lattice.lo()[std::size_t(a)], lattice.hi()[std::size_t(a)]})
        if (position(f[0])[std::size_t(a)] == c && position(f[1])[std::size_t(a)] == c &&
            position(f[2])[std::size_t(a)] == c)
          return true;
    return false;
  };
  for (std::size_t h = 0; h < halves.size(); ++h) {
    const Half& x = halves[h];
    if (h + 1 < halves.size() && x.same(halves[h + 1])) {
      emit_pair(x, halves[h + 1]);
      ++h;
      continue;
    }
    const auto mx = mesh.materials[x.tet];
    if (on_box(x)) {
      emit_interface(x, mx, Cleaved_mesh_3<K>::outside_material, false);
    } else if (x.neighbour_material != mx) {
      // Seen from the plain tetrahedron when its material is the smaller.
      if (mx < x.neighbour_material)
        emit_interface(x, mx, x.neighbour_material, false);
      else
        emit_interface(x, x.neighbour_material, mx, true);
    }
  }

  // Points. A graded mesh does not use the fine lattice vertices inside
  // coarse cells: renumber the used ones, in lattice order.
  if (octree) {
    std::vector<Index> remap(std::size_t(nv), Index(-1));
    for (const auto& t : mesh.tetrahedra)
      for (Index v : t)
        if (v < nv) remap[v] = 0;
    Index next = 0;
    for (std::uint64_t v = 0; v < nv; ++v)
      if (remap[std::size_t(v)] == 0) remap[std::size_t(v)] = next++;
    auto apply = [&](Index v) { return v < nv ? remap[v] : Index(next + (v - nv)); };
    for (auto& t : mesh.tetrahedra)
      for (Index& v : t) v = apply(v);
    for (auto& t : mesh.triangles)
      for (Index& v : t) v = apply(v);
    mesh.points.resize(std::size_t(next) + extra.size());
    for (std::uint64_t v = 0; v < nv; ++v)
      if (remap[std::size_t(v)] != Index(-1)) {
        const Vec3 p = lattice.position(v);
        mesh.points[remap[std::size_t(v)]] = Point_3(p[0], p[1], p[2]);
      }
    for (const Band_vertex& bv : band.vertices) {
      const Vec3& p = band.points[std::size_t(&bv - band.vertices.data())].pos;
      mesh.points[remap[std::size_t(bv.id)]] = Point_3(p[0], p[1], p[2]);
    }
    for (std::size_t i = 0; i < extra.size(); ++i)
      mesh.points[std::size_t(next) + i] = Point_3(extra[i][0], extra[i][1], extra[i][2]);
  } else {
    mesh.points.resize(std::size_t(nv + extra.size()));
    for (std::uint64_t v = 0; v < nv; ++v) {
      const Vec3 p = lattice.position(v);
      mesh.points[std::size_t(v)] = Point_3(p[0], p[1], p[2]);
    }
    for (const Band_vertex& bv : band.vertices) {
      const Vec3& p = band.points[std::size_t(&bv - band.vertices.data())].pos;
      mesh.points[std::size_t(bv.id)] = Point_3(p[0], p[1], p[2]);
    }
    for (std::size_t i = 0; i < extra.size(); ++i)
      mesh.points[std::size_t(nv + i)] = Point_3(extra[i][0], extra[i][1], extra[i][2]);
  }
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_MESH_BUILDER_H
