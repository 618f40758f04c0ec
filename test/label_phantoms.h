// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Small generated label images with known answers for the indicator tests
// (test/test_faithful_indicators.cpp) and the accuracy driver
// (benchmark/indicator_accuracy.cpp): thin sheets, a tube, a speck, a cube
// and two labels touching along an edge, in a background of label 0.
// Spacing 1, origin 0: voxel (i,j,k) is the cube [i-1/2, i+1/2] x ...

#ifndef LC3_TEST_LABEL_PHANTOMS_H
#define LC3_TEST_LABEL_PHANTOMS_H

#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace lc3_phantoms {

using CGAL::Lattice_cleaving_3::Label_image;

inline Label_image blank(std::size_t n) {
  Label_image im;
  im.dims = {{n, n, n}};
  im.spacing = {{1, 1, 1}};
  im.origin = {{0, 0, 0}};
  im.voxel_type = "int32";
  im.labels.assign(n * n * n, 0);
  return im;
}

template <class F>
Label_image generate(std::size_t n, F label) {
  Label_image im = blank(n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) im.labels[i + n * (j + n * k)] = label(long(i), long(j), long(k));
  return im;
}

/// The names understood by phantom().
inline std::vector<std::string> phantom_names() {
  return {"axis_sheet", "oblique_sheet", "tube", "speck", "cube3", "edge_contact"};
}

/// Offsets of the oblique sheet's plane: voxels with
/// 0 <= 10 i + 2 j + k - oblique_offset < 13 (a standard digital plane: the
/// thinnest one without 6-tunnels; along x it is 1 voxel thick, 2 where it steps).
constexpr long oblique_offset = 100;

/// n = 24 for every phantom (a 24^3 image): big enough that the structures
/// stay 4+ voxels away from the box.
inline Label_image phantom(const std::string& name, std::size_t n = 24) {
  const long c = long(n) / 2;
  if (name == "axis_sheet")  // one voxel thick, perpendicular to x
    return generate(n, [=](long i, long, long) { return i == c ? 1 : 0; });
  if (name == "oblique_sheet")
    return generate(n, [=](long i, long j, long k) {
      const long s = 10 * i + 2 * j + k - oblique_offset;
      return (s >= 0 && s < 13) ? 1 : 0;
    });
  if (name == "tube")  // 2 x 2 voxels, along z
    return generate(n, [=](long i, long j, long) { return (i == c || i == c - 1) && (j == c || j == c - 1) ? 1 : 0; });
  if (name == "speck")
    return generate(n, [=](long i, long j, long k) { return i == c && j == c && k == c ? 1 : 0; });
  if (name == "cube3")
    return generate(n, [=](long i, long j, long k) {
      auto in = [=](long v) { return v >= c - 1 && v <= c + 1; };
      return in(i) && in(j) && in(k) ? 1 : 0;
    });
  if (name == "edge_contact")  // labels 1 and 2 share only the line x = y = c - 1/2, 4 <= z < n-4
    return generate(n, [=](long i, long j, long k) {
      if (k < 4 || k >= long(n) - 4) return 0;
      if (i < c && j < c && i >= 4 && j >= 4) return 1;
      if (i >= c && j >= c && i < long(n) - 4 && j < long(n) - 4) return 2;
      return 0;
    });
  throw std::invalid_argument("unknown phantom '" + name + "'");
}

}  // namespace lc3_phantoms

#endif  // LC3_TEST_LABEL_PHANTOMS_H
