// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The pairing of the output's faces on background faces
// (internal/face_pairing.h): the triangles against a pairing by a map of
// face keys, and the same triangles in the same order whether the halves
// are paired during the walk (at any threshold) or all at the end.

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Lattice_cleaving_3/internal/face_pairing.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <tuple>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;
using Index = Mesh::Index;
using Pairing = CGAL::Lattice_cleaving_3::internal::Face_pairing<K>;
using CGAL::Lattice_cleaving_3::internal::outward_face;

/// A conforming mesh of n^3 cubes, six tetrahedra each (Kuhn), with
/// random materials; a random 70% of the tetrahedra are "band" ones, whose
/// faces all go to the pairing, the others stay plain (their faces are
/// only the neighbour material of the band faces next to them).
struct Cube_mesh {
  int n;
  Mesh mesh;
  std::vector<bool> band;
  std::vector<Index> neighbour;  // across face 4 t + f, or no_neighbour
  static constexpr Index no_neighbour = std::numeric_limits<Index>::max();

  Cube_mesh(int cubes, unsigned seed) : n(cubes) {
    std::mt19937 random(seed);
    auto id = [&](int i, int j, int k) { return Index((k * (n + 1) + j) * (n + 1) + i); };
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          for (const auto& p : perms) {
            std::array<int, 3> c{i, j, k};
            std::array<Index, 4> t;
            t[0] = id(c[0], c[1], c[2]);
            for (int s = 0; s < 3; ++s) {
              ++c[std::size_t(p[s])];
              t[std::size_t(s) + 1] = id(c[0], c[1], c[2]);
            }
            mesh.tetrahedra.push_back(t);
            mesh.materials.push_back(Mesh::Material(random() % 3));
            band.push_back(random() % 10 < 7);
          }
    std::map<std::array<Index, 3>, std::vector<Index>> by_key;
    for (Index t = 0; t < mesh.tetrahedra.size(); ++t)
      for (int f = 0; f < 4; ++f) by_key[key(t, f)].push_back(t);
    neighbour.assign(4 * mesh.tetrahedra.size(), no_neighbour);
    for (Index t = 0; t < mesh.tetrahedra.size(); ++t)
      for (int f = 0; f < 4; ++f)
        for (Index u : by_key[key(t, f)])
          if (u != t) neighbour[4 * t + Index(f)] = u;
  }

  std::array<Index, 3> face(Index t, int f) const {
    const auto& v = mesh.tetrahedra[t];
    return {v[std::size_t(outward_face[f][0])], v[std::size_t(outward_face[f][1])],
            v[std::size_t(outward_face[f][2])]};
  }
  std::array<Index, 3> key(Index t, int f) const {
    std::array<Index, 3> k = face(t, f);
    std::sort(k.begin(), k.end());
    return k;
  }
  bool on_box(const std::array<Index, 3>& f) const {
    // A face on the box has its three grid points on one box plane.
    for (int a = 0; a < 3; ++a)
      for (int c : {0, n}) {
        auto coordinate = [&](Index v) {
          const int w = n + 1;
          const int xyz[3] = {int(v) % w, (int(v) / w) % w, int(v) / (w * w)};
          return xyz[a];
        };
        if (coordinate(f[0]) == c && coordinate(f[1]) == c && coordinate(f[2]) == c) return true;
      }
    return false;
  }
};

using Triangles = std::vector<std::tuple<std::array<Index, 3>, Mesh::Material, Mesh::Material>>;

/// Feeds the band tetrahedra's faces to a pairing in parts of random
/// sizes (as the stream does), then pairs what is left.
Triangles paired(const Cube_mesh& cubes, std::size_t min_early_pairing, unsigned seed) {
  Mesh mesh = cubes.mesh;
  Pairing pairing(mesh, min_early_pairing);
  std::mt19937 random(seed);
  const Index nt = Index(mesh.tetrahedra.size());
  for (Index t = 0; t < nt;) {
    const Index end = std::min<Index>(nt, t + 1 + Index(random() % 20000));
    std::vector<Pairing::Part> parts(3);
    for (; t < end; ++t) {
      if (!cubes.band[t]) continue;
      // Spread over the three parts of one append in no stream order: the
      // halves of one append are sorted together, so it must not matter.
      Pairing::Part& part = parts[t % 3];
      for (std::uint8_t f = 0; f < 4; ++f) {
        const Index u = cubes.neighbour[4 * t + f];
        pairing.add_on_background_face(part, t, f, u == Cube_mesh::no_neighbour ? -7 : mesh.materials[u]);
      }
    }
    pairing.append(parts);
  }
  pairing.pair_background_faces([&](const std::array<Index, 3>& f) { return cubes.on_box(f); });
  Triangles out;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    out.emplace_back(mesh.triangles[i], mesh.triangle_materials[i][0], mesh.triangle_materials[i][1]);
  return out;
}

/// The triangles face by face: each face of a band tetrahedron once, from
/// the side of the smaller material (the box: {material, outside}).
Triangles expected(const Cube_mesh& cubes) {
  const Mesh& mesh = cubes.mesh;
  Triangles out;
  for (Index t = 0; t < mesh.tetrahedra.size(); ++t) {
    if (!cubes.band[t]) continue;
    for (int f = 0; f < 4; ++f) {
      const Index u = cubes.neighbour[4 * std::size_t(t) + std::size_t(f)];
      const Mesh::Material m = mesh.materials[t];
      if (u == Cube_mesh::no_neighbour) {
        out.emplace_back(cubes.face(t, f), m, Mesh::outside_material);
        continue;
      }
      const Mesh::Material mu = mesh.materials[u];
      if (mu == m) continue;
      if (m < mu) {
        out.emplace_back(cubes.face(t, f), m, mu);
      } else if (!cubes.band[u]) {
        std::array<Index, 3> flipped = cubes.face(t, f);
        std::swap(flipped[1], flipped[2]);
        out.emplace_back(flipped, mu, m);
      }
    }
  }
  return out;
}

/// The triangle's vertices up to rotation (orientation kept).
Triangles canonical(Triangles triangles) {
  for (auto& t : triangles) {
    auto& v = std::get<0>(t);
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
  }
  std::sort(triangles.begin(), triangles.end());
  return triangles;
}

TEST(FacePairing, TrianglesOfEveryBackgroundFace) {
  const Cube_mesh cubes(12, 1);
  const Triangles got = paired(cubes, std::numeric_limits<std::size_t>::max(), 2);
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(canonical(got), canonical(expected(cubes)));
}

TEST(FacePairing, EarlyPairingGivesTheSameTrianglesInTheSameOrder) {
  // 30^3 cubes: about 450k halves, so the default threshold pairs early too.
  const Cube_mesh cubes(30, 3);
  const Triangles at_the_end = paired(cubes, std::numeric_limits<std::size_t>::max(), 4);
  EXPECT_EQ(canonical(at_the_end), canonical(expected(cubes)));
  for (std::size_t threshold : {std::size_t(1), std::size_t(1000), Pairing::default_min_early_pairing})
    EXPECT_EQ(paired(cubes, threshold, 4), at_the_end) << "threshold " << threshold;
}

}  // namespace
