// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Throughput of Labeled_image_cleaving_domain_3::material_at and
// indicators() on a 256^3 label volume (iso2mesh_brain_aseg, 41 labels, from
// ../shared/data; falls back to the bundled totalseg_abdomen_small).
//
// material_at: a regular lattice over the whole box, spacing chosen so that
// 2^24 points cover it, traversed x fastest (the mesher's lattice-vertex
// query pattern). indicators(): two materials at scattered points (the
// root-finding pattern). Argument: the indicators, 0 = faithful (the
// default), 1..3 = B-spline of that degree (bspline1..3).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#ifndef LC3_SHARED_DATA_DIR
#define LC3_SHARED_DATA_DIR "../shared/data"
#endif
#ifndef LC3_TEST_DATA_DIR
#define LC3_TEST_DATA_DIR "test/data"
#endif

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_image_cleaving_domain_3<K>;
using Indicators = CGAL::Lattice_cleaving_3::Label_indicators;

Indicators indicators_of(long arg) {
  const Indicators all[] = {Indicators::faithful, Indicators::bspline1, Indicators::bspline2, Indicators::bspline3};
  return all[arg];
}

const CGAL::Lattice_cleaving_3::Label_image& volume() {
  static const CGAL::Lattice_cleaving_3::Label_image img = [] {
    const std::string big = std::string(LC3_SHARED_DATA_DIR) + "/iso2mesh_brain_aseg.nrrd";
    if (std::ifstream(big)) return CGAL::Lattice_cleaving_3::read_label_image(big);
    return CGAL::Lattice_cleaving_3::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd");
  }();
  return img;
}

void BM_material_at(benchmark::State& state) {
  const Domain dom(volume(), CGAL::parameters::indicators = indicators_of(state.range(0)));
  state.SetLabel(CGAL::Lattice_cleaving_3::to_string(dom.indicator_kind()));
  const auto& box = dom.bbox();
  const double calls = double(1 << 24);
  const double vol = (box.xmax() - box.xmin()) * (box.ymax() - box.ymin()) * (box.zmax() - box.zmin());
  const double h = std::cbrt(vol / calls);
  const long nx = long((box.xmax() - box.xmin()) / h), ny = long((box.ymax() - box.ymin()) / h),
             nz = long((box.zmax() - box.zmin()) / h);
  long q = 0, items = 0;
  for (auto _ : state) {
    for (int r = 0; r < 4096; ++r, ++q) {
      if (q >= nx * ny * nz) q = 0;
      const long i = q % nx, j = (q / nx) % ny, k = q / (nx * ny);
      const K::Point_3 p(box.xmin() + (double(i) + 0.5) * h, box.ymin() + (double(j) + 0.5) * h,
                         box.zmin() + (double(k) + 0.5) * h);
      benchmark::DoNotOptimize(dom.material_at(p));
    }
    items += 4096;
  }
  state.SetItemsProcessed(items);
  state.counters["materials"] = dom.number_of_materials();
}

void BM_indicators_2(benchmark::State& state) {
  const Domain dom(volume(), CGAL::parameters::indicators = indicators_of(state.range(0)));
  state.SetLabel(CGAL::Lattice_cleaving_3::to_string(dom.indicator_kind()));
  const auto& box = dom.bbox();
  const int mats[2] = {0, 1};
  double out[2];
  long q = 0, items = 0;
  for (auto _ : state) {
    for (int r = 0; r < 4096; ++r, ++q) {
      const double u = double((q * 7919) % 100003) / 100003.0, v = double((q * 104729) % 100019) / 100019.0,
                   w = double((q * 1299709) % 100043) / 100043.0;
      const K::Point_3 p(box.xmin() + u * (box.xmax() - box.xmin()), box.ymin() + v * (box.ymax() - box.ymin()),
                         box.zmin() + w * (box.zmax() - box.zmin()));
      dom.indicators(p, mats, 2, out);
      benchmark::DoNotOptimize(out[0] + out[1]);
    }
    items += 4096;
  }
  state.SetItemsProcessed(items);
}

void BM_build(benchmark::State& state) {
  for (auto _ : state) {
    std::unique_ptr<Domain> d(new Domain(volume()));
    benchmark::DoNotOptimize(d->number_of_materials());
  }
  state.SetItemsProcessed(long(state.iterations()) * long(volume().number_of_voxels()));
}

}  // namespace

BENCHMARK(BM_material_at)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_indicators_2)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_build)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
