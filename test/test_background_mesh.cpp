// Both models of BackgroundMesh_3 (the uniform BCC lattice and the
// adaptive octree lattice): positively oriented tetrahedra (exact
// predicate), conformity (every interior triangle shared by exactly two
// tetrahedra, every box triangle by one, and those are the box faces the
// mesh reports), volume = box volume, incidences, edge classes; the
// octree's 2:1 balance and its level-0 identity with the BCC lattice.

#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/Octree_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/tetrahedron_budget.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

namespace {

using namespace CGAL::Lattice_cleaving_3::internal;

double volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return vdot(b - a, vcross(c - a, d - a)) / 6;
}

/// Checks the BackgroundMesh_3 contract on a model.
template <class M>
void expect_conforming(const M& m) {
  const Vec3 lo = m.lo(), hi = m.hi();
  double total = 0;
  std::map<std::array<Vertex_id, 3>, int> faces;
  std::set<std::array<Vertex_id, 3>> reported_box;
  std::vector<std::vector<Tet_id>> incident(std::size_t(m.number_of_vertices()));
  Tet_id expected = 0;
  std::size_t inverted = 0;
  m.for_each_tetrahedron(
      [&](Tet_id t, const std::array<Vertex_id, 4>& v) {
        ASSERT_EQ(t, expected++);
        ASSERT_EQ(v, m.tetrahedron(t));
        const Vec3 p[4] = {m.position(v[0]), m.position(v[1]), m.position(v[2]), m.position(v[3])};
        if (orientation_3(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE) ++inverted;
        total += volume(p[0], p[1], p[2], p[3]);
        for (int f = 0; f < 4; ++f) {
          std::array<Vertex_id, 3> k{v[std::size_t((f + 1) % 4)], v[std::size_t((f + 2) % 4)],
                                     v[std::size_t((f + 3) % 4)]};
          std::sort(k.begin(), k.end());
          ++faces[k];
          if (m.box_face(t, v) == f) reported_box.insert(k);
        }
        for (Vertex_id x : v) incident[std::size_t(x)].push_back(t);
      },
      [](double) {});
  EXPECT_EQ(inverted, 0u);
  EXPECT_EQ(expected, m.number_of_tetrahedra());
  const double box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  EXPECT_NEAR(total, box, 1e-10 * box);  // a sum of many rounded volumes
  std::size_t on_box = 0, bad = 0;
  for (const auto& [k, count] : faces) {
    bool boxed = false;
    for (std::size_t a = 0; a < 3; ++a)
      for (double c : {lo[a], hi[a]})
        boxed = boxed || (m.position(k[0])[a] == c && m.position(k[1])[a] == c && m.position(k[2])[a] == c);
    if (boxed) {
      ++on_box;
      if (count != 1 || !reported_box.count(k)) ++bad;
    } else if (count != 2) {
      ++bad;
    }
  }
  EXPECT_EQ(bad, 0u) << "non-conforming or unreported box faces";
  EXPECT_EQ(on_box, reported_box.size());
  std::vector<Tet_id> out;
  for (Vertex_id v = 0; v < m.number_of_vertices(); ++v) {
    out.clear();
    m.incident_tetrahedra(v, out);
    std::sort(out.begin(), out.end());
    ASSERT_EQ(out, incident[std::size_t(v)]) << "incidence of vertex " << v;
    ASSERT_FALSE(out.empty()) << "unused vertex " << v;
    const Vec3 p = m.position(v);
    for (std::size_t a = 0; a < 3; ++a) {
      const bool on = p[a] == lo[a] || p[a] == hi[a];
      EXPECT_EQ(on, bool(m.fixed_axes(v) & (1u << a)));
    }
  }
}

TEST(BackgroundMesh, BccLatticeConforms) {
  expect_conforming(BCC_lattice_3({0, 0, 0}, {1, 1, 1}, 0.25));
  expect_conforming(BCC_lattice_3({-1, 0.5, 2}, {0.03, 1.11, 2.47}, 0.1));
}

TEST(BackgroundMesh, BccEdgeClasses) {
  const BCC_lattice_3 m({0, 0, 0}, {1, 1, 1}, 0.5);
  std::map<Edge_class, std::set<double>> lengths;
  for (Tet_id t = 0; t < m.number_of_tetrahedra(); ++t) {
    const auto v = m.tetrahedron(t);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double l =
            std::sqrt(squared_length(m.position(v[std::size_t(i)]) - m.position(v[std::size_t(j)])));
        lengths[m.edge_class(v[std::size_t(i)], v[std::size_t(j)])].insert(std::round(l * 1e9) / 1e9);
        EXPECT_EQ(
            m.edge_class(v[std::size_t(i)], v[std::size_t(j)]),
            edge_class_of(m.half_coordinates(v[std::size_t(i)]), m.half_coordinates(v[std::size_t(j)])));
      }
  }
  // Axis edges: h (and h/2 from a box-face centre to a dual point); body
  // diagonals sqrt(3)/2 h; face diagonals (box-face centre to a corner) h/sqrt(2).
  EXPECT_EQ(lengths[Edge_class::AXIS], (std::set<double>{0.25, 0.5}));
  EXPECT_EQ(lengths[Edge_class::BODY_DIAGONAL].size(), 1u);
  EXPECT_NEAR(*lengths[Edge_class::BODY_DIAGONAL].begin(), std::sqrt(3.0) / 4, 1e-9);
  EXPECT_NEAR(*lengths[Edge_class::FACE_DIAGONAL].begin(), std::sqrt(2.0) / 4, 1e-9);
}

/// Refines a ball's surface to level 0: all levels in one mesh.
struct Ball_split {
  Vec3 lo;
  double h, r;
  Vec3 c;
  bool operator()(const Octree_block& b) const {
    // Split when the block's box meets the sphere.
    const double s = double(1 << b.level) * h;
    const Vec3 blo{lo[0] + b.i * h, lo[1] + b.j * h, lo[2] + b.k * h};
    double dmin = 0, dmax = 0;
    for (std::size_t a = 0; a < 3; ++a) {
      const double l = blo[a] - c[a], u = blo[a] + s - c[a];
      const double near = l > 0 ? l : (u < 0 ? -u : 0);
      const double far = std::max(std::abs(l), std::abs(u));
      dmin += near * near;
      dmax += far * far;
    }
    return std::sqrt(dmin) <= r && std::sqrt(dmax) >= r;
  }
};

void expect_balanced(const Octree_lattice_3& m) {
  std::size_t violations = 0;
  for (const Octree_block& b : m.leaves()) {
    const std::int64_t s = std::int64_t(1) << b.level;
    // Every fine cell just outside the leaf (faces, edges, corners).
    for (std::int64_t z = std::int64_t(b.k) - 1; z <= std::int64_t(b.k) + s; ++z)
      for (std::int64_t y = std::int64_t(b.j) - 1; y <= std::int64_t(b.j) + s; ++y)
        for (std::int64_t x = std::int64_t(b.i) - 1; x <= std::int64_t(b.i) + s; ++x) {
          const bool in = x >= std::int64_t(b.i) && x < std::int64_t(b.i) + s && y >= std::int64_t(b.j) &&
                          y < std::int64_t(b.j) + s && z >= std::int64_t(b.k) && z < std::int64_t(b.k) + s;
          if (in) continue;
          const int l = m.leaf_level(x, y, z);
          if (l >= 0 && std::abs(l - b.level) > 1) ++violations;
        }
  }
  EXPECT_EQ(violations, 0u);
}

TEST(BackgroundMesh, OctreeLatticeConformsAndIsBalanced) {
  for (const Vec3 hi : {Vec3{2, 2, 2}, Vec3{2.3, 1.7, 1.9}}) {
    const double h = 1.0 / 20;
    const Ball_split split{{0, 0, 0}, h, 0.3, {0.52, 0.41, 0.47}};
    const Octree_lattice_3 m({0, 0, 0}, hi, h, 5, split);
    EXPECT_GE(m.max_level(), 3);
    EXPECT_GT(m.leaves_per_level()[0], 0u);
    expect_balanced(m);
    expect_conforming(m);
    // Far fewer tetrahedra than the fine lattice.
    const BCC_lattice_3 fine({0, 0, 0}, hi, h);
    EXPECT_LT(m.number_of_tetrahedra() * 2, fine.number_of_tetrahedra());
  }
}

TEST(BackgroundMesh, OctreeLevelZeroIsTheBccLattice) {
  const Vec3 lo{-1, 0.5, 2}, hi{0.03, 1.11, 2.47};
  const BCC_lattice_3 bcc(lo, hi, 0.1);
  const Octree_lattice_3 oct(lo, hi, 0.1, 3, [](const Octree_block&) { return true; });
  EXPECT_EQ(oct.max_level(), 0);
  ASSERT_EQ(oct.number_of_vertices(), bcc.number_of_vertices());
  ASSERT_EQ(oct.number_of_tetrahedra(), bcc.number_of_tetrahedra());
  auto tets = [](const auto& m) {
    std::set<std::array<std::array<std::int64_t, 3>, 4>> s;
    for (Tet_id t = 0; t < m.number_of_tetrahedra(); ++t) {
      std::array<std::array<std::int64_t, 3>, 4> x;
      const auto v = m.tetrahedron(t);
      for (int i = 0; i < 4; ++i) x[std::size_t(i)] = m.half_coordinates(v[std::size_t(i)]);
      std::sort(x.begin(), x.end());
      s.insert(x);
    }
    return s;
  };
  EXPECT_EQ(tets(oct), tets(bcc));
  for (Vertex_id v = 0; v < oct.number_of_vertices(); ++v) {
    const auto c = oct.half_coordinates(v);
    // The same point has the same position in both models.
    Vertex_id w = 0;
    bool found = false;
    for (Vertex_id u = 0; u < bcc.number_of_vertices() && !found; ++u)
      if (bcc.half_coordinates(u) == c) w = u, found = true;
    ASSERT_TRUE(found);
    EXPECT_EQ(oct.position(v), bcc.position(w));
  }
}

TEST(BackgroundMesh, OctreeTransitionEdgeClasses) {
  const double h = 1.0 / 16;
  const Ball_split split{{0, 0, 0}, h, 0.3, {0.5, 0.5, 0.5}};
  const Octree_lattice_3 m({0, 0, 0}, {1, 1, 1}, h, 4, split);
  std::map<Edge_class, std::size_t> count;
  for (Tet_id t = 0; t < m.number_of_tetrahedra(); ++t) {
    const auto v = m.tetrahedron(t);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) ++count[m.edge_class(v[std::size_t(i)], v[std::size_t(j)])];
  }
  EXPECT_GT(count[Edge_class::AXIS], 0u);
  EXPECT_GT(count[Edge_class::FACE_DIAGONAL], 0u);
  EXPECT_GT(count[Edge_class::BODY_DIAGONAL], 0u);
}

// A size prediction capped at max_leaves stops early with a lower bound:
// more leaves than the cap, a predicted size no larger than the full
// octree's, and no tetrahedra. A cap that the refinement stays within (the
// balance may still pass it) changes nothing.
TEST(BackgroundMesh, OctreePredictionStopsAtItsCap) {
  const double h = 1.0 / 40;
  const Ball_split split{{0, 0, 0}, h, 0.3, {0.52, 0.41, 0.47}};
  const Vec3 lo{0, 0, 0}, hi{1.3, 1, 1.1};
  const Octree_lattice_3 full(Octree_lattice_3::Leaves_only(), lo, hi, h, 5, split);
  ASSERT_FALSE(full.truncated());
  const std::size_t leaves = full.number_of_leaves();
  const double n = predicted_tetrahedra(full.leaves_per_level());
  int truncated = 0;
  for (std::size_t cap : {leaves / 100, leaves / 8, leaves / 2, leaves - 1}) {
    Octree_lattice_3 bound(Octree_lattice_3::Leaves_only(), lo, hi, h, 5, split, 0, cap);
    if (!bound.truncated()) {
      EXPECT_EQ(bound.leaves_per_level(), full.leaves_per_level()) << cap;
      continue;
    }
    ++truncated;
    EXPECT_GT(bound.number_of_leaves(), cap);
    EXPECT_LE(predicted_tetrahedra(bound.leaves_per_level()), n) << cap;
    EXPECT_THROW(bound.complete(), std::logic_error);
  }
  EXPECT_GE(truncated, 2);
  const Octree_lattice_3 same(Octree_lattice_3::Leaves_only(), lo, hi, h, 5, split, 0, leaves);
  EXPECT_FALSE(same.truncated());
  EXPECT_EQ(same.leaves_per_level(), full.leaves_per_level());
}

TEST(BackgroundMesh, OctreeIsDeterministic) {
  const double h = 1.0 / 32;
  const Ball_split split{{0, 0, 0}, h, 0.3, {0.52, 0.41, 0.47}};
  const Octree_lattice_3 a({0, 0, 0}, {1, 1, 1}, h, 5, split), b({0, 0, 0}, {1, 1, 1}, h, 5, split);
  ASSERT_EQ(a.number_of_tetrahedra(), b.number_of_tetrahedra());
  for (Tet_id t = 0; t < a.number_of_tetrahedra(); ++t) ASSERT_EQ(a.tetrahedron(t), b.tetrahedron(t));
}

}  // namespace
