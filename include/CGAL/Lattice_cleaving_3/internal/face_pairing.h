// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Interface and box triangles of the output. Each stencil tetrahedron's
// faces are "halves"; two halves with the same three vertices are the two
// sides of one triangle, which is an interface triangle when the materials
// differ. Faces inside a background tetrahedron are paired on the spot
// (within its stencil); faces on a face of the background tetrahedron (a
// quadruple collapsed onto it puts interface triangles there) are paired
// after the walk, by sorting. A half seen once lies on the box or faces a
// plain background tetrahedron. Each triangle is oriented out of the
// smaller material ({a, b} with a < b; box: {a, outside} oriented out).

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_FACE_PAIRING_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_FACE_PAIRING_H

#include <CGAL/Cleaved_mesh_3.h>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Vertices of the face opposite local vertex f, oriented outwards for a
/// positively oriented tetrahedron.
constexpr int outward_face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

template <class K>
class Face_pairing {
 public:
  using Mesh = Cleaved_mesh_3<K>;
  using Index = typename Mesh::Index;

  explicit Face_pairing(Mesh& mesh) : mesh_(mesh) {}

  void reserve(std::size_t halves) { halves_.reserve(halves); }

  /// Face fo of output tetrahedron tet lies on a face of its background
  /// tetrahedron, whose other side has material neighbour_material if no
  /// stencil face pairs with it.
  void add_on_background_face(Index tet, std::uint8_t fo, std::int32_t neighbour_material) {
    halves_.push_back(make_half(tet, fo, neighbour_material));
  }

  /// Face fo of output tetrahedron tet is inside its background tetrahedron.
  void add_inside(Index tet, std::uint8_t fo) { local_.push_back(make_half(tet, fo, 0)); }

  /// Pairs the inside faces of one background tetrahedron's stencil.
  void pair_inside() {
    for (std::size_t h = 0; h < local_.size(); ++h)
      for (std::size_t g = h + 1; g < local_.size(); ++g) {
        if (!local_[h].same(local_[g])) continue;
        emit_pair(local_[h], local_[g]);
        std::swap(local_[g], local_.back());
        local_.pop_back();
        break;
      }
    local_.clear();
  }

  /// Box triangle: face fo of output tetrahedron tet, material m inside.
  void emit_box(Index tet, int fo, std::int32_t m) {
    const auto& t = mesh_.tetrahedra[tet];
    mesh_.triangles.push_back({t[std::size_t(outward_face[fo][0])], t[std::size_t(outward_face[fo][1])],
                               t[std::size_t(outward_face[fo][2])]});
    mesh_.triangle_materials.push_back({m, Mesh::outside_material});
  }

  /// Pairs the faces on background faces; `on_box(face vertices)` tells
  /// the halves seen once on the box from those facing plain tetrahedra.
  template <class On_box>
  void pair_background_faces(const On_box& on_box) {
    // Keys are unique (a face of one tetrahedron), so any sort gives this order.
    tbb::parallel_sort(halves_.begin(), halves_.end());
    for (std::size_t h = 0; h < halves_.size(); ++h) {
      const Half& x = halves_[h];
      if (h + 1 < halves_.size() && x.same(halves_[h + 1])) {
        emit_pair(x, halves_[h + 1]);
        ++h;
        continue;
      }
      const auto mx = mesh_.materials[x.tet];
      const auto& tet = mesh_.tetrahedra[x.tet];
      const std::array<Index, 3> f{tet[std::size_t(outward_face[x.face][0])],
                                   tet[std::size_t(outward_face[x.face][1])],
                                   tet[std::size_t(outward_face[x.face][2])]};
      if (on_box(f)) {
        emit_interface(x, mx, Mesh::outside_material, false);
      } else if (x.neighbour_material != mx) {
        // Seen from the plain tetrahedron when its material is the smaller.
        if (mx < x.neighbour_material)
          emit_interface(x, mx, x.neighbour_material, false);
        else
          emit_interface(x, x.neighbour_material, mx, true);
      }
    }
  }

 private:
  struct Half {
    std::uint64_t k0, k1;  // sorted vertex indices (a,b) and c
    Index tet;
    std::uint8_t face;                // local face (opposite vertex) of the tet
    std::int32_t neighbour_material;  // material across the background face if no stencil face pairs
    bool operator<(const Half& o) const {
      if (k0 != o.k0) return k0 < o.k0;
      if (k1 != o.k1) return k1 < o.k1;
      return tet < o.tet;
    }
    bool same(const Half& o) const { return k0 == o.k0 && k1 == o.k1; }
  };

  Half make_half(Index tet, std::uint8_t fo, std::int32_t nm) const {
    const auto& ids = mesh_.tetrahedra[tet];
    std::array<Index, 3> f{ids[std::size_t(outward_face[fo][0])], ids[std::size_t(outward_face[fo][1])],
                           ids[std::size_t(outward_face[fo][2])]};
    std::sort(f.begin(), f.end());
    return Half{(std::uint64_t(f[0]) << 32) | f[1], f[2], tet, fo, nm};
  }

  void emit_interface(const Half& A, std::int32_t ma, std::int32_t mb, bool flip) {
    const auto& tet = mesh_.tetrahedra[A.tet];
    std::array<Index, 3> t{tet[std::size_t(outward_face[A.face][0])],
                           tet[std::size_t(outward_face[A.face][1])],
                           tet[std::size_t(outward_face[A.face][2])]};
    if (flip) std::swap(t[1], t[2]);
    mesh_.triangles.push_back(t);
    mesh_.triangle_materials.push_back({ma, mb});
  }

  void emit_pair(const Half& x, const Half& y) {
    const auto mx = mesh_.materials[x.tet], my = mesh_.materials[y.tet];
    if (mx == my) return;
    if (mx < my)
      emit_interface(x, mx, my, false);
    else
      emit_interface(y, my, mx, false);
  }

  Mesh& mesh_;
  std::vector<Half> halves_, local_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_FACE_PAIRING_H
