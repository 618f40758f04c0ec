// Tests of make_cleaved_mesh_3 on inputs with known answers: every mesh must
// pass the exact-predicate checker (no inverted or flat tetrahedra, no
// cracks, complete interface triangles), fill the box, keep dihedral angles
// inside the bound of the default parameters, and reproduce analytic
// volumes, interface positions and interface topology.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <gtest/gtest.h>

#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Mesh = CGAL::Cleaved_mesh_3<K>;
using Function = std::function<double(const P&)>;
namespace LC = CGAL::Lattice_cleaving_3;

const K::Iso_cuboid_3 kBox(-1, -1, -1, 1, 1, 1);

// The mesh, its statistics and its check report; what every mesh must
// satisfy (test_support.h).
using Result = lc3_test::Mesh_result<K>;
using lc3_test::describe;
using lc3_test::expect_valid;
using lc3_test::material_volume;
using lc3_test::run;

Result mesh_functions(const std::vector<Function>& f, double h, const K::Iso_cuboid_3& box = kBox,
                      bool graded = true) {
  CGAL::Implicit_functions_cleaving_domain_3<K> domain(f, box);
  return run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = h,
                                                  CGAL::parameters::grading = graded));
}

// Topology of the interface surface between materials a and b.
struct Surface_topology {
  std::size_t vertices = 0, edges = 0, faces = 0, components = 0;
  bool closed_manifold = true;  // every edge in exactly two triangles
  long euler() const { return long(vertices) - long(edges) + long(faces); }
};

Surface_topology interface_topology(const Mesh& mesh, int a, int b) {
  Surface_topology t;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_count;
  std::map<std::uint32_t, std::uint32_t> parent;
  std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& m = mesh.triangle_materials[i];
    if (!((m[0] == a && m[1] == b) || (m[0] == b && m[1] == a))) continue;
    ++t.faces;
    const auto& tr = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (!parent.count(tr[k])) parent[tr[k]] = tr[k];
      std::uint32_t u = tr[k], v = tr[(k + 1) % 3];
      if (u > v) std::swap(u, v);
      ++edge_count[{u, v}];
    }
    for (int k = 1; k < 3; ++k) {
      if (!parent.count(tr[k])) parent[tr[k]] = tr[k];
      parent[find(tr[k])] = find(tr[0]);
    }
  }
  t.vertices = parent.size();
  t.edges = edge_count.size();
  for (const auto& e : edge_count)
    if (e.second != 2) t.closed_manifold = false;
  for (const auto& p : parent)
    if (find(p.first) == p.first) ++t.components;
  return t;
}

double norm(const P& p) { return std::sqrt(p.x() * p.x() + p.y() * p.y() + p.z() * p.z()); }

TEST(Cleaving, BallInBox) {
  const double R = 0.5, h = R / 10;
  const P c(0.013, -0.021, 0.007);  // off the lattice: no symmetry helps
  auto dist = [c](const P& p) { return norm(P(p.x() - c.x(), p.y() - c.y(), p.z() - c.z())); };
  Result r =
      mesh_functions({[=](const P& p) { return dist(p) - R; }, [=](const P& p) { return R - dist(p); }}, h);
  expect_valid(r);
  const double ball = 4.0 / 3.0 * M_PI * R * R * R;
  EXPECT_NEAR(material_volume(r, 1), ball, 0.01 * ball);
  EXPECT_NEAR(material_volume(r, 0) + material_volume(r, 1), 8.0, 1e-12);

  const Surface_topology t = interface_topology(r.mesh, 0, 1);
  EXPECT_GT(t.faces, 100u);
  EXPECT_TRUE(t.closed_manifold);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.euler(), 2) << "a sphere's interface has genus 0";

  // Interface vertices lie on the sphere.
  double worst = 0;
  for (std::size_t i = 0; i < r.mesh.triangles.size(); ++i) {
    if (r.mesh.triangle_materials[i][1] == Mesh::outside_material) continue;
    for (auto v : r.mesh.triangles[i]) worst = std::max(worst, std::abs(dist(r.mesh.points[v]) - R));
  }
  EXPECT_LT(worst, 0.1 * h);
}

TEST(Cleaving, BallCentredOnLatticeVertex) {
  // Centre on a primal vertex, radius through lattice vertices: many ties.
  const double R = 0.5, h = 0.1;
  Result r =
      mesh_functions({[=](const P& p) { return norm(p) - R; }, [=](const P& p) { return R - norm(p); }}, h);
  expect_valid(r);
  const Surface_topology t = interface_topology(r.mesh, 0, 1);
  EXPECT_TRUE(t.closed_manifold);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.euler(), 2);
}

TEST(Cleaving, PlaneThroughLatticeVertices) {
  // x = 0 is a plane of primal vertices: every one of them is a tie, which
  // goes to material 0; the interface must still be exactly the plane.
  Result r = mesh_functions({[](const P& p) { return -p.x(); }, [](const P& p) { return p.x(); }}, 0.1);
  expect_valid(r);
  EXPECT_NEAR(material_volume(r, 0), 4.0, 1e-9);
  EXPECT_NEAR(material_volume(r, 1), 4.0, 1e-9);
  for (std::size_t i = 0; i < r.mesh.triangles.size(); ++i) {
    if (r.mesh.triangle_materials[i][1] == Mesh::outside_material) continue;
    for (auto v : r.mesh.triangles[i]) EXPECT_NEAR(r.mesh.points[v].x(), 0.0, 1e-12);
  }
}

TEST(Cleaving, ThreeMaterialsAlongLine) {
  // Material 0: x < x0; 1: x > x0, y < y0; 2: x > x0, y > y0. They meet
  // along the line (x0, y0, z).
  const double x0 = 0.137, y0 = -0.081;
  Result r = mesh_functions(
      {[=](const P& p) { return x0 - p.x(); }, [=](const P& p) { return std::min(p.x() - x0, y0 - p.y()); },
       [=](const P& p) { return std::min(p.x() - x0, p.y() - y0); }},
      0.1);
  expect_valid(r);
  const double v0 = (x0 + 1) * 4, v1 = (1 - x0) * (y0 + 1) * 2, v2 = (1 - x0) * (1 - y0) * 2;
  EXPECT_NEAR(material_volume(r, 0), v0, 0.01 * v0);
  EXPECT_NEAR(material_volume(r, 1), v1, 0.01 * v1);
  EXPECT_NEAR(material_volume(r, 2), v2, 0.01 * v2);
  EXPECT_GT(interface_topology(r.mesh, 0, 1).faces, 0u);
  EXPECT_GT(interface_topology(r.mesh, 0, 2).faces, 0u);
  EXPECT_GT(interface_topology(r.mesh, 1, 2).faces, 0u);
  EXPECT_GT(r.stats.triples, 0u);
}

TEST(Cleaving, FourMaterialsMeetAtPoint) {
  const P c(0.131, -0.067, 0.043);  // away from lattice vertices
  Result r = mesh_functions({[=](const P& p) { return c.x() - p.x(); },
                             [=](const P& p) { return std::min(p.x() - c.x(), c.y() - p.y()); },
                             [=](const P& p) {
                               return std::min({p.x() - c.x(), p.y() - c.y(), c.z() - p.z()});
                             },
                             [=](const P& p) {
                               return std::min({p.x() - c.x(), p.y() - c.y(), p.z() - c.z()});
                             }},
                            0.1);
  expect_valid(r);
  const double v[4] = {(c.x() + 1) * 4, (1 - c.x()) * (c.y() + 1) * 2,
                       (1 - c.x()) * (1 - c.y()) * (c.z() + 1), (1 - c.x()) * (1 - c.y()) * (1 - c.z())};
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(material_volume(r, m), v[m], 0.01 * v[m]) << "material " << m;
  // A vertex touched by all four materials exists and sits near c.
  std::vector<unsigned> touched(r.mesh.points.size(), 0);
  for (std::size_t t = 0; t < r.mesh.tetrahedra.size(); ++t)
    for (auto v : r.mesh.tetrahedra[t]) touched[v] |= 1u << r.mesh.materials[t];
  double best = 1e9;
  for (std::size_t v = 0; v < touched.size(); ++v)
    if (touched[v] == 15u) {
      const P& p = r.mesh.points[v];
      best = std::min(best, norm(P(p.x() - c.x(), p.y() - c.y(), p.z() - c.z())));
    }
  EXPECT_LT(best, 0.5 * 0.1) << "the quadruple point is lost";
}

TEST(Cleaving, SingleMaterialIsTheLattice) {
  Result r = mesh_functions({[](const P&) { return 1.0; }}, 0.25, kBox, /*graded=*/false);
  expect_valid(r);
  EXPECT_EQ(r.stats.cut_tetrahedra, 0u);
  EXPECT_EQ(r.mesh.tetrahedra.size(), r.stats.lattice_tetrahedra);
  EXPECT_EQ(r.mesh.points.size(), r.stats.lattice_vertices);
  EXPECT_NEAR(r.report.dihedral_min, 45.0, 1e-9);  // the boundary half-tets
  EXPECT_NEAR(r.report.dihedral_max, 90.0, 1e-9);
  for (const auto& m : r.mesh.triangle_materials) EXPECT_EQ(m[1], Mesh::outside_material);
}

// Smooth random-looking fields with many junctions: the stress test.
std::vector<Function> wavy_fields(int n, int seed) {
  std::vector<Function> f;
  for (int m = 0; m < n; ++m) {
    const double a = 1.3 * m + 0.71 * seed, b = 0.9 * m * m + 0.37 * seed, c = 2.1 + 0.4 * m + 0.13 * seed;
    f.push_back([=](const P& p) {
      return std::sin(c * p.x() + a) * std::cos(2.7 * p.y() - b) + std::sin(2.2 * p.z() + 0.7 * a) +
             0.3 * std::cos(c * p.y() + p.z() - b);
    });
  }
  return f;
}

TEST(Cleaving, ManyMaterialJunctions) {
  for (int seed = 0; seed < 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Result r = mesh_functions(wavy_fields(5 + seed % 2, seed), 0.07 + 0.01 * seed);
    expect_valid(r);
    EXPECT_GT(r.stats.triples, 0u);
  }
}

TEST(Cleaving, Deterministic) {
  const auto f = wavy_fields(5, 7);
  Result a = mesh_functions(f, 0.08), b = mesh_functions(f, 0.08);
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  ASSERT_EQ(a.mesh.tetrahedra, b.mesh.tetrahedra);
  ASSERT_EQ(a.mesh.materials, b.mesh.materials);
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i) ASSERT_EQ(a.mesh.points[i], b.mesh.points[i]);
  std::ostringstream sa, sb;
  CGAL::IO::write_MEDIT(sa, a.mesh);
  CGAL::IO::write_MEDIT(sb, b.mesh);
  EXPECT_EQ(sa.str(), sb.str());
}

TEST(Cleaving, NonCubicBoxAndCellSize) {
  // Extents that are no multiple of the cell size: the lattice shrinks the
  // cell per axis and still ends exactly on the box.
  const K::Iso_cuboid_3 box(0, 0, 0, 1.03, 0.61, 0.47);
  Result r = mesh_functions({[](const P& p) { return 0.3 - norm(P(p.x() - 0.5, p.y() - 0.3, p.z() - 0.2)); },
                             [](const P& p) { return norm(P(p.x() - 0.5, p.y() - 0.3, p.z() - 0.2)) - 0.3; }},
                            0.05, box);
  expect_valid(r);
  for (int a = 0; a < 3; ++a) EXPECT_LE(r.stats.lattice_spacing[a], 0.05);
}

TEST(Cleaving, LabelImageWithArbitraryLabels) {
  // 24^3 voxels of 0.5 mm: background -3, a slab of 7, a ball of 1000.
  const std::array<std::size_t, 3> dims{24, 24, 24};
  std::vector<std::int32_t> labels(24 * 24 * 24);
  std::size_t count[3] = {0, 0, 0};
  for (std::size_t k = 0; k < 24; ++k)
    for (std::size_t j = 0; j < 24; ++j)
      for (std::size_t i = 0; i < 24; ++i) {
        const double x = double(i) - 11.3, y = double(j) - 12.1, z = double(k) - 11.7;
        std::int32_t l = -3;
        int c = 0;
        if (k >= 4 && k < 18) l = 7, c = 1;
        if (x * x + y * y + z * z < 36) l = 1000, c = 2;
        labels[i + 24 * (j + 24 * k)] = l;
        ++count[c];
      }
  CGAL::Labeled_image_cleaving_domain_3<K> domain(labels, dims, {0.5, 0.5, 0.5}, {10, 20, 30});
  CGAL::Cleaving_criteria_3<K> criteria;
  Result r;
  r.mesh = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::statistics = &r.stats);
  r.report = LC::check_mesh(r.mesh);
  expect_valid(r);
  // Default cell size = voxel size, box = physical extent of the voxels.
  EXPECT_EQ(r.stats.lattice_cells[0], 24u);
  EXPECT_NEAR(r.report.box.xmin(), 10 - 0.25, 1e-12);
  EXPECT_NEAR(r.report.box.xmax(), 10 + 23.5 * 0.5, 1e-12);
  std::set<int> seen;
  for (auto m : r.mesh.materials) seen.insert(m);
  EXPECT_EQ(seen, (std::set<int>{-3, 7, 1000}));
  const double voxel = 0.125;
  EXPECT_NEAR(material_volume(r, 1000), count[2] * voxel, 0.1 * count[2] * voxel);
  EXPECT_NEAR(material_volume(r, 7), count[1] * voxel, 0.05 * count[1] * voxel);
}

TEST(Cleaving, BundledLabelVolume) {
  const std::string path = std::string(LC3_TEST_DATA_DIR) + "/cleaver_mickey.nrrd";
  const LC::Label_image image = LC::read_label_image(path);
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = 2.0);
  Result r;
  r.mesh = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::statistics = &r.stats);
  r.report = LC::check_mesh(r.mesh);
  expect_valid(r);
  std::map<int, std::size_t> voxels;
  for (auto l : image.labels) ++voxels[l];
  const double vv = image.spacing[0] * image.spacing[1] * image.spacing[2];
  for (const auto& [label, n] : voxels) {
    if (n < 5000) continue;  // thin features change most at h = 2 voxels
    EXPECT_NEAR(material_volume(r, label), double(n) * vv, 0.1 * double(n) * vv) << "label " << label;
  }
}

TEST(Cleaving, SingleMaterialGradedIsCoarse) {
  // 32^3 cells, one material: the octree fills the box with its coarsest
  // cells (the box is 2 wide, cells of 2/32; levels up to 16 cells = 1.0).
  Result r = mesh_functions({[](const P&) { return 1.0; }}, 2.0 / 32);
  expect_valid(r);
  EXPECT_GE(r.stats.octree_levels, 4u);
  const LC::internal::BCC_lattice_3 fine(LC::internal::Vec3{-1, -1, -1}, LC::internal::Vec3{1, 1, 1},
                                         2.0 / 32);
  EXPECT_LT(r.mesh.tetrahedra.size(), fine.number_of_tetrahedra() / 100);
}

// Adaptive and uniform meshes cleave the interface at the same finest cell
// (no sizing field: interfaces at min_cell_size), so the material volumes
// and the interface must agree closely (the adaptive band also holds
// transition tetrahedra, so not to the last bit); the adaptive one must be
// much smaller and crack-free at every level transition.
TEST(Cleaving, GradedMatchesUniform) {
  const double R = 0.5, h = 0.04;
  const P c(0.013, -0.021, 0.007);
  auto dist = [c](const P& p) { return norm(P(p.x() - c.x(), p.y() - c.y(), p.z() - c.z())); };
  const std::vector<Function> f = {[=](const P& p) { return dist(p) - R; },
                                   [=](const P& p) { return R - dist(p); }};
  Result graded = mesh_functions(f, h, kBox, true);
  Result uniform = mesh_functions(f, h, kBox, false);
  expect_valid(graded);
  expect_valid(uniform);
  EXPECT_GE(graded.stats.octree_levels, 2u);
  EXPECT_LT(graded.mesh.tetrahedra.size() * 2, uniform.mesh.tetrahedra.size());
  // An implicit domain's interfaces are cleaved at the finest cell, which
  // the box alignment (doc/grading.md) shrinks by up to 5%: volumes as
  // accurate as the uniform mesh's, interface triangles as many as that
  // finer cell gives.
  const double ball = 4.0 / 3.0 * M_PI * R * R * R;
  EXPECT_LE(std::abs(material_volume(graded, 1) - ball),
            std::abs(material_volume(uniform, 1) - ball) + 2e-4 * ball);
  const Surface_topology t = interface_topology(graded.mesh, 0, 1);
  EXPECT_TRUE(t.closed_manifold);
  EXPECT_EQ(t.euler(), 2);
  const double fg = double(interface_topology(graded.mesh, 0, 1).faces),
               fu = double(interface_topology(uniform.mesh, 0, 1).faces);
  const double shrink = uniform.stats.lattice_spacing[0] / graded.stats.lattice_spacing[0];
  EXPECT_GE(shrink, 1.0);
  EXPECT_LE(shrink, 1.05);
  EXPECT_NEAR(fg, fu * shrink * shrink, 0.03 * fu);
}

TEST(Cleaving, GradedManyMaterialsAndSizingField) {
  const auto f = wavy_fields(5, 3);
  Result a = mesh_functions(f, 0.05);
  expect_valid(a);
  // A user sizing field of 0.1 (two fine cells) everywhere: for an
  // implicit domain it is the cell size on the interfaces too.
  CGAL::Implicit_functions_cleaving_domain_3<K> domain(f, kBox);
  CGAL::Cleaving_criteria_3<K> criteria(
      CGAL::parameters::cell_size = 0.05,
      CGAL::parameters::sizing_field = [](double, double, double) { return 0.1; });
  Result b;
  b.mesh = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::statistics = &b.stats);
  LC::Mesh_check_options options;
  options.box = CGAL::Bbox_3(-1, -1, -1, 1, 1, 1);
  b.report = LC::check_mesh(b.mesh, options);
  expect_valid(b);
  EXPECT_LE(b.stats.octree_levels, 1u);
  EXPECT_EQ(b.stats.octree_levels, 1u);
  EXPECT_EQ(b.stats.fine_cells, 0u);
  EXPECT_LT(b.mesh.tetrahedra.size(), a.mesh.tetrahedra.size());
  // Max cell size caps the octree depth too.
  Result c = mesh_functions({[](const P&) { return 1.0; }}, 2.0 / 32);
  CGAL::Implicit_functions_cleaving_domain_3<K> one(std::vector<Function>{[](const P&) { return 1.0; }},
                                                    kBox);
  LC::Cleaving_statistics s;
  CGAL::make_cleaved_mesh_3(one,
                            CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 2.0 / 32,
                                                         CGAL::parameters::max_cell_size = 0.25),
                            CGAL::parameters::statistics = &s);
  EXPECT_EQ(s.octree_levels, 2u);
}

TEST(Cleaving, SizingFieldFromVolume) {
  // A 3x3x3 volume of sizes over the box: 0.125 (two cells of 1/16) on the
  // x < 0 side, 1.0 on the other; trilinear in between.
  LC::Scalar_image sizes;
  sizes.dims = {3, 3, 3};
  sizes.spacing = {1, 1, 1};
  sizes.origin = {-1, -1, -1};
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) sizes.values.push_back(i == 0 ? 0.125f : 1.0f);
  const auto f = LC::sizing_field_from_image(sizes);
  EXPECT_DOUBLE_EQ(f(-1, 0, 0), 0.125);
  EXPECT_DOUBLE_EQ(f(1, 0.3, -0.2), 1.0);
  EXPECT_DOUBLE_EQ(f(-0.5, 0, 0), 0.5625);
  EXPECT_DOUBLE_EQ(f(-7, 0, 0), 0.125);  // clamped outside
  CGAL::Implicit_functions_cleaving_domain_3<K> one(std::vector<Function>{[](const P&) { return 1.0; }},
                                                    kBox);
  Result r;
  r.mesh = CGAL::make_cleaved_mesh_3(one,
                                     CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1.0 / 16,
                                                                  CGAL::parameters::sizing_field = f),
                                     CGAL::parameters::statistics = &r.stats);
  r.report = LC::check_mesh(r.mesh);
  expect_valid(r);
  double largest_left = 0;  // no tetrahedron edge longer than the cap on the left
  for (const auto& t : r.mesh.tetrahedra) {
    bool left = true;
    for (auto v : t) left = left && r.mesh.points[v].x() < -0.9;
    if (!left) continue;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        largest_left = std::max(
            largest_left,
            std::sqrt(CGAL::to_double(CGAL::squared_distance(r.mesh.points[t[a]], r.mesh.points[t[b]]))));
  }
  EXPECT_LE(largest_left, 0.125 * std::sqrt(3.0) + 1e-12);
  sizes.values[4] = -1;
  EXPECT_THROW(LC::sizing_field_from_image(sizes), std::invalid_argument);
}

TEST(Cleaving, GradedRealVolume) {
  const LC::Label_image image = LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/cleaver_mickey.nrrd");
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  Result g, u;
  g.mesh = CGAL::make_cleaved_mesh_3(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1.0),
                                     CGAL::parameters::statistics = &g.stats);
  g.report = LC::check_mesh(g.mesh);
  u.mesh = CGAL::make_cleaved_mesh_3(
      domain,
      CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1.0, CGAL::parameters::grading = false),
      CGAL::parameters::statistics = &u.stats);
  u.report = LC::check_mesh(u.mesh);
  expect_valid(g);
  expect_valid(u);
  EXPECT_LT(g.mesh.tetrahedra.size() * 3, u.mesh.tetrahedra.size());
  // Interfaces at the local feature size (cells of 1-4 voxels here): the
  // faithful indicators keep volumes within 4% (measured -3.0% on label 2,
  // 16k voxels; the uniform mesh is within 0.3%).
  for (const auto& [label, m] : u.report.materials)
    EXPECT_NEAR(material_volume(g, label), m.volume, 0.04 * m.volume) << "label " << label;
}

TEST(Cleaving, BadInputIsReported) {
  const Function nan = [](const P&) { return std::nan(""); };
  EXPECT_THROW(mesh_functions({nan, [](const P& p) { return p.x(); }}, 0.2), std::domain_error);
  EXPECT_THROW(mesh_functions({[](const P& p) { return p.x(); }, [](const P& p) { return -p.x(); }}, 1e-6),
               std::length_error);
  EXPECT_THROW(CGAL::Cleaving_criteria_3<K>(CGAL::parameters::alpha_short = 0.7), std::invalid_argument);
  EXPECT_THROW(CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = -1), std::invalid_argument);
  EXPECT_THROW(CGAL::Cleaving_criteria_3<K>(CGAL::parameters::grading_rate = 0), std::invalid_argument);
  EXPECT_THROW(CGAL::Cleaving_criteria_3<K>(CGAL::parameters::feature_scale = 0.0), std::invalid_argument);
  EXPECT_THROW(CGAL::Cleaving_criteria_3<K>(CGAL::parameters::min_cell_size = std::nan("")),
               std::invalid_argument);
  EXPECT_THROW(
      CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1, CGAL::parameters::max_cell_size = 0.5),
      std::invalid_argument);
  EXPECT_THROW(CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_lattice_vertices = 0),
               std::invalid_argument);
  EXPECT_THROW(CGAL::Cleaving_criteria_3<K>(CGAL::parameters::warp_guard_angle = 45), std::invalid_argument);
  // No cell size and no natural step.
  CGAL::Implicit_functions_cleaving_domain_3<K> d(std::vector<Function>{[](const P& p) { return p.x(); }},
                                                  kBox);
  EXPECT_THROW(CGAL::make_cleaved_mesh_3(d, CGAL::Cleaving_criteria_3<K>()), std::invalid_argument);
  const CGAL::Cleaving_criteria_3<K> c(CGAL::parameters::cell_size = 0.1);
  EXPECT_THROW(CGAL::make_cleaved_mesh_3(d, c, CGAL::parameters::threads = -1), std::invalid_argument);
  // The memory cap is checked against the estimate of a uniform lattice
  // before anything is allocated.
  try {
    CGAL::make_cleaved_mesh_3(
        d, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 0.1, CGAL::parameters::grading = false),
        CGAL::parameters::memory_limit = 1000);
    ADD_FAILURE() << "memory_limit = 1000 bytes was accepted";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("memory_limit"), std::string::npos) << e.what();
  }
}

// Keyword criteria: any order, cell_size and min_cell_size are one value,
// every accessor returns what was given, the defaults are the paper's.
TEST(Cleaving, CriteriaKeywords) {
  namespace np = CGAL::parameters;
  const CGAL::Cleaving_criteria_3<K> d;
  EXPECT_EQ(d.cell_size(), 0.0);
  EXPECT_EQ(d.alpha_short(), 0.357);
  EXPECT_EQ(d.alpha_long(), 0.203);
  EXPECT_TRUE(d.grading());
  EXPECT_EQ(d.feature_scale(), 1.0);
  EXPECT_FALSE(bool(d.sizing_field()));
  const CGAL::Cleaving_criteria_3<K> c(
      np::max_lattice_vertices = 12345, np::alpha_long = 0.1, np::grading = false, np::min_cell_size = 0.25,
      np::max_cell_size = 2, np::feature_scale = 3.5, np::grading_rate = 0.5, np::alpha_short = 0.2,
      np::warp_guard_angle = 2.5, np::sizing_field = [](double x, double, double) { return 1 + x; });
  EXPECT_EQ(c.cell_size(), 0.25);
  EXPECT_EQ(c.min_cell_size(), 0.25);
  EXPECT_EQ(c.max_cell_size(), 2.0);
  EXPECT_EQ(c.feature_scale(), 3.5);
  EXPECT_EQ(c.grading_rate(), 0.5);
  EXPECT_FALSE(c.grading());
  EXPECT_EQ(c.alpha_short(), 0.2);
  EXPECT_EQ(c.alpha_long(), 0.1);
  EXPECT_EQ(c.warp_guard_angle(), 2.5);
  EXPECT_EQ(c.max_lattice_vertices(), 12345u);
  ASSERT_TRUE(bool(c.sizing_field()));
  EXPECT_EQ(c.sizing_field()(2, 0, 0), 3.0);
  EXPECT_EQ(CGAL::Cleaving_criteria_3<K>(np::cell_size = K::FT(0.5)).min_cell_size(), 0.5);
}

// Execution options change how, never which: the same mesh with 1 and 3
// threads, progress reported up to "done", statistics filled.
TEST(Cleaving, ExecutionOptions) {
  namespace np = CGAL::parameters;
  const auto f = wavy_fields(3, 2);
  CGAL::Implicit_functions_cleaving_domain_3<K> domain(f, kBox);
  const CGAL::Cleaving_criteria_3<K> criteria(np::cell_size = 0.1);
  LC::Cleaving_statistics s1, s3;
  std::vector<std::string> stages;
  double last = -1;
  const Mesh one = CGAL::make_cleaved_mesh_3(domain, criteria, np::threads = 1, np::statistics = &s1);
  const Mesh three = CGAL::make_cleaved_mesh_3(
      domain, criteria,
      np::progress =
          [&](const char* stage, double fraction) {
            if (stages.empty() || stages.back() != stage) stages.push_back(stage);
            last = fraction;
          },
      np::statistics = &s3, np::threads = 3, np::memory_limit = std::size_t(1) << 40);
  EXPECT_EQ(one.points, three.points);
  EXPECT_EQ(one.tetrahedra, three.tetrahedra);
  EXPECT_EQ(one.materials, three.materials);
  EXPECT_GT(s1.lattice_vertices, 0u);
  EXPECT_EQ(s1.lattice_vertices, s3.lattice_vertices);
  // (The labelling stage reports per chunk of 65536 vertices from the calling
  // thread: a lattice this small may finish before that thread gets one.)
  EXPECT_NE(std::find(stages.begin(), stages.end(), "snapping and warping"), stages.end());
  EXPECT_NE(std::find(stages.begin(), stages.end(), "writing tetrahedra"), stages.end());
  EXPECT_EQ(stages.back(), "done");
  EXPECT_EQ(last, 1.0);
}

}  // namespace
