// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// One slice of the local feature size of a label volume, for the figure of
// doc/sizing_field.md (benchmark/plot_sizing_field.py draws it):
//
//   sizing_field_slice VOLUME AXIS INDEX OUT_PREFIX
//
// writes OUT_PREFIX.labels (uint16) and OUT_PREFIX.lfs (float32, mm), both
// row-major (rows along the second remaining axis), and prints
// "width height spacing_u spacing_v" on stdout.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: sizing_field_slice VOLUME AXIS(0-2) INDEX OUT_PREFIX\n");
    return 2;
  }
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(CGAL::Lattice_cleaving_3::read_label_image(argv[1]));
  const int axis = std::atoi(argv[2]);
  const auto& d = domain.dims();
  const std::size_t index = std::size_t(std::atol(argv[3]));
  if (axis < 0 || axis > 2 || index >= d[std::size_t(axis)]) {
    std::fprintf(stderr, "sizing_field_slice: axis must be 0-2 and index below %zu\n", d[std::size_t(axis)]);
    return 2;
  }
  const std::vector<float> lfs = CGAL::Lattice_cleaving_3::local_feature_size(domain);
  const std::size_t ua = std::size_t(axis == 0 ? 1 : 0), va = std::size_t(axis == 2 ? 1 : 2);
  std::vector<std::uint16_t> labels;
  std::vector<float> values;
  for (std::size_t v = 0; v < d[va]; ++v)
    for (std::size_t u = 0; u < d[ua]; ++u) {
      std::size_t c[3];
      c[axis] = index;
      c[ua] = u;
      c[va] = v;
      labels.push_back(std::uint16_t(domain.voxel_material(c[0], c[1], c[2])));
      values.push_back(lfs[c[0] + d[0] * (c[1] + d[1] * c[2])]);
    }
  const std::string prefix = argv[4];
  std::ofstream(prefix + ".labels", std::ios::binary)
      .write(reinterpret_cast<const char*>(labels.data()), std::streamsize(labels.size() * 2));
  std::ofstream(prefix + ".lfs", std::ios::binary)
      .write(reinterpret_cast<const char*>(values.data()), std::streamsize(values.size() * 4));
  std::printf("%zu %zu %g %g\n", d[ua], d[va], domain.spacing()[ua], domain.spacing()[va]);
  return 0;
}
