// Adaptive meshes (the octree background mesh, the default): valid meshes
// (exact-predicate checker: no inverted, flat or cracked tetrahedra, the box
// filled), material volumes, dihedral bounds, determinism, cost that follows
// the output, and no silent loss: every label component whose extent is at
// least min_cell_size on every axis is in the mesh (small balls, thin plates,
// one-voxel layers axis-aligned and oblique, specks at the size limit).

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <gtest/gtest.h>

#include "label_phantoms.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Mesh = CGAL::Cleaved_mesh_3<K>;
using Function = std::function<double(const P&)>;
namespace LC = CGAL::Lattice_cleaving_3;

using Result = lc3_test::Mesh_result<K>;
using lc3_test::describe;
using lc3_test::expect_valid;
using lc3_test::material_volume;
using lc3_test::run;

double norm(const P& p) { return std::sqrt(CGAL::to_double(p.x() * p.x() + p.y() * p.y() + p.z() * p.z())); }

TEST(Adaptive, BallIsSmallAndAccurate) {
  const double R = 0.5, h = 0.04;
  const P c(0.013, -0.021, 0.007);
  auto dist = [c](const P& p) { return norm(P(p.x() - c.x(), p.y() - c.y(), p.z() - c.z())); };
  CGAL::Implicit_functions_cleaving_domain_3<K> domain(
      std::vector<Function>{[=](const P& p) { return dist(p) - R; }, [=](const P& p) { return R - dist(p); }},
      K::Iso_cuboid_3(-1, -1, -1, 1, 1, 1));
  const Result a = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = h));
  const Result u = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = h,
                                                            CGAL::parameters::grading = false));
  expect_valid(a);
  EXPECT_GE(a.stats.octree_levels, 3u);
  EXPECT_LT(a.mesh.tetrahedra.size() * 3, u.mesh.tetrahedra.size());
  // Nothing of the fine lattice is allocated: the background mesh follows
  // the interface.
  EXPECT_LT(a.stats.lattice_vertices * 4, u.stats.lattice_vertices);
  const double ball = 4.0 / 3.0 * M_PI * R * R * R;
  EXPECT_NEAR(material_volume(a, 1), ball, 0.01 * ball);
  // The interfaces of an implicit domain are cleaved at the finest cell
  // (shrunk by the box alignment, doc/grading.md), so the adaptive ball is
  // as accurate as the uniform one.
  EXPECT_LE(std::abs(material_volume(a, 1) - ball), std::abs(material_volume(u, 1) - ball) + 2e-4 * ball);
  std::uint64_t per_level = 0;
  for (auto n : a.stats.background_tetrahedra_per_level) per_level += n;
  EXPECT_EQ(per_level, a.stats.lattice_tetrahedra);
}

TEST(Adaptive, Deterministic) {
  const LC::Label_image image = LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/cleaver_mickey.nrrd");
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  std::string first;
  for (unsigned threads : {1u, 2u}) {
    const Mesh m =
        CGAL::make_cleaved_mesh_3(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1.0),
                                  CGAL::parameters::threads = threads);
    std::ostringstream s;
    CGAL::IO::write_MEDIT(s, m);
    if (first.empty())
      first = s.str();
    else
      EXPECT_EQ(s.str(), first);
  }
}

TEST(Adaptive, RealVolumesMatchUniform) {
  // Mickey at its voxel size, the 42-label abdomen at twice it (time). The
  // adaptive mesh cleaves interfaces at the local feature size (mickey's
  // 63^3 labels: cells of 1-4 voxels, 0.30M tetrahedra against 3.07M
  // uniform), so it follows the uniform one only as far as faithful
  // indicators keep volumes at coarser cells: within 4% for labels of at
  // least 1000 voxels (measured -1.8% on label 2) and 5% below. At two voxels per cell neither
  // mesh resolves the small organs (~100 voxels: up to 15% apart), so there
  // the labels of at least 2000 voxels are compared, within 5%.
  for (const auto& [name, h] :
       {std::make_pair("cleaver_mickey", 1.0), std::make_pair("totalseg_abdomen_small", 6.0)}) {
    SCOPED_TRACE(name);
    const LC::Label_image image = LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/" + name + ".nrrd");
    CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
    const Result a = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = h));
    const Result u = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = h,
                                                              CGAL::parameters::grading = false));
    expect_valid(a);
    EXPECT_LT(a.mesh.tetrahedra.size(), u.mesh.tetrahedra.size());
    // Every material of the uniform mesh, at about the same volume.
    for (const auto& [label, m] : u.report.materials) {
      EXPECT_GT(material_volume(a, label), 0) << "label " << label << " lost";
      if (h == 1 || m.volume >= 2000 * 27.0) {
        const double tolerance = h == 1 && m.volume >= 1000 ? 0.04 : 0.05;
        EXPECT_NEAR(material_volume(a, label), m.volume, tolerance * m.volume) << "label " << label;
      }
    }
  }
}

// At cell = voxel the adaptive lattice keeps the voxel exactly, also on a
// box of 37 voxels, which is no multiple of the octree's blocks: its
// vertices lie on the voxel faces, where the faithful indicators put the
// interfaces, so the thin phantoms keep their voxel volume as on the
// uniform lattice. With the cell shrunk to fit 38 block-aligned cells
// (the rounding used for other cells) the 2 x 2 tube lost 1.4% of its
// volume and the 3 x 3 x 3 cube 2.2%.
TEST(Adaptive, VoxelCellKeepsTheVoxelLattice) {
  for (const std::string& name : lc3_phantoms::phantom_names()) {
    SCOPED_TRACE(name);
    const LC::Label_image image = lc3_phantoms::phantom(name, 37);
    CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
    const Result r = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1,
                                                              CGAL::parameters::feature_scale = 1e6));
    expect_valid(r);
    for (std::size_t a = 0; a < 3; ++a) EXPECT_EQ(r.stats.lattice_spacing[a], 1.0);
    std::map<int, double> voxels;
    for (int l : image.labels) voxels[l] += 1;
    for (const auto& [label, count] : voxels) {
      const double tolerance = std::max(0.01 * count, 0.5);
      EXPECT_NEAR(material_volume(r, label), count, tolerance) << "label " << label << "\n" << describe(r);
    }
  }
}

/// A label volume of background 0 with components 1..n; returns the labels
/// present in the adaptive mesh.
std::set<int> labels_in_mesh(const std::vector<std::uint8_t>& labels, const std::array<std::size_t, 3>& dims,
                             LC::Label_indicators indicators, Result* out = nullptr) {
  CGAL::Labeled_image_cleaving_domain_3<K> domain(labels, dims, {1, 1, 1}, {0, 0, 0},
                                                  CGAL::parameters::indicators = indicators);
  Result r = run(domain, CGAL::Cleaving_criteria_3<K>());
  expect_valid(r);
  std::set<int> seen;
  for (const auto& [label, m] : r.report.materials)
    if (m.volume > 0) seen.insert(label);
  if (out) *out = std::move(r);
  return seen;
}

/// Thin and small components at the size limit (1 voxel = min_cell_size).
std::vector<std::uint8_t> small_features(const std::array<std::size_t, 3>& d, std::set<int>& expected) {
  std::vector<std::uint8_t> v(d[0] * d[1] * d[2], 0);
  auto at = [&](std::size_t i, std::size_t j, std::size_t k) -> std::uint8_t& {
    return v[i + d[0] * (j + d[1] * k)];
  };
  // 1: a one-voxel plate normal to z; 2: normal to x (axis-aligned layers).
  for (std::size_t j = 4; j < 28; ++j)
    for (std::size_t i = 4; i < 28; ++i) at(i, j, 6) = 1;
  for (std::size_t k = 10; k < 30; ++k)
    for (std::size_t j = 4; j < 28; ++j) at(36, j, k) = 2;
  // 3: an oblique one-voxel layer (x + y + z = 70, 6-connected staircase).
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 40; i < d[0]; ++i)
        if (i + j + k == 70 && j > 2 && k > 2 && j < d[1] - 3 && k < d[2] - 3) at(i, j, k) = 3;
  // 4, 5: small balls of radius 1.5 and 2 voxels.
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) {
        auto r2 = [&](double x, double y, double z) {
          return (double(i) - x) * (double(i) - x) + (double(j) - y) * (double(j) - y) +
                 (double(k) - z) * (double(k) - z);
        };
        if (r2(10, 10, 24) <= 2.25) at(i, j, k) = 4;
        if (r2(20, 20, 24) <= 4) at(i, j, k) = 5;
      }
  // 6, 7: specks of one voxel, and of 2x2x2 voxels.
  at(12, 26, 14) = 6;
  for (std::size_t c = 0; c < 8; ++c) at(24 + (c & 1), 12 + ((c >> 1) & 1), 16 + (c >> 2)) = 7;
  expected = {0, 1, 2, 3, 4, 5, 6, 7};
  return v;
}

TEST(Adaptive, NoSilentLoss) {
  // The default (faithful) indicators give each voxel its cube, so every
  // component of extent >= one voxel is resolvable at min_cell_size = voxel
  // size, and the adaptive mesh must keep it.
  const std::array<std::size_t, 3> dims{64, 32, 32};
  std::set<int> expected;
  const auto v = small_features(dims, expected);
  Result r;
  EXPECT_EQ(labels_in_mesh(v, dims, LC::Label_indicators::faithful, &r), expected);
  EXPECT_GE(r.stats.octree_levels, 2u);
  // Trilinear indicators interpolate the voxels: the voxel's own label wins
  // at its centre, so nothing is lost either.
  EXPECT_EQ(labels_in_mesh(v, dims, LC::Label_indicators::bspline1), expected);
}

TEST(Adaptive, NoSilentLossAgainstUniform) {
  // Smoothing indicators (quadratic B-spline) lose specks even on the
  // uniform lattice; the adaptive mesh keeps every component the uniform
  // mesh at the same finest cell keeps.
  const std::array<std::size_t, 3> dims{64, 32, 32};
  std::set<int> expected;
  const auto v = small_features(dims, expected);
  CGAL::Labeled_image_cleaving_domain_3<K> domain(
      v, dims, {1, 1, 1}, {0, 0, 0}, CGAL::parameters::indicators = LC::Label_indicators::bspline2);
  const Result u = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::grading = false));
  std::set<int> in_uniform;
  for (const auto& [label, m] : u.report.materials)
    if (m.volume > 0) in_uniform.insert(label);
  EXPECT_EQ(labels_in_mesh(v, dims, LC::Label_indicators::bspline2), in_uniform);
}

TEST(Adaptive, MaxCellSizeCapsTheOctree) {
  CGAL::Implicit_functions_cleaving_domain_3<K> one(std::vector<Function>{[](const P&) { return 1.0; }},
                                                    K::Iso_cuboid_3(0, 0, 0, 1, 1, 1));
  const Result r = run(one, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1.0 / 32,
                                                         CGAL::parameters::max_cell_size = 0.25));
  expect_valid(r);
  EXPECT_EQ(r.stats.octree_levels, 3u);  // 2^3 / 32 = 0.25
  double longest = 0;
  for (const auto& t : r.mesh.tetrahedra)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        longest = std::max(
            longest,
            std::sqrt(CGAL::to_double(CGAL::squared_distance(r.mesh.points[t[a]], r.mesh.points[t[b]]))));
  EXPECT_LE(longest, 0.25 * (1 + 1e-9));  // the axis edges of a cell of 0.25
}

// The budget search alone, on a size law with a known answer: n(h) = c /
// h^2.5 reaches the budget at h* = (c / budget)^(1 / 2.5). The cell chosen
// fits, lies within 7% of h* (the prediction within [85%, 100%] of the
// budget), and takes few predictions; a budget the first cell meets keeps it.
TEST(Adaptive, BudgetSearchFindsTheFloor) {
  const double c = 4e7;
  // The floor of n(h) = c / h^2.5, found within max_calls predictions.
  auto expect_floor = [&](const LC::internal::Budget_choice& choice, double budget, int calls,
                          int max_calls) {
    const double exact = std::pow(c / budget, 1 / 2.5);
    EXPECT_LE(choice.predicted, budget);
    EXPECT_GE(choice.predicted, 0.85 * budget);
    EXPECT_GE(choice.cell_size, exact * (1 - 1e-12));
    EXPECT_LE(choice.cell_size, 1.07 * exact);
    EXPECT_EQ(choice.predictions, calls);
    EXPECT_LE(calls, max_calls);
  };
  for (double budget : {1e5, 1e6, 3e6}) {
    int calls = 0;
    const auto choice = LC::internal::cell_size_for_budget(1.0, budget, [&](double h) {
      ++calls;
      return c / std::pow(h, 2.5);
    });
    expect_floor(choice, budget, calls, 5);
  }
  const auto fits = LC::internal::cell_size_for_budget(1.0, 1e9, [](double h) { return 4e7 / h; });
  EXPECT_EQ(fits.cell_size, 1.0);
  EXPECT_EQ(fits.predictions, 1);
  // Predictions above 4x the budget give only a lower bound, as weak as a
  // tenth of the size: the same floor, a few more predictions.
  for (double budget : {1e5, 1e6, 3e6}) {
    int calls = 0, bounds = 0;
    const auto choice = LC::internal::cell_size_for_budget(1.0, budget, [&](double h) {
      ++calls;
      const double n = c / std::pow(h, 2.5);
      if (n <= 4 * budget) return LC::internal::Size_prediction(n);
      ++bounds;
      return LC::internal::Size_prediction(std::max(4 * budget * 1.001, n / 10), true);
    });
    EXPECT_GT(bounds, 0);
    expect_floor(choice, budget, calls, 8);
  }
  // A size that flattens out at coarse cells (a part no floor coarsens:
  // labels at their own floors, the box): the secant overshoots, and the
  // bracket brings it back to a fit in [85%, 100%] of the budget.
  for (double flat : {0.2, 0.5, 0.8}) {
    const double budget = 1e5;
    int calls = 0;
    const auto choice = LC::internal::cell_size_for_budget(1.0, budget, [&](double h) {
      ++calls;
      const double n = c / std::pow(h, 2.5) + flat * budget;
      return n <= 4 * budget ? LC::internal::Size_prediction(n)
                             : LC::internal::Size_prediction(std::max(4 * budget * 1.001, n / 10), true);
    });
    EXPECT_LE(choice.predicted, budget) << flat;
    EXPECT_GE(choice.predicted, 0.85 * budget) << flat;
    EXPECT_LE(calls, 10) << flat;
  }
}

// Mean thickness T = 2 V / A: a sheet 3 voxels thick across a box of
// voxels 0.5 wide has T = 1.5 (its faces with the rest of the image; the
// box faces do not count), and the rest T = 2 * 37 * 0.5 / 2 = 18.5; the
// two share 2 x 40 x 40 faces of area 0.25.
TEST(Adaptive, LabelThicknessOfASheet) {
  LC::internal::Voxel_labels labels({40, 40, 40}, {0.5, 0.5, 0.5}, {0, 0, 0});
  for (std::size_t k = 10; k < 13; ++k)
    for (std::size_t j = 0; j < 40; ++j)
      for (std::size_t i = 0; i < 40; ++i) labels.set(i, j, k, 1);
  const LC::internal::Label_thickness t = LC::internal::label_thickness(labels);
  EXPECT_DOUBLE_EQ(t.thickness.at(1), 1.5);
  EXPECT_DOUBLE_EQ(t.thickness.at(0), 18.5);
  ASSERT_EQ(t.pair_area.size(), 1u);
  EXPECT_DOUBLE_EQ(t.pair_area.at({0, 1}), 2 * 40 * 40 * 0.25);
  EXPECT_EQ(t.material[5 + 40 * (5 + 40 * 11)], 1);
  EXPECT_EQ(t.voxels.at(1), 3u * 40 * 40);  // counted by runs of one label
  EXPECT_EQ(t.voxels.at(0), 37u * 40 * 40);
  // One label, no interface: infinite thickness, no pairs.
  const LC::internal::Label_thickness none =
      LC::internal::label_thickness(LC::internal::Voxel_labels({4, 4, 4}, {1, 1, 1}, {0, 0, 0}));
  EXPECT_TRUE(std::isinf(none.thickness.at(0)));
  EXPECT_TRUE(none.pair_area.empty());
}

// The per-voxel lookup by material index (voxel_material's dense indices).
TEST(Adaptive, PerMaterialLooksUpEveryMaterial) {
  const std::map<int, int> values = {{2, 20}, {5, 50}, {0, 10}};
  const std::vector<int> a = LC::internal::per_material(values);
  ASSERT_EQ(a.size(), 6u);
  for (const auto& [m, value] : values) EXPECT_EQ(a[std::size_t(m)], value) << m;
}

// The floor shifts minimise sqrt(interface cost) x worst h / T
// (label_floors.h): a thin label of small area is refined until it is no
// longer the worst, a thin label holding half the area is not refined
// when that would cost more than it gains, and one floor is kept when the
// labels are equally thick.
TEST(Adaptive, LabelFloorShiftsMinimiseTheWorstLoss) {
  using Shifts = std::map<int, int>;
  // Label 1 (T = 1) is 4x thinner than 0 and 2 (T = 4) and has a hundredth
  // of the area: refining it twice costs 1.03x in sqrt(cost) and divides
  // the worst loss by 4; a third level would leave 0 and 2 the worst.
  EXPECT_EQ(
      LC::internal::label_floor_shifts({{0, 4.0}, {1, 1.0}, {2, 4.0}}, {{{0, 1}, 1.0}, {{0, 2}, 100.0}}),
      (Shifts{{0, 0}, {1, 2}, {2, 0}}));
  // A thin label (T = 1) sharing the area half and half with one nearly as
  // thin (T = 1.5): refining it would multiply sqrt(cost) by 1.58 and
  // leave the other the worst at 2/3 of the loss: no gain, one floor.
  EXPECT_EQ(
      LC::internal::label_floor_shifts({{0, 10.0}, {1, 1.0}, {2, 1.5}}, {{{0, 1}, 100.0}, {{0, 2}, 100.0}}),
      (Shifts{{0, 0}, {1, 0}, {2, 0}}));
  // Equal thickness: a single floor.
  EXPECT_EQ(LC::internal::label_floor_shifts({{0, 2.0}, {1, 2.0}}, {{{0, 1}, 10.0}}),
            (Shifts{{0, 0}, {1, 0}}));
  // No interface (infinite thickness): nothing to refine.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(LC::internal::label_floor_shifts({{0, inf}}, {}), (Shifts{{0, 0}}));
}

// Labels of fewer than min_steering_voxels voxels do not steer the floors:
// a 200-voxel speck (T = 0.25 voxel) would take the cap itself (k = 4) and,
// its loss stuck at 2^-4 / 0.25, hold the 5000-voxel thin label 1 at k = 2;
// without it, label 1 gets the third level the minimax gives it alone.
TEST(Adaptive, SmallLabelsDoNotSteerTheFloors) {
  using Shifts = std::map<int, int>;
  LC::internal::Label_thickness t;
  t.thickness = {{0, 10.0}, {1, 1.0}, {2, 0.25}, {3, 10.0}};
  t.voxels = {{0, 1000000}, {1, 5000}, {2, LC::internal::min_steering_voxels - 800}, {3, 1000000}};
  t.pair_area = {{{0, 1}, 10.0}, {{0, 2}, 1.0}, {{0, 3}, 1000.0}};
  EXPECT_EQ(LC::internal::label_floor_shifts(t.thickness, t.pair_area),
            (Shifts{{0, 0}, {1, 2}, {2, 4}, {3, 0}}));
  const std::map<int, double> steering = LC::internal::steering_thickness(t);
  EXPECT_TRUE(std::isinf(steering.at(2)));
  EXPECT_EQ(steering.at(1), 1.0);
  EXPECT_EQ(LC::internal::label_floor_shifts(steering, t.pair_area),
            (Shifts{{0, 0}, {1, 3}, {2, 0}, {3, 0}}));
  t.material = {0, 1, 2, 3};
  EXPECT_EQ(LC::internal::voxel_floor_shifts(t),
            (LC::internal::Default_init_vector<std::uint8_t>{0, 3, 0, 0}));
  // At exactly min_steering_voxels a label steers.
  t.voxels[2] = LC::internal::min_steering_voxels;
  EXPECT_EQ(LC::internal::steering_thickness(t).at(2), 0.25);
}

// The budget's per-label floors (Sizing_grid_options): a label of floor
// shift k gets the floor / 2^k, never below fine_cell_size; a small label
// is halved until it holds two cells of its floor.
TEST(Adaptive, ThinAndSmallLabelsGetFinerFloors) {
  const std::array<std::size_t, 3> dims = {6, 1, 1};
  const std::vector<float> lfs(6, 0.0f);  // every target is the floor
  const LC::internal::Default_init_vector<std::uint8_t> shifts = {0, 0, 1, 2, 3, 9};
  LC::internal::Sizing_grid_options o;
  o.min_cell_size = 16;
  o.fine_cell_size = 1;
  o.label_floor_shift = &shifts;
  const LC::internal::Sizing_grid g(lfs, dims, {1, 1, 1}, {0, 0, 0}, o);
  const double expected[6] = {16, 16, 8, 4, 2, 1};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(g.voxel_size(i, 0, 0), expected[i]) << i;
  // Small labels: 2 * 16^3 > 5000 >= 2 * 8^3, and 1 voxel only fits 1^3.
  const LC::internal::Default_init_vector<std::uint32_t> sizes = {100000, 5000, 1, 100000, 100000, 100000};
  o.label_sizes = &sizes;
  o.voxel_volume = 1;
  const LC::internal::Sizing_grid s(lfs, dims, {1, 1, 1}, {0, 0, 0}, o);
  EXPECT_DOUBLE_EQ(s.voxel_size(0, 0, 0), 16);
  EXPECT_DOUBLE_EQ(s.voxel_size(1, 0, 0), 8);
  EXPECT_DOUBLE_EQ(s.voxel_size(2, 0, 0), 1);
}

// A two-voxel sheet beside a ball, at a budget that puts the floor at
// three times the sheet's thickness or more: with thin_label_floors the
// sheet's floor follows its thickness, so it keeps its volume, while the
// ball and the background take the coarse cells.
TEST(Adaptive, BudgetKeepsAThinSheet) {
  const long n = 96;
  const LC::Label_image image = lc3_phantoms::generate(std::size_t(n), [](long i, long j, long k) {
    const long di = i - 48, dj = j - 48, dk = k - 36;
    if (di * di + dj * dj + dk * dk <= 24 * 24) return 1;
    if (k >= 70 && k < 72 && i >= 8 && i < 88 && j >= 8 && j < 88) return 2;
    return 0;
  });
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const Result full = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = 0));
  const std::size_t budget = full.mesh.tetrahedra.size() / 5;
  const Result r = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = budget,
                                                            CGAL::parameters::thin_label_floors = true));
  expect_valid(r);
  EXPECT_GE(r.stats.interface_floor, 6.0) << describe(r);
  EXPECT_LE(double(r.mesh.tetrahedra.size()), 1.25 * double(budget));
  EXPECT_NEAR(material_volume(r, 2), 2.0 * 80 * 80, 0.1 * 2 * 80 * 80) << describe(r);
  EXPECT_NEAR(material_volume(r, 1), material_volume(full, 1), 0.1 * material_volume(full, 1));
}

// The budget on a real volume: the abdomen at a quarter of its unbudgeted
// size is within 25% of the budget, valid, and keeps every label.
/// The labels with a positive volume in a mesh.
std::set<int> labels_present(const Result& r) {
  std::set<int> labels;
  for (const auto& [label, m] : r.report.materials)
    if (m.volume > 0) labels.insert(label);
  return labels;
}

TEST(Adaptive, BudgetKeepsTheMeshNearItsSize) {
  const LC::Label_image image =
      LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd");
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const Result full = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = 0));
  const std::size_t budget = full.mesh.tetrahedra.size() / 4;
  const Result r = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = budget));
  expect_valid(r);
  EXPECT_GT(r.stats.interface_floor, domain.sampling_step());
  EXPECT_LE(double(r.mesh.tetrahedra.size()), 1.25 * double(budget));
  EXPECT_GE(double(r.mesh.tetrahedra.size()), 0.6 * double(budget));
  EXPECT_EQ(labels_present(full), labels_present(r));
}

TEST(Adaptive, BudgetTooSmallForTheLabelsKeepsThem) {
  // 2000 tetrahedra cannot hold the abdomen's 42 labels: the search must
  // neither push the floor past the box (the sizing grid's quantum would
  // then outgrow the small labels' cell and lose them) nor lose a label;
  // it takes its smallest prediction, larger than the budget.
  const LC::Label_image image =
      LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd");
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const Result full = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = 0));
  const Result r = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = 2000));
  expect_valid(r);
  const auto& d = image.dims;
  const auto& sp = image.spacing;
  const double extent = std::max({d[0] * sp[0], d[1] * sp[1], d[2] * sp[2]});
  EXPECT_LE(r.stats.interface_floor, 1.01 * extent);
  EXPECT_LT(r.mesh.tetrahedra.size(), full.mesh.tetrahedra.size());
  EXPECT_EQ(labels_present(full), labels_present(r));
}

// The small-label floor (label_sizes.h): a label of fewer than
// min_steering_voxels voxels is refined on its largest 6-connected
// component only, from that component's size; larger labels keep their
// whole count.
TEST(Adaptive, SmallLabelsAreRefinedOnTheirLargestComponent) {
  const std::array<std::size_t, 3> d = {12, 12, 12};
  LC::internal::Default_init_vector<int> material(d[0] * d[1] * d[2], 0);
  auto at = [&](std::size_t i, std::size_t j, std::size_t k) -> int& {
    return material[i + d[0] * (j + d[1] * k)];
  };
  for (std::size_t u = 0; u < 8; ++u) at(2 + u % 2, 2 + u / 2 % 2, 2 + u / 4) = 2;  // a 2^3 cube
  at(4, 4, 4) = 2;                    // touches it on a corner only
  at(9, 9, 9) = 2, at(9, 9, 10) = 2;  // a pair of voxels
  at(6, 1, 8) = 3, at(1, 9, 2) = 3;   // two single voxels: the first one wins the tie
  std::map<int, std::uint64_t> voxels;
  for (const int m : material) ++voxels[m];
  const LC::internal::Default_init_vector<std::uint32_t> size =
      LC::internal::label_sizes(material, d, voxels);
  const std::uint32_t none = 0xffffffffu;
  for (std::size_t u = 0; u < material.size(); ++u) {
    if (material[u] == 0) {
      EXPECT_EQ(size[u], voxels[0]) << u;  // at least 1000 voxels: the whole label
    }
  }
  EXPECT_EQ(size[2 + d[0] * (2 + d[1] * 2)], 8u);
  EXPECT_EQ(size[3 + d[0] * (3 + d[1] * 3)], 8u);
  EXPECT_EQ(size[4 + d[0] * (4 + d[1] * 4)], none);
  EXPECT_EQ(size[9 + d[0] * (9 + d[1] * 9)], none);
  EXPECT_EQ(size[1 + d[0] * (9 + d[1] * 2)], 1u);  // index 321 < 1014: first
  EXPECT_EQ(size[6 + d[0] * (1 + d[1] * 8)], none);
}

// A small label in many fragments under a budget: the mesh keeps the label
// (at least its largest fragment, a 3^3 cube) and fits the budget. When
// every fragment was refined at the cell of the label's volume, this
// budget (a twentieth of the unbudgeted mesh) gave 41,117 tetrahedra, 30%
// over it (no prediction fitted), and at twice the budget the cube held
// 15.8 of its 27 voxels.
TEST(Adaptive, BudgetKeepsAFragmentedSmallLabel) {
  const long n = 64;
  const LC::Label_image image = lc3_phantoms::generate(std::size_t(n), [](long i, long j, long k) {
    if (i >= 40 && i < 43 && j >= 40 && j < 43 && k >= 40 && k < 43) return 2;
    if (i % 12 == 5 && j % 12 == 5 && k % 12 == 5) return 2;  // 125 single voxels
    const long di = i - 28, dj = j - 30, dk = k - 26;
    return di * di + dj * dj + dk * dk <= 18 * 18 ? 1 : 0;
  });
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const Result full = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = 0));
  for (const std::size_t parts : {20, 8}) {
    const std::size_t budget = full.mesh.tetrahedra.size() / parts;
    const Result r = run(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = budget));
    expect_valid(r);
    EXPECT_GT(r.stats.interface_floor, 2.0) << describe(r);
    EXPECT_LE(double(r.mesh.tetrahedra.size()), 1.25 * double(budget)) << describe(r);
    EXPECT_GE(material_volume(r, 2), 0.8 * 27.0) << describe(r);
    EXPECT_LE(material_volume(r, 2), 1.1 * 152.0) << describe(r);
  }
}

// Under a tetrahedron budget a small material's volume budget can run out
// before the sliver pass lifts its worst sliver (doc/quality.md): the
// default pass then runs once more with ten times the budget, and only
// then. totalseg_torso at a 238,476 budget: 2.81 degrees as cleaved, 3.38
// after the one pass that explicit options run, 8.02 by default; each
// material within 0.1% + 1% of its cleaved volume.
TEST(Adaptive, SliverPassRaisesItsBudgetWhenASliverStays) {
  const std::string path = std::string(LC3_SHARED_DATA_DIR) + "/totalseg_torso.nrrd";
  if (!std::ifstream(path).good()) GTEST_SKIP() << "no " << path;
  const LC::Label_image image = LC::read_label_image(path);
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::max_tetrahedra = 238476);
  LC::Quality_statistics once;
  LC::Quality_options given = LC::sliver_pass_options();
  given.statistics = &once;
  CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::improve_quality = given);
  EXPECT_LT(once.dihedral_min_after, 4.0) << "the case no longer needs the second pass";
  const Result r = run(domain, criteria);
  expect_valid(r, 4.0, 172.0);
  const Mesh cleaved = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::improve_quality = false);
  LC::Mesh_check_options options;
  options.box = domain.bbox().bbox();
  const LC::Mesh_check_report before = LC::check_mesh(cleaved, options);
  ASSERT_EQ(before.materials.size(), r.report.materials.size());
  for (const auto& [m, b] : before.materials)
    EXPECT_NEAR(material_volume(r, m), b.volume, 0.011 * b.volume) << "material " << m;
}

// A graded mesh ends with the sliver pass (sliver_pass_options(): vertex
// moves on the tetrahedra with an angle outside [8, 168] degrees). On the
// abdomen under a 200k budget the cleaved mesh has a tetrahedron of 7.34
// degrees. The pass may only move vertices: the same tetrahedra, materials
// and triangles, the worst angles no worse, every material within 0.1% of
// its volume, the mesh valid. improve_quality = false gives the cleaved
// mesh; the uniform lattice has no default pass.
TEST(Adaptive, DefaultSliverPassMovesVerticesOnly) {
  const LC::Label_image image =
      LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd");
  CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  // The default floors (thin labels finer): under this budget the cleaved
  // mesh has a tetrahedron below 8 degrees (5.2; 2.5 at 6ba4458, with every
  // vertex on a small label: doc/quality.md, "the default sliver pass").
  const CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::max_tetrahedra = 200000);
  const Result passed = run(domain, criteria);
  Result cleaved;
  cleaved.mesh = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::improve_quality = false,
                                           CGAL::parameters::statistics = &cleaved.stats);
  cleaved.report = LC::check_mesh(cleaved.mesh);
  expect_valid(passed);
  EXPECT_EQ(cleaved.stats.quality_pass_vertices_moved, 0u);
  ASSERT_LT(cleaved.report.dihedral_min, 8.0)
      << "the input no longer has a sliver: the test would be vacuous";
  EXPECT_GT(passed.stats.quality_pass_vertices_moved, 0u);
  EXPECT_EQ(passed.stats.dihedral_min_before_quality_pass, cleaved.report.dihedral_min);
  EXPECT_GE(passed.report.dihedral_min, 8.0);
  EXPECT_LE(passed.report.dihedral_max, std::max(168.0, cleaved.report.dihedral_max));
  EXPECT_EQ(passed.mesh.tetrahedra, cleaved.mesh.tetrahedra);
  EXPECT_EQ(passed.mesh.materials, cleaved.mesh.materials);
  EXPECT_EQ(passed.mesh.triangles, cleaved.mesh.triangles);
  ASSERT_EQ(passed.mesh.points.size(), cleaved.mesh.points.size());
  std::size_t moved = 0;
  for (std::size_t v = 0; v < passed.mesh.points.size(); ++v)
    moved += passed.mesh.points[v] != cleaved.mesh.points[v];
  EXPECT_EQ(moved, passed.stats.quality_pass_vertices_moved);
  for (const auto& [label, m] : cleaved.report.materials)
    EXPECT_NEAR(material_volume(passed, label), m.volume, 1e-3 * m.volume) << "label " << label;

  const CGAL::Cleaving_criteria_3<K> uniform(CGAL::parameters::cell_size = 6.0,
                                             CGAL::parameters::grading = false);
  const Mesh u = CGAL::make_cleaved_mesh_3(domain, uniform);
  const Mesh u_off = CGAL::make_cleaved_mesh_3(domain, uniform, CGAL::parameters::improve_quality = false);
  EXPECT_EQ(u.points, u_off.points);
  EXPECT_EQ(u.tetrahedra, u_off.tetrahedra);
}

}  // namespace
