// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Issue #14: every stage runs on TBB, and the mesh does not depend on the
// number of threads. The medit bytes (and the operation counts of the
// statistics) of meshes made with 1, 2, 3 and 8 threads (more than this
// machine has cores) are compared on analytic domains, the bundled label
// volumes and a shared volume (at sizes that keep the test short),
// uniform and adaptive; errors raised on a
// worker thread reach the caller.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/internal/snap_and_warp.h>
#include <CGAL/Lattice_cleaving_3/internal/vertex_labels.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Function = std::function<double(const P&)>;
namespace LC = CGAL::Lattice_cleaving_3;

const std::vector<unsigned> thread_counts = {1, 2, 3, 8};

struct Run {
  std::string medit;
  LC::Cleaving_statistics stats;
  std::size_t tetrahedra = 0;
  bool valid = false;
};

template <class Domain>
Run mesh(const Domain& domain, const CGAL::Cleaving_criteria_3<K>& criteria, unsigned threads) {
  Run r;
  const CGAL::Cleaved_mesh_3<K> m = CGAL::make_cleaved_mesh_3(
      domain, criteria, CGAL::parameters::threads = threads, CGAL::parameters::statistics = &r.stats);
  std::ostringstream out;
  CGAL::IO::write_MEDIT(out, m);
  r.medit = out.str();
  r.tetrahedra = m.tetrahedra.size();
  r.valid = LC::check_mesh(m).valid();
  return r;
}

/// The operation counts (not the timings) of two runs agree.
void expect_same_counts(const LC::Cleaving_statistics& a, const LC::Cleaving_statistics& b) {
  EXPECT_EQ(a.lattice_vertices, b.lattice_vertices);
  EXPECT_EQ(a.lattice_tetrahedra, b.lattice_tetrahedra);
  EXPECT_EQ(a.cut_tetrahedra, b.cut_tetrahedra);
  EXPECT_EQ(a.cuts, b.cuts);
  EXPECT_EQ(a.triples, b.triples);
  EXPECT_EQ(a.quadruples, b.quadruples);
  EXPECT_EQ(a.warps, b.warps);
  EXPECT_EQ(a.vertex_snaps, b.vertex_snaps);
  EXPECT_EQ(a.edge_snaps, b.edge_snaps);
  EXPECT_EQ(a.face_snaps, b.face_snaps);
  EXPECT_EQ(a.face_fallbacks, b.face_fallbacks);
  EXPECT_EQ(a.quad_fallbacks, b.quad_fallbacks);
  EXPECT_EQ(a.steiner_points, b.steiner_points);
  EXPECT_EQ(a.unresolved_tetrahedra, b.unresolved_tetrahedra);
  EXPECT_EQ(a.interface_floor, b.interface_floor);
  EXPECT_EQ(a.predicted_tetrahedra, b.predicted_tetrahedra);
  EXPECT_EQ(a.budget_predictions, b.budget_predictions);
}

template <class Domain>
void expect_same_bytes_for_any_thread_count(const Domain& domain,
                                            const CGAL::Cleaving_criteria_3<K>& criteria,
                                            const std::string& what) {
  const Run first = mesh(domain, criteria, thread_counts.front());
  ASSERT_TRUE(first.valid) << what;
  ASSERT_GT(first.tetrahedra, 0u) << what;
  for (std::size_t i = 1; i < thread_counts.size(); ++i) {
    const Run other = mesh(domain, criteria, thread_counts[i]);
    EXPECT_TRUE(other.medit == first.medit)
        << what << ": the medit bytes at " << thread_counts[i] << " threads differ from those at 1";
    expect_same_counts(first.stats, other.stats);
  }
}

double norm(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

/// Three materials: two overlapping balls in a box (triple lines and, where
/// the spheres meet the third material, quadruple points).
CGAL::Implicit_functions_cleaving_domain_3<K> two_balls() {
  auto d1 = [](const P& p) { return norm(p.x() + 0.21, p.y() - 0.03, p.z() + 0.02); };
  auto d2 = [](const P& p) { return norm(p.x() - 0.19, p.y() + 0.05, p.z() - 0.01); };
  return CGAL::Implicit_functions_cleaving_domain_3<K>(
      std::vector<Function>{[=](const P& p) { return std::min(d1(p), d2(p)) - 0.42; },
                            [=](const P& p) { return 0.42 - d1(p); },
                            [=](const P& p) { return 0.42 - d2(p); }},
      K::Iso_cuboid_3(-1, -1, -1, 1, 1, 1));
}

TEST(Parallel, ChunksAndGatherDoNotDependOnThreads) {
  const std::size_t n = 100003;
  std::vector<std::size_t> serial;
  for (std::size_t i = 0; i < n; ++i)
    if (i % 7 == 3) serial.push_back(i * i);
  for (unsigned t : thread_counts) {
    LC::internal::Thread_arena arena(t);
    EXPECT_EQ(arena.threads(), t);
    const std::vector<std::size_t> gathered = arena.execute([&] {
      return LC::internal::parallel_gather<std::size_t>(
          n, 97, [](std::size_t b, std::size_t e, std::vector<std::size_t>& out) {
            for (std::size_t i = b; i < e; ++i)
              if (i % 7 == 3) out.push_back(i * i);
          });
    });
    EXPECT_EQ(gathered, serial) << t << " threads";
    // Large results are concatenated in parallel: the same vector.
    const std::vector<std::size_t> all = arena.execute([&] {
      return LC::internal::parallel_gather<std::size_t>(
          n, 1000, [](std::size_t b, std::size_t e, std::vector<std::size_t>& out) {
            for (std::size_t i = b; i < e; ++i)
              for (std::size_t k = 0; k < i % 3; ++k) out.push_back(i * 3 + k);
          });
    });
    std::size_t expected_size = 0, mismatches = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < i % 3; ++k)
        if (expected_size >= all.size() || all[expected_size++] != i * 3 + k) ++mismatches;
    EXPECT_EQ(all.size(), expected_size) << t << " threads";
    EXPECT_EQ(mismatches, 0u) << t << " threads";
    std::vector<int> hits(n, 0);
    arena.execute([&] {
      LC::internal::parallel_chunks(n, 1000, [&](std::size_t b, std::size_t e) {
        EXPECT_EQ(b % 1000, 0u);
        EXPECT_EQ(e, std::min(n, b + 1000));
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      });
    });
    EXPECT_EQ(std::accumulate(hits.begin(), hits.end(), std::size_t(0)), n);
    EXPECT_EQ(*std::min_element(hits.begin(), hits.end()), 1);
  }
  EXPECT_GE(LC::internal::Thread_arena(0).threads(), 1u);
}

TEST(Parallel, AnalyticDomainsSameBytesForAnyThreadCount) {
  const auto domain = two_balls();
  expect_same_bytes_for_any_thread_count(
      domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 0.05), "two balls, adaptive");
  expect_same_bytes_for_any_thread_count(
      domain,
      CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 0.08, CGAL::parameters::grading = false),
      "two balls, uniform");
}

TEST(Parallel, BundledVolumesSameBytesForAnyThreadCount) {
  const LC::Label_image mickey =
      LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/cleaver_mickey.nrrd");
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(mickey);
  expect_same_bytes_for_any_thread_count(domain, CGAL::Cleaving_criteria_3<K>(), "cleaver_mickey, defaults");
  expect_same_bytes_for_any_thread_count(
      domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::grading = false), "cleaver_mickey, uniform");
  // The abdomen under a budget that raises the interface floor (budget
  // search, small-label rule: 42 labels, some of a few voxels).
  const LC::Label_image abdomen =
      LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd");
  const CGAL::Labeled_image_cleaving_domain_3<K> abdomen_domain(abdomen);
  expect_same_bytes_for_any_thread_count(
      abdomen_domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::max_tetrahedra = 300000),
      "abdomen, budget 300k");
}

TEST(Parallel, SharedVolumeSameBytesForAnyThreadCount) {
  // The larger shared volumes are compared by benchmark/parallel_speedup
  // (it fails when a hash differs); this one keeps the test near a minute.
  const std::string path = std::string(LC3_SHARED_DATA_DIR) + "/itksnap_mricrop_seg.nrrd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const LC::Label_image image = LC::read_label_image(path);
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  expect_same_bytes_for_any_thread_count(domain, CGAL::Cleaving_criteria_3<K>(),
                                         "itksnap_mricrop_seg, defaults");
}

/// The band's interface points after snap and warp, and the snap counts.
struct Snapped_band {
  std::vector<std::int32_t> parent;
  std::vector<double> coordinates;  // bary and pos of every point
  std::uint64_t warps = 0, vertex_snaps = 0, edge_snaps = 0, face_snaps = 0;
  bool operator==(const Snapped_band& o) const {
    return parent == o.parent && coordinates == o.coordinates && warps == o.warps &&
           vertex_snaps == o.vertex_snaps && edge_snaps == o.edge_snaps && face_snaps == o.face_snaps;
  }
};

/// Phases 2 and 3 as the serial loops they replace (edges in edge order,
/// each snapping the root triples and quadruples around it that violate
/// it; then quadruples in tetrahedron order): the reference.
void serial_edge_and_face_phases(LC::internal::Band_complex& B, LC::Cleaving_statistics& stats) {
  using namespace LC::internal;
  auto local_index = [](const std::uint32_t* v, int n, std::uint32_t x) {
    for (int i = 0; i < n; ++i)
      if (v[i] == x) return i;
    return -1;
  };
  auto face_ratios = [&](const Band_face& f) {
    Ratio_matrix<3> r{};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        if (i != k) r[std::size_t(i)][std::size_t(k)] = alpha_ratio(B.edges[f.e[3 - i - k]].alpha);
    return r;
  };
  auto tet_ratios = [&](const Band_tet& t) {
    Ratio_matrix<4> r{};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k)
        if (i != k) r[std::size_t(i)][std::size_t(k)] = alpha_ratio(B.edges[t.e[local_edge(i, k)]].alpha);
    return r;
  };
  auto snap = [&](std::int32_t p, std::int32_t target) { B.points[std::size_t(p)].parent = B.find(target); };
  // The records around each edge: its faces, and its tetrahedra of four
  // labels (the only ones with a quadruple point).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t f = 0; f < B.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) pairs.emplace_back(B.faces[f].e[i], f);
  Csr edge_faces, edge_tets;
  edge_faces.build(B.edges.size(), pairs);
  pairs.clear();
  for (std::uint32_t t = 0; t < B.tets.size(); ++t)
    if (B.tets[t].quad != no_point)
      for (int i = 0; i < 6; ++i) pairs.emplace_back(B.tets[t].e[i], t);
  edge_tets.build(B.edges.size(), pairs);
  for (std::uint32_t e = 0; e < B.edges.size(); ++e) {
    const std::int32_t c = B.edges[e].cut;
    if (c == no_point) continue;
    const std::int32_t target = B.find(c);
    const std::uint32_t a = B.edges[e].v[0], b = B.edges[e].v[1];
    for (const std::uint32_t* f = edge_faces.begin(e); f != edge_faces.end(e); ++f) {
      const std::int32_t p = B.faces[*f].triple;
      if (p == no_point || !B.is_root(p)) continue;
      const Band_face& bf = B.faces[*f];
      const std::array<double, 3> bary{B.points[std::size_t(p)].bary[0], B.points[std::size_t(p)].bary[1],
                                       B.points[std::size_t(p)].bary[2]};
      if (violates_edge<3>(bary, face_ratios(bf), local_index(bf.v, 3, a), local_index(bf.v, 3, b))) {
        snap(p, target);
        ++stats.edge_snaps;
      }
    }
    for (const std::uint32_t* t = edge_tets.begin(e); t != edge_tets.end(e); ++t) {
      const std::int32_t p = B.tets[*t].quad;
      if (p == no_point || !B.is_root(p)) continue;
      const Band_tet& bt = B.tets[*t];
      if (violates_edge<4>(B.points[std::size_t(p)].bary, tet_ratios(bt), local_index(bt.v, 4, a),
                           local_index(bt.v, 4, b))) {
        snap(p, target);
        ++stats.edge_snaps;
      }
    }
  }
  for (std::uint32_t t = 0; t < B.tets.size(); ++t) {
    const std::int32_t p = B.tets[t].quad;
    if (p == no_point || !B.is_root(p)) continue;
    const int l = violated_face(B.points[std::size_t(p)].bary, tet_ratios(B.tets[t]));
    if (l < 0) continue;
    const std::int32_t tri = B.faces[B.tets[t].f[l]].triple;
    if (tri == no_point) continue;
    snap(p, B.find(tri));
    ++stats.face_snaps;
  }
}

/// Labels, band, interface points and the three snap-and-warp phases of a
/// uniform lattice on `threads` threads (`reference`: phases 2 and 3 by the
/// serial loops above).
template <class Domain>
Snapped_band snap_and_warp(const Domain& domain, double h, unsigned threads, bool reference) {
  using namespace LC::internal;
  const auto& box = domain.bbox();
  const BCC_lattice_3 lattice(Vec3{box.xmin(), box.ymin(), box.zmin()},
                              Vec3{box.xmax(), box.ymax(), box.zmax()}, h);
  const CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = h);
  const LC::Cleaving_parameters& params = criteria.parameters();
  Snapped_band out;
  Thread_arena arena(threads);
  arena.execute([&] {
    std::vector<Label> labels;
    label_vertices(domain, lattice, labels, LC::Progress_callback());
    Band_complex band;
    build_band(lattice, labels, Violation_alphas(params.alpha_short_, params.alpha_long_), band);
    const Interface_oracle<Domain> oracle(domain);
    LC::Cleaving_statistics stats;
    Snap_and_warp<Domain, BCC_lattice_3> snapper(lattice, band, oracle, params, stats);
    snapper.compute_interface_points();
    snapper.vertex_phase();
    if (reference) {
      serial_edge_and_face_phases(band, stats);
    } else {
      snapper.edge_phase();
      snapper.face_phase();
    }
    for (const Band_point& p : band.points) {
      out.parent.push_back(p.parent);
      out.coordinates.insert(out.coordinates.end(), p.bary.begin(), p.bary.end());
      out.coordinates.insert(out.coordinates.end(), {p.pos[0], p.pos[1], p.pos[2]});
    }
    out.warps = stats.warps;
    out.vertex_snaps = stats.vertex_snaps;
    out.edge_snaps = stats.edge_snaps;
    out.face_snaps = stats.face_snaps;
  });
  return out;
}

TEST(Parallel, SnapAndWarpSameForAnyThreadCount) {
  // Phases 2 and 3 run point by point in parallel: the same snaps as the
  // serial loops over edges and tetrahedra, at 1, 2, 3 and 8 threads (more
  // threads than this machine has cores), on three and four materials.
  const LC::Label_image abdomen =
      LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd");
  const CGAL::Labeled_image_cleaving_domain_3<K> abdomen_domain(abdomen);
  const auto balls = two_balls();
  auto check = [](const auto& domain, double h, const char* what) {
    const Snapped_band reference = snap_and_warp(domain, h, 1, true);
    EXPECT_GT(reference.edge_snaps, 0u) << what;
    EXPECT_GT(reference.face_snaps + reference.edge_snaps, 0u) << what;
    for (unsigned t : thread_counts) {
      const Snapped_band run = snap_and_warp(domain, h, t, false);
      EXPECT_TRUE(run == reference) << what << ": snap and warp at " << t
                                    << " threads differs from the serial phases (edge snaps "
                                    << run.edge_snaps << " vs " << reference.edge_snaps << ", face snaps "
                                    << run.face_snaps << " vs " << reference.face_snaps << ")";
    }
  };
  check(balls, 0.04, "two balls");
  check(abdomen_domain, 2.0, "abdomen");
}

TEST(Parallel, ErrorsOnWorkerThreadsReachTheCaller) {
  // A domain that fails on some points (here: far from the first octant),
  // queried concurrently by the labelling stage.
  std::atomic<int> calls{0};
  CGAL::Implicit_functions_cleaving_domain_3<K> failing(
      std::vector<Function>{[&](const P& p) {
                              ++calls;
                              if (p.x() > 0.9 && p.y() > 0.9 && p.z() > 0.9)
                                throw std::domain_error("no value here");
                              return p.x();
                            },
                            [](const P& p) { return -p.x(); }},
      K::Iso_cuboid_3(-1, -1, -1, 1, 1, 1));
  for (unsigned t : thread_counts)
    EXPECT_THROW(CGAL::make_cleaved_mesh_3(failing,
                                           CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 0.05,
                                                                        CGAL::parameters::grading = false),
                                           CGAL::parameters::threads = t),
                 std::domain_error)
        << t << " threads";
  EXPECT_GT(calls.load(), 0);
  // A progress callback that cancels (what Ctrl-C does in Python) stops the
  // call from any stage, whatever the number of threads.
  const auto domain = two_balls();
  for (unsigned t : thread_counts) {
    auto cancel = [](const char* stage, double) {
      if (std::string(stage) == "labelling lattice vertices") throw std::runtime_error("cancelled");
    };
    EXPECT_THROW(
        CGAL::make_cleaved_mesh_3(domain, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 0.05),
                                  CGAL::parameters::threads = t, CGAL::parameters::progress = cancel),
        std::runtime_error)
        << t << " threads";
  }
}

}  // namespace
