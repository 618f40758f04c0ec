// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Throughput of Labeled_image_cleaving_domain_3::material_at / indicators on
// a label volume (default: ../shared/data/iso2mesh_brain_aseg.nrrd).
// Usage: bench_image_domain [volume] [calls]
// Query points: a regular lattice over the whole box (spacing chosen so that
// `calls` points cover it, like the mesher's lattice-vertex queries),
// traversed x fastest; then indicators() of two materials at scattered points.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#ifndef LC3_SHARED_DATA_DIR
#define LC3_SHARED_DATA_DIR "../shared/data"
#endif

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(LC3_SHARED_DATA_DIR) + "/iso2mesh_brain_aseg.nrrd";
  const long calls = argc > 2 ? std::atol(argv[2]) : 20000000L;
  const auto img = CGAL::Lattice_cleaving_3::read_label_image(path);
  std::printf("%s: %zux%zux%zu\n", path.c_str(), img.dims[0], img.dims[1], img.dims[2]);
  for (int d = 1; d <= 3; ++d) {
    auto t0 = std::chrono::steady_clock::now();
    CGAL::Labeled_image_cleaving_domain_3<K> dom(img, d);
    const double tb = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& box = dom.bbox();
    // lattice spacing chosen so that `calls` points cover the whole box
    const double vol = (box.xmax() - box.xmin()) * (box.ymax() - box.ymin()) * (box.zmax() - box.zmin());
    const double h = std::cbrt(vol / double(calls));
    const long nx = long((box.xmax() - box.xmin()) / h), ny = long((box.ymax() - box.ymin()) / h);
    long checksum = 0, n = 0;
    t0 = std::chrono::steady_clock::now();
    for (long q = 0; n < calls; ++q) {
      const long i = q % nx, j = (q / nx) % ny, k = q / (nx * ny);
      const K::Point_3 p(box.xmin() + (double(i) + 0.5) * h, box.ymin() + (double(j) + 0.5) * h,
                         box.zmin() + (double(k) + 0.5) * h);
      checksum += dom.material_at(p);
      ++n;
    }
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // indicators() of two materials at random-ish points (root finding pattern)
    const int mats[2] = {0, 1};
    double out[2], acc = 0;
    const long ncalls2 = calls / 10;
    auto t1 = std::chrono::steady_clock::now();
    for (long q = 0; q < ncalls2; ++q) {
      const double u = double((q * 7919) % 100003) / 100003.0, v = double((q * 104729) % 100019) / 100019.0,
                   w = double((q * 1299709) % 100043) / 100043.0;
      const K::Point_3 p(box.xmin() + u * (box.xmax() - box.xmin()), box.ymin() + v * (box.ymax() - box.ymin()),
                         box.zmin() + w * (box.zmax() - box.zmin()));
      dom.indicators(p, mats, 2, out);
      acc += out[0] + out[1];
    }
    const double t2 = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    std::printf("degree %d: build %.3f s, material_at %.1f M calls/s (checksum %ld), indicators(2) %.1f M calls/s (%g)\n",
                d, tb, double(n) / t * 1e-6, checksum, double(ncalls2) / t2 * 1e-6, acc);
  }
  return 0;
}
