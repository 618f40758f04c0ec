// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Interface and box triangles of the output. Each stencil tetrahedron's
// faces are "halves"; two halves with the same three vertices are the two
// sides of one triangle, which is an interface triangle when the materials
// differ. Faces inside a background tetrahedron are paired on the spot
// (within its stencil); faces on a face of the background tetrahedron (a
// quadruple collapsed onto it puts interface triangles there) are paired
// by sorting, and their triangles come after the walk's in the order of
// the sorted halves. A half seen once lies on the box or faces a plain
// background tetrahedron. Each triangle is oriented out of the smaller
// material ({a, b} with a < b; box: {a, outside} oriented out).
//
// The halves on background faces are the largest array of the output
// stage, the peak of a run, and 90% of them pair. So they are paired
// during the walk too, whenever their number doubles: the pairs found are
// kept as their triangles (most pair two sides of one material and give
// none), and only the halves still unpaired stay. The stream writes
// tetrahedra in increasing index order, so every half appended later
// sorts after every half of the same key held now: pairing the held ones
// greedily from the start of each run of equal keys, keeping an odd run's
// last, pairs exactly as one sort of all halves at the end would.
//
// The stream runs in chunks (tetrahedron_stream.h): each chunk fills its
// own Part, and the parts are appended in chunk order, the order of a
// serial walk.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_FACE_PAIRING_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_FACE_PAIRING_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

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

 private:
  // One side of a face: its key (sorted vertex indices) and tetrahedron.
  // 20 bytes, no padding: the halves on background faces are the largest
  // array of the output stage (4.2M on totalseg_torso at 3.1M
  // tetrahedra), each held until its other side comes. The local face is
  // not stored: it is the tetrahedron's vertex that is not in the key.
  struct Half {
    std::array<Index, 3> key;  // sorted vertex indices
    Index tet;
    std::int32_t neighbour_material;  // material across the background face if no stencil face pairs
    // Element by element: std::array's operators call memcmp here.
    bool operator<(const Half& o) const {
      for (std::size_t i = 0; i < 3; ++i)
        if (key[i] != o.key[i]) return key[i] < o.key[i];
      return tet < o.tet;
    }
    bool same(const Half& o) const { return key[0] == o.key[0] && key[1] == o.key[1] && key[2] == o.key[2]; }
  };
  static_assert(sizeof(Half) == 5 * sizeof(Index), "Half is packed");

 public:
  /// What one chunk of the stream (or of the pairing) outputs: its
  /// triangles in order, and its halves on background faces.
  struct Part {
    std::vector<typename Mesh::Triangle> triangles;
    std::vector<typename Mesh::Material_pair> materials;
    std::vector<Half> halves, local;
  };

  static constexpr std::size_t default_min_early_pairing = std::size_t(1) << 18;

  /// Halves are paired during the walk once at least `min_early_pairing`
  /// are held and their number has doubled since the last time (tests
  /// vary it: the triangles do not depend on it).
  explicit Face_pairing(Mesh& mesh, std::size_t min_early_pairing = default_min_early_pairing)
      : mesh_(mesh), min_early_pairing_(min_early_pairing), pair_early_at_(min_early_pairing) {}

 private:
  /// A triangle of a background face with the half that orders it (the
  /// first half of its pair, or the half seen once).
  struct Keyed {
    Half first;
    typename Mesh::Triangle triangle;
    typename Mesh::Material_pair materials;
    bool operator<(const Keyed& o) const { return first < o.first; }
  };

  /// What one chunk of a walk over the sorted halves outputs: its
  /// triangles in order, and the halves it leaves unpaired for later.
  struct Walk_part {
    std::vector<Keyed> triangles;
    std::vector<Half> unpaired;
  };

  static constexpr std::size_t walk_grain = std::size_t(1) << 14;

 public:
  void reserve(std::size_t halves) { halves_.reserve(halves); }

  /// Face fo of output tetrahedron tet lies on a face of its background
  /// tetrahedron, whose other side has material neighbour_material if no
  /// stencil face pairs with it.
  void add_on_background_face(Part& part, Index tet, std::uint8_t fo, std::int32_t neighbour_material) const {
    part.halves.push_back(make_half(tet, fo, neighbour_material));
  }

  /// Face fo of output tetrahedron tet is inside its background tetrahedron.
  void add_inside(Part& part, Index tet, std::uint8_t fo) const {
    part.local.push_back(make_half(tet, fo, 0));
  }

  /// Pairs the inside faces of one background tetrahedron's stencil.
  void pair_inside(Part& part) const {
    std::vector<Half>& local = part.local;
    for (std::size_t h = 0; h < local.size(); ++h)
      for (std::size_t g = h + 1; g < local.size(); ++g) {
        if (!local[h].same(local[g])) continue;
        emit_pair(part, local[h], local[g]);
        std::swap(local[g], local.back());
        local.pop_back();
        break;
      }
    local.clear();
  }

  /// Box triangle: face fo of output tetrahedron tet, material m inside.
  void emit_box(Part& part, Index tet, int fo, std::int32_t m) const {
    part.triangles.push_back(face(tet, fo));
    part.materials.push_back({m, Mesh::outside_material});
  }

  /// Appends the parts of the stream, in order: triangles to the mesh,
  /// halves to those on background faces (paired early once they have
  /// doubled). Each part is copied at its offset, in parallel.
  void append(std::vector<Part>& parts) {
    append_parts(
        parts, mesh_.triangles, [](Part & p) -> auto& { return p.triangles; });
    append_parts(
        parts, mesh_.triangle_materials, [](Part & p) -> auto& { return p.materials; });
    append_parts(
        parts, halves_, [](Part & p) -> auto& { return p.halves; });
    if (halves_.size() >= pair_early_at_) {
      pair_early();
      pair_early_at_ = std::max(min_early_pairing_, 2 * halves_.size());
    }
  }

  /// Pairs the faces on background faces; `on_box(face vertices)` tells
  /// the halves seen once on the box from those facing plain tetrahedra.
  /// `on_box` is called concurrently.
  template <class On_box>
  void pair_background_faces(const On_box& on_box) {
    std::vector<Walk_part> parts = walk_sorted_halves([&](Walk_part& part, const Half& x) {
      typename Mesh::Material_pair m;
      std::array<Index, 3> t;
      if (single_triangle(x, on_box, t, m)) part.triangles.push_back({x, t, m});
    });
    std::vector<Half>().swap(halves_);
    std::vector<Keyed> last;
    append_parts(
        parts, last, [](Walk_part & p) -> auto& { return p.triangles; });
    tbb::parallel_sort(early_.begin(), early_.end());
    // Both in the order of their first halves, which are distinct.
    const std::size_t at = mesh_.triangles.size(), n = early_.size() + last.size();
    mesh_.triangles.resize(at + n);
    mesh_.triangle_materials.resize(at + n);
    std::size_t i = 0, j = 0;
    for (std::size_t k = at; k < at + n; ++k) {
      const Keyed& next =
          (j == last.size() || (i < early_.size() && early_[i] < last[j])) ? early_[i++] : last[j++];
      mesh_.triangles[k] = next.triangle;
      mesh_.triangle_materials[k] = next.materials;
    }
    std::vector<Keyed>().swap(early_);
  }

 private:
  /// Pairs the halves held so far (see the header): their triangles join
  /// early_, the halves left unpaired stay, in order.
  void pair_early() {
    std::vector<Walk_part> parts =
        walk_sorted_halves([](Walk_part& part, const Half& x) { part.unpaired.push_back(x); });
    halves_.clear();  // keeps its capacity: the next parts of the stream refill it
    append_parts(
        parts, halves_, [](Walk_part & p) -> auto& { return p.unpaired; });
    append_parts(
        parts, early_, [](Walk_part & p) -> auto& { return p.triangles; });
  }

  /// Sorts the halves and walks them in chunks: each pair's triangle, if
  /// any, goes to its chunk's part; `single(part, half)` takes each half
  /// the walk leaves unpaired (an odd run's last).
  template <class Single>
  std::vector<Walk_part> walk_sorted_halves(const Single& single) {
    // (key, tet) is unique (the faces of one tetrahedron have distinct
    // keys), so any sort gives this order.
    tbb::parallel_sort(halves_.begin(), halves_.end());
    std::vector<Walk_part> parts(number_of_chunks(halves_.size(), walk_grain));
    parallel_chunks(halves_.size(), walk_grain, [&](std::size_t b, std::size_t e) {
      Walk_part& part = parts[b / walk_grain];
      for (std::size_t h = first_unpaired(b); h < e; ++h) {
        const Half& x = halves_[h];
        if (h + 1 < halves_.size() && x.same(halves_[h + 1])) {
          typename Mesh::Material_pair m;
          std::array<Index, 3> t;
          if (pair_triangle(x, halves_[h + 1], t, m)) part.triangles.push_back({x, t, m});
          ++h;
          continue;
        }
        single(part, x);
      }
    });
    return parts;
  }

  /// Copies field(part) of every part, in order, at the end of `out`.
  template <class T, class P, class Field>
  static void append_parts(std::vector<P>& parts, std::vector<T>& out, const Field& field) {
    std::vector<std::size_t> offset(parts.size() + 1, out.size());
    for (std::size_t c = 0; c < parts.size(); ++c) offset[c + 1] = offset[c] + field(parts[c]).size();
    out.resize(offset.back());
    parallel_chunks(parts.size(), 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) {
        std::vector<T>& from = field(parts[c]);
        std::copy(from.begin(), from.end(), out.begin() + std::ptrdiff_t(offset[c]));
        std::vector<T>().swap(from);
      }
    });
  }

  /// The first half at or after b that the serial walk does not consume as
  /// the second of a pair: the walk pairs equal keys greedily from the start
  /// of each run of equal keys.
  std::size_t first_unpaired(std::size_t b) const {
    std::size_t run = b;
    while (run > 0 && halves_[run - 1].same(halves_[b])) --run;
    return (b - run) % 2 == 1 ? b + 1 : b;
  }

  /// The triangle of a half seen once, if it is one: on the box, or
  /// between two materials.
  template <class On_box>
  bool single_triangle(const Half& x, const On_box& on_box, std::array<Index, 3>& t,
                       typename Mesh::Material_pair& m) const {
    const auto mx = mesh_.materials[x.tet];
    if (on_box(face(x.tet, local_face(x))))
      return interface_triangle(x, mx, Mesh::outside_material, false, t, m);
    if (x.neighbour_material == mx) return false;
    // Seen from the plain tetrahedron when its material is the smaller.
    if (mx < x.neighbour_material) return interface_triangle(x, mx, x.neighbour_material, false, t, m);
    return interface_triangle(x, x.neighbour_material, mx, true, t, m);
  }

  /// Vertices of face fo of output tetrahedron tet, oriented outwards.
  std::array<Index, 3> face(Index tet, int fo) const {
    const auto& ids = mesh_.tetrahedra[tet];
    return {ids[std::size_t(outward_face[fo][0])], ids[std::size_t(outward_face[fo][1])],
            ids[std::size_t(outward_face[fo][2])]};
  }

  Half make_half(Index tet, std::uint8_t fo, std::int32_t nm) const {
    std::array<Index, 3> f = face(tet, fo);
    std::sort(f.begin(), f.end());
    return Half{f, tet, nm};
  }

  /// The local face of h in its tetrahedron: the vertex not in its key
  /// (the four vertices of an output tetrahedron are distinct).
  int local_face(const Half& h) const {
    const auto& ids = mesh_.tetrahedra[h.tet];
    for (int v = 0; v < 3; ++v)
      if (!std::binary_search(h.key.begin(), h.key.end(), ids[std::size_t(v)])) return v;
    return 3;
  }

  /// Face of A between materials ma (the side it is oriented out of) and mb.
  bool interface_triangle(const Half& A, std::int32_t ma, std::int32_t mb, bool flip, std::array<Index, 3>& t,
                          typename Mesh::Material_pair& m) const {
    t = face(A.tet, local_face(A));
    if (flip) std::swap(t[1], t[2]);
    m = {ma, mb};
    return true;
  }

  /// The triangle between the two sides x and y of a face, if their
  /// materials differ.
  bool pair_triangle(const Half& x, const Half& y, std::array<Index, 3>& t,
                     typename Mesh::Material_pair& m) const {
    const auto mx = mesh_.materials[x.tet], my = mesh_.materials[y.tet];
    if (mx == my) return false;
    return mx < my ? interface_triangle(x, mx, my, false, t, m) : interface_triangle(y, my, mx, false, t, m);
  }

  void emit_pair(Part& part, const Half& x, const Half& y) const {
    typename Mesh::Material_pair m;
    std::array<Index, 3> t;
    if (!pair_triangle(x, y, t, m)) return;
    part.triangles.push_back(t);
    part.materials.push_back(m);
  }

  Mesh& mesh_;
  std::vector<Half> halves_;  // on background faces, not paired yet
  std::vector<Keyed> early_;  // triangles of the pairs found during the walk
  std::size_t min_early_pairing_, pair_early_at_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_FACE_PAIRING_H
