// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// peer_tetgen: TetGen 1.5 on a PLC made of OUR mesh's interface and boundary
// triangles (issue #6), one region seed per connected material region (the
// centroid of one tetrahedron of the region, attribute = material label).
//
//   peer_tetgen --input OURS.mesh --out MESH.mesh --result FILE [--switches pYq1.414]
//
// Switches: pYq1.414 + aV A Q, V = the volume constraint. `Y` keeps the input
// surface unsplit (without it TetGen splits every input facet and
// over-refines; see ../shared/notes/anchors.md). V is calibrated to our
// tet count: first V = box volume / our tets, then one secant step
// V *= tets / ours; the run closest to our count is the one reported (its
// time only; the peak RSS covers both runs).

#define TETLIBRARY
#include <tetgen.h>

#include "peer_common.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;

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

}  // namespace

int main(int argc, char** argv) {
  using namespace lc3_bench;
  const Args a(argc, argv);
  try {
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
      std::cerr << "peer_tetgen: a" << volume << " -> " << n << " tets in " << s << " s (ours " << target << ")\n";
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
    // Write medit; tets positively oriented (TetGen's are negatively oriented in CGAL's sense: check).
    std::ofstream out(a.need("out"));
    out.imbue(std::locale::classic());
    out << std::setprecision(17) << "MeshVersionFormatted 1\nDimension 3\nVertices\n" << best->numberofpoints << "\n";
    for (int i = 0; i < best->numberofpoints; ++i)
      out << best->pointlist[3 * i] << " " << best->pointlist[3 * i + 1] << " " << best->pointlist[3 * i + 2] << " 0\n";
    out << "Tetrahedra\n" << best->numberoftetrahedra << "\n";
    const int nc = best->numberofcorners;
    for (int t = 0; t < best->numberoftetrahedra; ++t) {
      int v[4];
      for (int j = 0; j < 4; ++j) v[j] = best->tetrahedronlist[nc * t + j];
      const K::Point_3 p[4] = {
          {best->pointlist[3 * v[0]], best->pointlist[3 * v[0] + 1], best->pointlist[3 * v[0] + 2]},
          {best->pointlist[3 * v[1]], best->pointlist[3 * v[1] + 1], best->pointlist[3 * v[1] + 2]},
          {best->pointlist[3 * v[2]], best->pointlist[3 * v[2] + 1], best->pointlist[3 * v[2] + 2]},
          {best->pointlist[3 * v[3]], best->pointlist[3 * v[3] + 1], best->pointlist[3 * v[3] + 2]}};
      if (CGAL::orientation(p[0], p[1], p[2], p[3]) == CGAL::NEGATIVE) std::swap(v[0], v[1]);
      const int label = best->numberoftetrahedronattributes > 0
                            ? int(std::lround(best->tetrahedronattributelist[t * best->numberoftetrahedronattributes]))
                            : 0;
      out << v[0] + 1 << " " << v[1] + 1 << " " << v[2] + 1 << " " << v[3] + 1 << " " << label << "\n";
    }
    out << "Triangles\n0\nEnd\n";
    if (!out) throw std::runtime_error("cannot write " + a.need("out"));
    append_result(a.need("result"),
                  {{"mesher", "tetgen"},
                   {"settings", a.str("switches", "pYq1.414") + "a" + num(best_volume, 4) + "AQ on our " +
                                    std::to_string(ours.triangles.size()) + " triangles, " +
                                    std::to_string(seeds.size()) + " region seeds"},
                   {"seconds", num(best_seconds)},
                   {"peak_rss_bytes", std::to_string(rss)},
                   {"tets", std::to_string(best_tets)}});
  } catch (const std::exception& e) {
    std::cerr << "peer_tetgen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
