// Tests of the quality pass after cleaving (Lattice_cleaving_3/improve_quality.h,
// doc/quality.md): on label images and an analytic domain the pass must not
// lower the smallest dihedral angle or raise the largest, leave no inverted
// or flat tetrahedron (exact predicates), keep the mesh valid for the
// checker, keep connectivity, labels and interface triangles, keep box
// vertices on the box, change no material volume by more than its budget,
// and give the same bytes on every run.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/improve_quality.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Mesh = CGAL::Cleaved_mesh_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;

Mesh mesh_image(const std::string& path, double cell_factor = 1, bool grading = true) {
  const LC::Label_image image = LC::read_label_image(path);
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = cell_factor * domain.sampling_step(),
                                        CGAL::parameters::grading = grading);
  return CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = 1);
}

double norm(const P& p) { return std::sqrt(p.x() * p.x() + p.y() * p.y() + p.z() * p.z()); }

// Three materials: two overlapping balls in a box (triple lines where the
// two spheres meet), cleaved at a coarse cell so that there are bad angles.
Mesh mesh_two_balls(double h) {
  const P a(-0.21, 0.013, 0.02), b(0.23, -0.017, -0.011);
  auto d = [](const P& p, const P& c) { return norm(P(p.x() - c.x(), p.y() - c.y(), p.z() - c.z())); };
  using F = std::function<double(const P&)>;
  const double ra = 0.45, rb = 0.4;
  std::vector<F> f = {
      [=](const P& p) { return std::min(d(p, a) - ra, d(p, b) - rb); },  // outside both
      [=](const P& p) { return std::min(ra - d(p, a), d(p, b) - rb); },  // ball a only
      [=](const P& p) { return rb - d(p, b); },                          // ball b
  };
  CGAL::Implicit_functions_cleaving_domain_3<K> domain(f, K::Iso_cuboid_3(-1, -1, -1, 1, 1, 1));
  CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = h);
  return CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = 1);
}

std::string medit(const Mesh& m) {
  std::ostringstream s;
  EXPECT_TRUE(CGAL::IO::write_MEDIT(s, m));
  return s.str();
}

CGAL::Bbox_3 bbox(const Mesh& m) {
  CGAL::Bbox_3 b = m.points.front().bbox();
  for (const auto& p : m.points) b += p.bbox();
  return b;
}

// Everything the pass promises, for `after` = improve_quality(copy of `before`).
void expect_pass_kept_promises(const Mesh& before, const Mesh& after, const LC::Quality_statistics& q,
                               const LC::Quality_options& o, const std::string& name) {
  LC::Mesh_check_options co;
  co.box = bbox(before);
  const LC::Mesh_check_report rb = LC::check_mesh(before, co);
  const LC::Mesh_check_report ra = LC::check_mesh(after, co);
  std::ostringstream text;
  LC::write_report_text(text, ra);
  EXPECT_TRUE(ra.valid()) << name << "\n" << text.str();
  EXPECT_TRUE(ra.triangles_valid()) << name << "\n" << text.str();
  EXPECT_EQ(ra.inverted_tetrahedra, 0u) << name;
  EXPECT_EQ(ra.flat_tetrahedra, 0u) << name;
  EXPECT_EQ(ra.open_faces, 0u) << name;
  EXPECT_EQ(ra.interface_faces, rb.interface_faces) << name;
  EXPECT_EQ(ra.boundary_faces, rb.boundary_faces) << name;
  EXPECT_LT(ra.volume_relative_error, 1e-9) << name << ": the mesh must still fill the box";

  // Angles: never worse, and the statistics are the checker's numbers.
  EXPECT_GE(ra.dihedral_min, rb.dihedral_min) << name;
  EXPECT_LE(ra.dihedral_max, rb.dihedral_max) << name;
  EXPECT_NEAR(q.dihedral_min_before, rb.dihedral_min, 1e-9) << name;
  EXPECT_NEAR(q.dihedral_max_before, rb.dihedral_max, 1e-9) << name;
  EXPECT_NEAR(q.dihedral_min_after, ra.dihedral_min, 1e-9) << name;
  EXPECT_NEAR(q.dihedral_max_after, ra.dihedral_max, 1e-9) << name;

  // Connectivity and labels untouched without flips; interface triangles
  // untouched always.
  EXPECT_EQ(after.points.size(), before.points.size());
  if (q.flips == 0 || !o.flips) {
    EXPECT_EQ(q.flips, 0u);
    EXPECT_TRUE(after.tetrahedra == before.tetrahedra) << name;
    EXPECT_TRUE(after.materials == before.materials) << name;
  } else {
    // 2-3 adds a tetrahedron, 3-2 removes one.
    EXPECT_LE(after.tetrahedra.size(), before.tetrahedra.size() + q.flips) << name;
    EXPECT_GE(after.tetrahedra.size() + q.flips, before.tetrahedra.size()) << name;
    EXPECT_EQ(after.materials.size(), after.tetrahedra.size());
  }
  EXPECT_TRUE(after.triangles == before.triangles) << name;
  EXPECT_TRUE(after.triangle_materials == before.triangle_materials) << name;

  // Box vertices keep their box coordinates exactly.
  const CGAL::Bbox_3 box = bbox(before);
  std::size_t off_box = 0;
  for (std::size_t v = 0; v < before.points.size(); ++v)
    for (int a = 0; a < 3; ++a) {
      const double x = before.points[v][a];
      if ((x == box.min(a) || x == box.max(a)) && after.points[v][a] != x) ++off_box;
    }
  EXPECT_EQ(off_box, 0u) << name;

  // Per-material volumes within the budget: max_relative_volume_change of
  // the volume, or the floor (volume_budget_floor) when that is larger.
  ASSERT_EQ(ra.materials.size(), rb.materials.size());
  double largest_relative_budget = 0;
  for (const auto& m : rb.materials) {
    const double v0 = m.second.volume, v1 = ra.materials.at(m.first).volume;
    const double relative = o.max_relative_volume_change * v0;
    ASSERT_EQ(q.volume_budget.count(m.first), 1u) << name << ": material " << m.first;
    const double budget = q.volume_budget.at(m.first);
    EXPECT_GE(budget, relative * (1 - 1e-12)) << name << ": material " << m.first;
    if (o.volume_budget_floor == 0 || o.max_relative_volume_change == 0) {
      EXPECT_LE(budget, relative * (1 + 1e-12)) << name << ": material " << m.first;
    }
    largest_relative_budget = std::max(largest_relative_budget, budget / v0);
    EXPECT_LE(std::abs(v1 - v0), budget + 1e-12 * v0)
        << name << ": material " << m.first << " " << v0 << " -> " << v1;
  }
  EXPECT_LE(q.max_relative_volume_change, largest_relative_budget + 1e-12) << name;
  EXPECT_LE(q.max_relative_swept_volume, largest_relative_budget * (1 + 1e-12)) << name;

  std::printf(
      "%s: %zu tets, dihedral [%.3f, %.3f] -> [%.3f, %.3f], bad tets %zu -> %zu, %zu moves of %zu vertices "
      "in %zu passes, %zu flips, max volume change %.2e, swept %.2e, %.3f s\n",
      name.c_str(), after.tetrahedra.size(), q.dihedral_min_before, q.dihedral_max_before,
      q.dihedral_min_after, q.dihedral_max_after, q.bad_tetrahedra_before, q.bad_tetrahedra_after, q.moves,
      q.vertices_moved, q.passes, q.flips, q.max_relative_volume_change, q.max_relative_swept_volume,
      q.seconds);
}

void run_case(const Mesh& before, const std::string& name, const LC::Quality_options& o = {}) {
  ASSERT_FALSE(before.empty());
  Mesh after = before;
  const LC::Quality_statistics q = LC::improve_quality(after, o);
  expect_pass_kept_promises(before, after, q, o, name);
  EXPECT_GT(q.moves, 0u) << name << ": nothing improved";
  EXPECT_LT(q.bad_tetrahedra_after, q.bad_tetrahedra_before) << name;
}

TEST(ImproveQuality, Mickey) {
  const std::string path = std::string(LC3_TEST_DATA_DIR) + "/cleaver_mickey.nrrd";
  // At twice the voxel size the cleaved tetrahedra are worse than at the
  // voxel size, where the default targets leave nothing to do.
  run_case(mesh_image(path, 2), "cleaver_mickey_x2");
  const Mesh m = mesh_image(path);
  Mesh after = m;
  const LC::Quality_statistics q = LC::improve_quality(after);
  expect_pass_kept_promises(m, after, q, LC::Quality_options(), "cleaver_mickey");
  // Higher targets than the defaults on the uniform mesh: most tetrahedra
  // there are lattice tetrahedra, and the pass must not multiply the bad
  // ones. (On the adaptive mesh most tetrahedra are transition ones whose
  // angles cross such targets anyway.)
  const Mesh u = mesh_image(path, 1, false);
  LC::Quality_options o;
  o.min_dihedral_target = 45;
  o.max_dihedral_target = 118;
  o.max_passes = 2;
  after = u;
  const LC::Quality_statistics high = LC::improve_quality(after, o);
  expect_pass_kept_promises(u, after, high, o, "cleaver_mickey_high_targets");
  EXPECT_LT(high.bad_tetrahedra_after, high.bad_tetrahedra_before);
  EXPECT_GT(high.dihedral_min_after, high.dihedral_min_before + 1);
}

TEST(ImproveQuality, AbdomenSmall) {
  run_case(mesh_image(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd"),
           "totalseg_abdomen_small");
}

TEST(ImproveQuality, TwoBallsWithTripleLines) {
  const Mesh m = mesh_two_balls(0.09);
  run_case(m, "two_balls");
  // Tighter targets and no interface budget: only vertices inside one
  // material or on the box move, so no material volume changes at all
  // (up to rounding).
  LC::Quality_options o;
  o.min_dihedral_target = 25;
  o.max_dihedral_target = 150;
  o.max_relative_volume_change = 0;
  Mesh after = m;
  const LC::Quality_statistics q = LC::improve_quality(after, o);
  expect_pass_kept_promises(m, after, q, o, "two_balls_interfaces_fixed");
  EXPECT_EQ(q.max_relative_swept_volume, 0.0);
}

// The sliver pass's options (move_feature_vertices, budget_aware_moves, the
// budget floor): the same promises, a result other than without them, the
// triple-line vertices of the two balls move; with no budget nothing sweeps
// any volume.
TEST(ImproveQuality, SliverPassOptions) {
  const Mesh m = mesh_two_balls(0.09);
  LC::Quality_options o = LC::sliver_pass_options();
  o.min_dihedral_target = 25;  // work on this coarse mesh
  o.max_dihedral_target = 150;
  run_case(m, "two_balls_sliver_options", o);
  LC::Quality_options off = o;
  off.move_feature_vertices = false;
  off.budget_aware_moves = false;
  off.volume_budget_floor = 0;
  Mesh a = m, b = m;
  const LC::Quality_statistics qa = LC::improve_quality(a, o), qb = LC::improve_quality(b, off);
  EXPECT_NE(medit(a), medit(b)) << "the options change nothing";
  EXPECT_GE(qa.dihedral_min_after, qb.dihedral_min_after);
  // Some vertex of three materials (the two balls' triple lines) moved.
  std::vector<std::vector<int>> labels(m.points.size());
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t)
    for (auto v : m.tetrahedra[t]) labels[v].push_back(m.materials[t]);
  std::size_t moved_multi = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    std::sort(labels[v].begin(), labels[v].end());
    const auto n = std::unique(labels[v].begin(), labels[v].end()) - labels[v].begin();
    moved_multi += n >= 3 && a.points[v] != m.points[v];
  }
  EXPECT_GT(moved_multi, 0u);

  o.max_relative_volume_change = 0;
  Mesh c = m;
  const LC::Quality_statistics qc = LC::improve_quality(c, o);
  expect_pass_kept_promises(m, c, qc, o, "two_balls_sliver_options_no_budget");
  EXPECT_EQ(qc.max_relative_swept_volume, 0.0);
}

TEST(ImproveQuality, WithoutFlipsTheConnectivityStays) {
  const Mesh m = mesh_two_balls(0.09);
  LC::Quality_options o;
  o.flips = false;
  Mesh after = m;
  const LC::Quality_statistics q = LC::improve_quality(after, o);
  expect_pass_kept_promises(m, after, q, o, "two_balls_no_flips");
  EXPECT_EQ(q.flips, 0u);
  EXPECT_GT(q.moves, 0u);
}

TEST(ImproveQuality, Deterministic) {
  const Mesh m = mesh_two_balls(0.11);
  Mesh a = m, b = m;
  LC::improve_quality(a);
  LC::improve_quality(b);
  EXPECT_EQ(medit(a), medit(b));
  EXPECT_NE(medit(a), medit(m));
}

// The whole-mesh loops of the pass (screen, volumes, incidence, copies) run
// in fixed-grain chunks merged in chunk order: the same bytes and the same
// statistics on 1, 2 and 8 threads (8: the parallel incidence build), with
// flips (incidence rebuilt) and in the sliver pass (no flips, narrow
// targets; and its rules at wider targets, where it has work). The mesh
// has many chunks of 4096 tetrahedra.
TEST(ImproveQuality, SameBytesOnAnyNumberOfThreads) {
  const Mesh m = mesh_two_balls(0.05);
  ASSERT_GT(m.tetrahedra.size(), 8u * 4096);
  const LC::Quality_options sliver = LC::sliver_pass_options();
  LC::Quality_options middle;  // between the two: work without flips
  middle.min_dihedral_target = 20;
  middle.max_dihedral_target = 150;
  middle.flips = false;
  LC::Quality_options sliver_middle = sliver;  // the sliver pass's rules with work to do
  sliver_middle.min_dihedral_target = 20;
  sliver_middle.max_dihedral_target = 150;
  for (const LC::Quality_options& o : {LC::Quality_options(), middle, sliver, sliver_middle}) {
    const unsigned threads[3] = {1, 2, 8};
    std::string bytes[3];
    LC::Quality_statistics q[3];
    for (int i = 0; i < 3; ++i) {
      Mesh a = m;
      LC::internal::Thread_arena arena(threads[i]);
      q[i] = arena.execute([&] { return LC::improve_quality(a, o); });
      bytes[i] = medit(a);
    }
    std::ostringstream name_stream;
    name_stream << "targets [" << o.min_dihedral_target << ", " << o.max_dihedral_target << "]";
    const std::string name = name_stream.str();
    for (int i = 1; i < 3; ++i) {
      const std::string at = name + " at " + std::to_string(threads[i]) + " threads";
      EXPECT_EQ(bytes[0], bytes[i]) << at;
      EXPECT_EQ(q[0].bad_tetrahedra_before, q[i].bad_tetrahedra_before) << at;
      EXPECT_EQ(q[0].bad_tetrahedra_after, q[i].bad_tetrahedra_after) << at;
      EXPECT_EQ(q[0].dihedral_min_before, q[i].dihedral_min_before) << at;
      EXPECT_EQ(q[0].dihedral_max_before, q[i].dihedral_max_before) << at;
      EXPECT_EQ(q[0].dihedral_min_after, q[i].dihedral_min_after) << at;
      EXPECT_EQ(q[0].dihedral_max_after, q[i].dihedral_max_after) << at;
      EXPECT_EQ(q[0].moves, q[i].moves) << at;
      EXPECT_EQ(q[0].vertices_moved, q[i].vertices_moved) << at;
      EXPECT_EQ(q[0].flips, q[i].flips) << at;
      EXPECT_TRUE(q[0].volume_before == q[i].volume_before) << at;
      EXPECT_TRUE(q[0].volume_after == q[i].volume_after) << at;
      EXPECT_EQ(q[0].max_relative_volume_change, q[i].max_relative_volume_change) << at;
    }
    std::printf(
        "%s: %zu tets, bad %zu -> %zu, %zu moves, %zu flips, %.3f / %.3f / %.3f s at 1 / 2 / 8 threads\n",
        name.c_str(), m.tetrahedra.size(), q[0].bad_tetrahedra_before, q[0].bad_tetrahedra_after, q[0].moves,
        q[0].flips, q[0].seconds, q[1].seconds, q[2].seconds);
  }
}

// A unit cube cut into 12 tetrahedra around one interior vertex pushed close
// to a face: only that vertex may move (the others are box corners).
TEST(ImproveQuality, InteriorVertexOfACube) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.points.emplace_back(0.5, 0.45, 0.06);  // vertex 8, near the face z = 0
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads)
    for (int t = 0; t < 2; ++t) {
      Mesh::Tetrahedron tet = {Mesh::Index(q[0]), Mesh::Index(q[1 + t]), Mesh::Index(q[2 + t]), 8};
      if (CGAL::orientation(m.points[tet[0]], m.points[tet[1]], m.points[tet[2]], m.points[tet[3]]) !=
          CGAL::POSITIVE)
        std::swap(tet[0], tet[1]);
      m.tetrahedra.push_back(tet);
      m.materials.push_back(3);
    }
  // The boundary triangles, outward.
  LC::internal::for_each_face_group(
      m.points.size(), m.tetrahedra, std::vector<Mesh::Triangle>(), [](std::size_t) { return false; },
      [](std::size_t) { return false; },
      [&](const LC::internal::Face_entry* e, std::size_t n) {
        if (n != 1) return;
        const auto& t = m.tetrahedra[e[0].index];
        const auto f = LC::internal::tetrahedron_face({t[0], t[1], t[2], t[3]}, e[0].local);
        m.triangles.push_back({f[0], f[1], f[2]});
        m.triangle_materials.push_back({3, Mesh::outside_material});
      });
  ASSERT_EQ(m.triangles.size(), 12u);
  LC::Quality_options o;
  o.min_dihedral_target = 40;
  o.max_dihedral_target = 140;
  Mesh after = m;
  const LC::Quality_statistics q = LC::improve_quality(after, o);
  expect_pass_kept_promises(m, after, q, o, "cube");
  EXPECT_GT(q.dihedral_min_after, q.dihedral_min_before + 5);
  for (std::size_t v = 0; v < 8; ++v) EXPECT_EQ(after.points[v], m.points[v]);
  EXPECT_NEAR(after.points[8].z(), 0.5, 0.2);
}

TEST(ImproveQuality, NamedParameter) {
  EXPECT_FALSE(LC::quality_options_from());
  EXPECT_FALSE(LC::quality_options_from(CGAL::parameters::threads = 1));
  EXPECT_FALSE(LC::quality_options_from(CGAL::parameters::improve_quality = false));
  const auto on =
      LC::quality_options_from(CGAL::parameters::threads = 1, CGAL::parameters::improve_quality = true);
  ASSERT_TRUE(on);
  EXPECT_EQ(on->min_dihedral_target, LC::Quality_options().min_dihedral_target);
  LC::Quality_options o;
  o.min_dihedral_target = 12;
  const auto custom = LC::quality_options_from(CGAL::parameters::improve_quality = o);
  ASSERT_TRUE(custom);
  EXPECT_EQ(custom->min_dihedral_target, 12);
}

// make_cleaved_mesh_3(domain, criteria, improve_quality = true) is the
// mesh followed by the pass, byte for byte.
TEST(ImproveQuality, ExecutionOptionOfTheMesher) {
  const LC::Label_image image = LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/cleaver_mickey.nrrd");
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = 2.0);
  // improve_quality = true replaces the default sliver pass: the same as
  // the full pass after the mesh as cleaved (improve_quality = false).
  Mesh separate = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = 1,
                                            CGAL::parameters::improve_quality = false);
  LC::improve_quality(separate);
  const Mesh together = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = 1,
                                                  CGAL::parameters::improve_quality = true);
  // Not EXPECT_EQ: gtest's diff of two 10 MB strings exhausts the memory.
  EXPECT_TRUE(medit(separate) == medit(together));
  // The default is the sliver pass, which differs from the full one here.
  const Mesh by_default = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = 1);
  Mesh sliver = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = 1,
                                          CGAL::parameters::improve_quality = false);
  LC::improve_quality(sliver, LC::sliver_pass_options());
  EXPECT_TRUE(medit(by_default) == medit(sliver));
  EXPECT_FALSE(medit(by_default) == medit(together));
}

TEST(ImproveQuality, RejectsBadOptions) {
  Mesh m = mesh_two_balls(0.2);
  LC::Quality_options o;
  o.min_dihedral_target = 95;
  EXPECT_THROW(LC::improve_quality(m, o), std::invalid_argument);
  o = LC::Quality_options();
  o.max_relative_volume_change = -1;
  EXPECT_THROW(LC::improve_quality(m, o), std::invalid_argument);
  o = LC::Quality_options();
  o.volume_budget_floor = -0.1;
  EXPECT_THROW(LC::improve_quality(m, o), std::invalid_argument);
}

}  // namespace
