// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// peers: the peer benchmark's meshers in one program (issues #6, #11): our
// mesher, CGAL Mesh_3 (5.5) and TetGen (1.5) in one translation unit, each
// writing a medit mesh (tetrahedra only) and appending "key value" lines to
// a result file (scripts/benchmark_peers.sh, benchmark/peers_report.py).
//
//   peers --mesher cleave --input IMAGE.nrrd --cell-size H --out MESH.mesh --result FILE [--uniform]
//         [--threads N] [--improve-out IMPROVED.mesh --improve-result FILE2]
//   peers --mesher mesh3 --input IMAGE.nrrd --mode calibrate --target-tets N --result FILE [--tolerance F]
//   peers --mesher mesh3 --input IMAGE.nrrd --mode default|seeded|odt --size S --out MESH.mesh --result FILE
//         [--threads N]
//   peers --mesher tetgen --input OURS.mesh --out MESH.mesh --result FILE [--switches pYq1.414]
//
// Without --mesher, the program's name chooses (peer_cleave, peer_mesh3,
// peer_tetgen: the build links these names to this program, for the
// scripts that call the former three programs).
//
// cleave: CGAL::make_cleaved_mesh_3 with the default criteria (or a cell
// size; --uniform: no grading), single-threaded by default. With
// --improve-out, also the same mesh after improve_quality (the pass of
// `cleave3 --improve`, default options), its own result file: seconds =
// meshing + pass.
//
// mesh3: the image is read with our reader and converted in memory to a
// CGAL::Image_3 padded by one voxel of value 0 on every side, with label 0
// mapped to an unused value (peer_mesh_3.h): so Mesh_3 meshes the whole
// image box, background included, like our mesher. The output is put back
// into the image's coordinates with label 0 restored (from_c3t3).
// Criteria from one size parameter S (mm): facet_angle 30, facet_size S,
// facet_distance S/3, cell_radius_edge_ratio 3, cell_size S. Modes:
//   calibrate  refinement only (no optimizers) with S chosen by a few
//              log-log secant ("bisection") steps so that the tet count is
//              within a factor --tolerance (default 1.25) of --target-tets
//              (4 runs at most; the closest is taken); prints S.
//   default    make_mesh_3 (perturb + exude, CGAL's default; their time
//              limits = the refinement time, so counts vary run to run).
//   seeded     initialize_triangulation_from_labeled_image (one seed per
//              connected component of every label) + refine_mesh_3
//              (perturb + exude).
//   odt        make_mesh_3 + ODT smoothing (max 10 iterations) + perturb +
//              exude (default initialisation: on Colin27 the seeded
//              initialisation gave 3x the tets of the default one at the
//              same size, and ODT on top of it did not fit the time budget).
// --threads N > 1: a CGAL::Parallel_tag triangulation, TBB limited to N
// threads (tbb::global_control); modes default and calibrate only.
//
// tetgen: TetGen on a PLC made of OUR mesh's interface and boundary
// triangles, one region seed per connected material region (the centroid of
// one tetrahedron of the region, attribute = material label). Switches:
// pYq1.414 + aV A Q, V = the volume constraint. `Y` keeps the input surface
// unsplit (without it TetGen splits every input facet and over-refines; see
// ../shared/notes/anchors.md). V is calibrated to our tet count: first V =
// box volume / our tets, then one secant step V *= tets / ours; the run
// closest to our count is the one reported (its time only; the peak RSS
// covers both runs).

#include "peer_common.h"
#include "peer_mesh_3.h"

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/improve_quality.h>
#include <CGAL/Mesh_3/initialize_triangulation_from_labeled_image.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numeric>
#include <type_traits>
#include <unordered_map>

#include <tbb/global_control.h>

// Last: tetgen.h defines macros (REAL, ...) that no header after it sees.
#define TETLIBRARY
#include <tetgen.h>

namespace {

using namespace lc3_bench;
namespace LC = CGAL::Lattice_cleaving_3;
namespace M3 = lc3_mesh_3;
namespace P = CGAL::parameters;
using K = M3::K;
using Mesh = M3::Mesh;

void write_mesh(const std::string& path, const Mesh& mesh) {
  std::ofstream out(path);
  if (!CGAL::IO::write_MEDIT(out, mesh) || !out) throw std::runtime_error("cannot write " + path);
}

void run_cleave(const Args& a) {
  const LC::Label_image image = LC::read_label_image(a.need("input"));
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const CGAL::Cleaving_criteria_3<K> criteria(P::cell_size = a.real("cell-size", 0),
                                              P::grading = !a.has("uniform"));
  LC::Cleaving_statistics stats;
  const double c0 = cpu_seconds();
  const double t0 = now_seconds();
  const Mesh mesh = CGAL::make_cleaved_mesh_3(domain, criteria, P::threads = unsigned(a.real("threads", 1)),
                                              P::statistics = &stats);
  const double seconds = now_seconds() - t0;
  const double cpu = cpu_seconds() - c0;
  const std::size_t rss = peak_rss_bytes();
  write_mesh(a.need("out"), mesh);
  append_result(a.need("result"), {{"mesher", "cleaving"},
                                   {"settings", std::string(a.has("uniform") ? "uniform" : "graded") +
                                                    " cell " + num(a.real("cell-size", 0)) + ", threads(" +
                                                    num(a.real("threads", 1)) + ")"},
                                   {"seconds", num(seconds)},
                                   {"cpu_seconds", num(cpu)},
                                   {"peak_rss_bytes", std::to_string(rss)},
                                   {"octree_levels", std::to_string(stats.octree_levels)},
                                   {"tets", std::to_string(mesh.tetrahedra.size())}});
  if (!a.has("improve-out")) return;
  // The quality pass on a copy of the same mesh: what `cleave3 --improve`
  // and `CGAL::parameters::improve_quality = true` do after meshing.
  Mesh improved = mesh;
  const double t1 = now_seconds();
  const LC::Quality_statistics q = LC::improve_quality(improved);
  const double pass_seconds = now_seconds() - t1;
  write_mesh(a.need("improve-out"), improved);
  append_result(a.need("improve-result"),
                {{"mesher", "cleaving_improved"},
                 {"settings", std::string(a.has("uniform") ? "uniform" : "graded") + " cell " +
                                  num(a.real("cell-size", 0)) + ", threads(" + num(a.real("threads", 1)) +
                                  ") + improve_quality (default Quality_options)"},
                 {"seconds", num(seconds + pass_seconds)},
                 {"pass_seconds", num(pass_seconds)},
                 {"pass_vertices_moved", std::to_string(q.vertices_moved)},
                 {"pass_flips", std::to_string(q.flips)},
                 {"pass_work_limit_reached", q.work_limit_reached ? "1" : "0"},
                 {"pass_max_relative_volume_change", num(q.max_relative_volume_change, 4)},
                 {"peak_rss_bytes", std::to_string(peak_rss_bytes())},
                 {"octree_levels", std::to_string(stats.octree_levels)},
                 {"tets", std::to_string(improved.tetrahedra.size())}});
}

// Mesh_3 with the triangulation of `Tag` (Sequential_tag or Parallel_tag).
template <class Tag>
void run_mesh3_with(const Args& a, unsigned threads) {
  using C3t3 = typename M3::Types<Tag>::C3t3;
  using Criteria = typename M3::Types<Tag>::Criteria;
  constexpr bool parallel = std::is_same_v<Tag, CGAL::Parallel_tag>;
  const LC::Label_image in = LC::read_label_image(a.need("input"));
  const M3::Image conv = M3::image_3(in, true);
  const M3::Domain domain = M3::Domain::create_labeled_image_mesh_domain(conv.image);
  const std::string mode = a.need("mode");
  const std::string result = a.need("result");

  if (mode == "calibrate") {
    const double target = a.real("target-tets", 0);
    if (!(target > 0)) throw std::runtime_error("--target-tets needed");
    // Close enough: within this factor of the target (default 1.25).
    const double tolerance = a.real("tolerance", 1.25);
    if (!(tolerance > 1)) throw std::runtime_error("--tolerance must be > 1");
    double box = 1;
    for (int d = 0; d < 3; ++d) box *= double(in.dims[std::size_t(d)]) * in.spacing[std::size_t(d)];
    // A regular tet of edge e has volume e^3/8.49; cell_size bounds the circumradius (0.61 e).
    double s = a.real("size", 0.61 * std::cbrt(8.49 * box / target));
    std::vector<std::pair<double, double>> tries;  // (s, tets)
    for (int step = 0; step < 4; ++step) {
      C3t3 c3t3 =
          CGAL::make_mesh_3<C3t3>(domain, M3::criteria<Criteria>(s, s / 3), P::no_perturb(), P::no_exude());
      const double n = double(c3t3.number_of_cells_in_complex());
      std::cerr << "peers --mesher mesh3: calibrate step " << step << ": size " << s << " -> " << n
                << " tets (target " << target << ")\n";
      tries.emplace_back(s, n);
      if (n > target / tolerance && n < target * tolerance) break;  // the final runs add/remove ~5-10%
      double slope = -3;                                            // tets ~ s^-3 (volume) ... s^-2 (surface)
      if (tries.size() >= 2) {
        const auto& [s0, n0] = tries[tries.size() - 2];
        const double sl = std::log(n / n0) / std::log(s / s0);
        if (std::isfinite(sl) && sl < -1 && sl > -4) slope = sl;
      }
      s *= std::pow(target / n, 1.0 / slope);
    }
    // The closest try.
    auto best = *std::min_element(tries.begin(), tries.end(), [&](const auto& x, const auto& y) {
      return std::abs(std::log(x.second / target)) < std::abs(std::log(y.second / target));
    });
    append_result(result, {{"size", num(best.first, 8)},
                           {"calibration_steps", std::to_string(tries.size())},
                           {"calibration_tets", num(best.second, 10)}});
    return;
  }

  const double s = a.real("size", 0);
  if (!(s > 0)) throw std::runtime_error("--size needed");
  const Criteria criteria = M3::criteria<Criteria>(s, s / 3);
  const double c0 = cpu_seconds();
  const double t0 = now_seconds();
  C3t3 c3t3;
  std::string settings;
  if (mode == "default") {
    c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria);
    settings = "make_mesh_3 default (perturb+exude)";
  } else if constexpr (!parallel) {
    if (mode == "seeded") {
      ::initialize_triangulation_from_labeled_image(c3t3, domain, conv.image, criteria, (unsigned char)0);
      CGAL::refine_mesh_3(c3t3, domain, criteria);
      settings = "seeded from the image + refine_mesh_3 (perturb+exude)";
    } else if (mode == "odt") {
      c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, P::odt(P::max_iteration_number = 10));
      settings = "make_mesh_3 + ODT (10 it.) + perturb + exude";
    } else {
      throw std::runtime_error("unknown --mode " + mode);
    }
  } else {
    // Only the default run is compiled for Parallel_tag (each mode is one
    // more instantiation of Mesh_3 in this heavy translation unit).
    throw std::runtime_error("--threads > 1: only --mode default or calibrate, not " + mode);
  }
  const double seconds = now_seconds() - t0;
  const double cpu = cpu_seconds() - c0;
  const std::size_t rss = peak_rss_bytes();
  const Mesh mesh = M3::to_image_mesh(c3t3, conv);
  write_mesh(a.need("out"), mesh);
  const std::size_t tets = mesh.tetrahedra.size();
  settings += parallel ? ", Parallel_tag, " + std::to_string(threads) + " threads" : ", Sequential_tag";
  append_result(result, {{"mesher", "mesh3_" + mode},
                         {"settings", settings + ", size " + num(s, 4) + " mm (fs=cs=size, fd=size/3)"},
                         {"threads", std::to_string(threads)},
                         {"seconds", num(seconds)},
                         {"cpu_seconds", num(cpu)},
                         {"peak_rss_bytes", std::to_string(rss)},
                         {"tets", std::to_string(tets)}});
}

// --threads N (default 1): 1 is Sequential_tag, N > 1 Parallel_tag with TBB
// limited to N threads.
void run_mesh3(const Args& a) {
  const double t = a.real("threads", 1);
  if (!(t >= 1 && t <= 1024 && t == std::floor(t))) throw std::runtime_error("--threads must be 1..1024");
  const unsigned threads = unsigned(t);
  if (threads == 1) return run_mesh3_with<CGAL::Sequential_tag>(a, 1);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  run_mesh3_with<CGAL::Parallel_tag>(a, threads);
}

struct Dsu {
  std::vector<std::size_t> p;
  explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  std::size_t find(std::size_t x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { p[find(a)] = find(b); }
};

struct Key_hash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
    return (std::size_t(k[0]) * 0x9E3779B97F4A7C15ull) ^ (std::size_t(k[1]) * 0xC2B2AE3D27D4EB4Full) ^ k[2];
  }
};

void run_tetgen(const Args& a) {
  Mesh ours;
  {
    std::ifstream in(a.need("input"));
    std::string err;
    if (!CGAL::IO::read_MEDIT(in, ours, &err)) throw std::runtime_error(a.need("input") + ": " + err);
  }
  // Connected material regions: tets sharing a face, same material.
  Dsu dsu(ours.tetrahedra.size());
  {
    std::unordered_map<std::array<std::uint32_t, 3>, std::size_t, Key_hash> face;
    face.reserve(ours.tetrahedra.size() * 2);
    static const int f[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    for (std::size_t t = 0; t < ours.tetrahedra.size(); ++t)
      for (const auto& fi : f) {
        std::array<std::uint32_t, 3> k = {ours.tetrahedra[t][fi[0]], ours.tetrahedra[t][fi[1]],
                                          ours.tetrahedra[t][fi[2]]};
        std::sort(k.begin(), k.end());
        auto [it, fresh] = face.emplace(k, t);
        if (!fresh) {
          if (ours.materials[it->second] == ours.materials[t]) dsu.unite(it->second, t);
          face.erase(it);
        }
      }
  }
  std::vector<std::size_t> seeds;
  for (std::size_t t = 0; t < ours.tetrahedra.size(); ++t)
    if (dsu.find(t) == t) seeds.push_back(t);

  // PLC: the vertices used by triangles, one facet per triangle.
  std::vector<int> remap(ours.points.size(), -1);
  std::vector<std::uint32_t> used;
  for (const auto& tri : ours.triangles)
    for (auto v : tri)
      if (remap[v] < 0) {
        remap[v] = int(used.size());
        used.push_back(v);
      }
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& p : ours.points)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], CGAL::to_double(p[d]));
      hi[d] = std::max(hi[d], CGAL::to_double(p[d]));
    }
  const double box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  const double target = double(ours.tetrahedra.size());

  auto run = [&](double volume, tetgenio& out) -> double {
    tetgenio in;
    in.firstnumber = 0;
    in.numberofpoints = int(used.size());
    in.pointlist = new REAL[used.size() * 3];
    for (std::size_t i = 0; i < used.size(); ++i)
      for (int d = 0; d < 3; ++d) in.pointlist[3 * i + d] = CGAL::to_double(ours.points[used[i]][d]);
    in.numberoffacets = int(ours.triangles.size());
    in.facetlist = new tetgenio::facet[ours.triangles.size()];
    in.facetmarkerlist = new int[ours.triangles.size()];
    for (std::size_t i = 0; i < ours.triangles.size(); ++i) {
      tetgenio::facet& f = in.facetlist[i];
      tetgenio::init(&f);
      f.numberofpolygons = 1;
      f.polygonlist = new tetgenio::polygon[1];
      tetgenio::init(&f.polygonlist[0]);
      f.polygonlist[0].numberofvertices = 3;
      f.polygonlist[0].vertexlist = new int[3];
      for (int j = 0; j < 3; ++j) f.polygonlist[0].vertexlist[j] = remap[ours.triangles[i][std::size_t(j)]];
      in.facetmarkerlist[i] = 1;
    }
    in.numberofregions = int(seeds.size());
    in.regionlist = new REAL[seeds.size() * 5];
    for (std::size_t r = 0; r < seeds.size(); ++r) {
      const auto& t = ours.tetrahedra[seeds[r]];
      for (int d = 0; d < 3; ++d) {
        double c = 0;
        for (auto v : t) c += CGAL::to_double(ours.points[v][d]);
        in.regionlist[5 * r + d] = c / 4;
      }
      in.regionlist[5 * r + 3] = ours.materials[seeds[r]];
      in.regionlist[5 * r + 4] = -1;
    }
    std::string sw = a.str("switches", "pYq1.414") + "a" + num(volume, 8) + "AQ";
    std::vector<char> swc(sw.begin(), sw.end());
    swc.push_back(0);
    const double t0 = now_seconds();
    tetrahedralize(swc.data(), &in, &out);
    return now_seconds() - t0;
  };

  double volume = box / target;
  double best_seconds = 0, best_err = 1e300, best_volume = volume;
  std::size_t best_tets = 0;
  std::unique_ptr<tetgenio> best;
  for (int step = 0; step < 2; ++step) {
    auto out = std::make_unique<tetgenio>();
    const double s = run(volume, *out);
    const double n = out->numberoftetrahedra;
    std::cerr << "peers --mesher tetgen: a" << volume << " -> " << n << " tets in " << s << " s (ours "
              << target << ")\n";
    const double err = std::abs(std::log(n / target));
    if (err < best_err) {
      best_err = err;
      best_seconds = s;
      best_volume = volume;
      best_tets = std::size_t(n);
      best = std::move(out);
    }
    if (err < std::log(1.2)) break;
    volume *= n / target;
  }
  const std::size_t rss = peak_rss_bytes();
  // Tetrahedra positively oriented (TetGen's are negatively oriented in CGAL's sense: check).
  Mesh mesh;
  for (int i = 0; i < best->numberofpoints; ++i)
    mesh.points.emplace_back(best->pointlist[3 * i], best->pointlist[3 * i + 1], best->pointlist[3 * i + 2]);
  const int nc = best->numberofcorners;
  for (int t = 0; t < best->numberoftetrahedra; ++t) {
    Mesh::Tetrahedron v;
    for (std::size_t j = 0; j < 4; ++j) v[j] = Mesh::Index(best->tetrahedronlist[nc * t + int(j)]);
    if (CGAL::orientation(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]) ==
        CGAL::NEGATIVE)
      std::swap(v[0], v[1]);
    mesh.tetrahedra.push_back(v);
    mesh.materials.push_back(
        best->numberoftetrahedronattributes > 0
            ? int(std::lround(best->tetrahedronattributelist[t * best->numberoftetrahedronattributes]))
            : 0);
  }
  write_mesh(a.need("out"), mesh);
  append_result(a.need("result"),
                {{"mesher", "tetgen"},
                 {"settings", a.str("switches", "pYq1.414") + "a" + num(best_volume, 4) + "AQ on our " +
                                  std::to_string(ours.triangles.size()) + " triangles, " +
                                  std::to_string(seeds.size()) + " region seeds"},
                 {"seconds", num(best_seconds)},
                 {"peak_rss_bytes", std::to_string(rss)},
                 {"tets", std::to_string(best_tets)}});
}

}  // namespace

int main(int argc, char** argv) {
  const Args a(argc, argv);
  std::string mesher = a.str("mesher");
  if (mesher.empty()) {
    const std::string name = std::string(argv[0]).substr(std::string(argv[0]).find_last_of('/') + 1);
    if (name == "peer_cleave") mesher = "cleave";
    if (name == "peer_mesh3") mesher = "mesh3";
    if (name == "peer_tetgen") mesher = "tetgen";
  }
  try {
    if (mesher == "cleave")
      run_cleave(a);
    else if (mesher == "mesh3")
      run_mesh3(a);
    else if (mesher == "tetgen")
      run_tetgen(a);
    else {
      std::cerr << "peers: --mesher cleave|mesh3|tetgen needed\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "peers --mesher " << mesher << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
