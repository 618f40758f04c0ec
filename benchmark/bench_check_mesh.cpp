// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Speed of the mesh checker and of medit I/O on Kuhn box meshes
// (6 n^3 tetrahedra; n = 120 gives 10.4M, the size the checker must handle).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>
#include <benchmark/benchmark.h>

#include <map>
#include <sstream>
#include <string>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;

const Mesh& box_mesh(int n) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, CGAL::Lattice_cleaving_3::make_kuhn_box_mesh<K>(n)).first;
  return it->second;
}

void BM_check_mesh(benchmark::State& state) {
  const Mesh& mesh = box_mesh(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const auto r = CGAL::Lattice_cleaving_3::check_mesh(mesh);
    if (!r.valid()) state.SkipWithError("reference mesh reported invalid");
    benchmark::DoNotOptimize(r.volume);
  }
  state.counters["tets"] = static_cast<double>(mesh.tetrahedra.size());
  state.counters["tets_per_s"] = benchmark::Counter(static_cast<double>(mesh.tetrahedra.size()),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_check_mesh)->Arg(20)->Arg(60)->Arg(120)->Unit(benchmark::kMillisecond);

void BM_write_MEDIT(benchmark::State& state) {
  const Mesh& mesh = box_mesh(static_cast<int>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream os;
    CGAL::IO::write_MEDIT(os, mesh);
    bytes = os.str().size();
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes * state.iterations()));
}
BENCHMARK(BM_write_MEDIT)->Arg(20)->Arg(60)->Unit(benchmark::kMillisecond);

void BM_read_MEDIT(benchmark::State& state) {
  std::ostringstream os;
  CGAL::IO::write_MEDIT(os, box_mesh(static_cast<int>(state.range(0))));
  const std::string text = os.str();
  for (auto _ : state) {
    std::istringstream is(text);
    Mesh mesh;
    if (!CGAL::IO::read_MEDIT(is, mesh)) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(mesh.points.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(text.size() * state.iterations()));
}
BENCHMARK(BM_read_MEDIT)->Arg(20)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
