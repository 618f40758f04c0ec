// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The data-driven sizing field: exact distance transforms against brute
// force, local feature size on shapes with known answers, the exact grading
// (Lipschitz) limit and min_in_box of Sizing_grid, and Label_pyramid.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Indicator_volumes_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/internal/feature_size.h>
#include <CGAL/Lattice_cleaving_3/internal/label_pyramid.h>
#include <CGAL/Lattice_cleaving_3/internal/sizing_grid.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#ifndef LC3_TEST_DATA_DIR
#define LC3_TEST_DATA_DIR "test/data"
#endif

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using namespace CGAL::Lattice_cleaving_3::internal;
using Dims = std::array<std::size_t, 3>;
using Spacing = std::array<double, 3>;

Voxel_labels make_labels(const Dims& d, const Spacing& s, const std::function<int(int, int, int)>& f) {
  Voxel_labels labels(d, s, {0, 0, 0});
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) labels.set(i, j, k, f(int(i), int(j), int(k)));
  return labels;
}

std::size_t index(const Dims& d, std::size_t i, std::size_t j, std::size_t k) {
  return i + d[0] * (j + d[1] * k);
}

// Squared distance from every voxel centre to the nearest centre of a face
// between two differently labelled voxels, by enumeration.
std::vector<double> brute_force_interface_distance(const Voxel_labels& labels) {
  const Dims d = labels.dims();
  const Spacing s = labels.spacing();
  std::vector<std::array<double, 3>> sites;
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) {
        const std::size_t c[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          std::size_t n[3] = {i, j, k};
          if (++n[a] >= d[std::size_t(a)]) continue;
          if (labels.voxel_material(i, j, k) == labels.voxel_material(n[0], n[1], n[2])) continue;
          std::array<double, 3> p;
          for (int b = 0; b < 3; ++b)
            p[std::size_t(b)] = (double(c[b]) + (a == b ? 0.5 : 0.0)) * s[std::size_t(b)];
          sites.push_back(p);
        }
      }
  std::vector<double> out(d[0] * d[1] * d[2], std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& p : sites) {
          const double dx = double(i) * s[0] - p[0], dy = double(j) * s[1] - p[1],
                       dz = double(k) * s[2] - p[2];
          best = std::min(best, dx * dx + dy * dy + dz * dz);
        }
        out[index(d, i, j, k)] = best;
      }
  return out;
}

TEST(FeatureSize, InterfaceTransformMatchesBruteForceOnRandomVolumes) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const Dims d = {std::size_t(1 + rng() % 9), std::size_t(1 + rng() % 8), std::size_t(1 + rng() % 7)};
    std::uniform_real_distribution<double> sp(0.3, 2.5);
    const Spacing s = {sp(rng), sp(rng), sp(rng)};
    const int n_labels = 2 + int(rng() % 4);
    // Sparse interfaces some trials, dense others.
    const double p_change = trial % 2 ? 0.9 : 0.08;
    std::uniform_real_distribution<double> u(0, 1);
    int current = 0;
    const Voxel_labels labels = make_labels(d, s, [&](int, int, int) {
      if (u(rng) < p_change) current = int(rng() % unsigned(n_labels));
      return current;
    });
    const Face_offsets ft = interface_feature_transform(labels);
    const std::vector<double> expected = brute_force_interface_distance(labels);
    const Voxel_grid g(d, s);
    for (std::size_t v = 0; v < g.size(); ++v) {
      const double got = g.squared_length(ft[v]);
      if (std::isinf(expected[v])) {
        EXPECT_TRUE(std::isinf(got)) << "trial " << trial << " voxel " << v;
      } else {
        EXPECT_NEAR(got, expected[v], 1e-9 * (1 + expected[v])) << "trial " << trial << " voxel " << v;
      }
    }
  }
}

TEST(FeatureSize, SquaredDistanceTransformMatchesBruteForce) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Dims d = {std::size_t(1 + rng() % 10), std::size_t(1 + rng() % 9), std::size_t(1 + rng() % 8)};
    std::uniform_real_distribution<double> sp(0.3, 2.5);
    const Spacing s = {sp(rng), sp(rng), sp(rng)};
    const Voxel_grid g(d, s);
    auto position = [&](std::size_t v) {
      return std::array<double, 3>{double(v % d[0]) * s[0], double((v / d[0]) % d[1]) * s[1],
                                   double(v / (d[0] * d[1])) * s[2]};
    };
    std::vector<float> values(g.size(), std::numeric_limits<float>::infinity());
    std::vector<std::size_t> sites;
    for (std::size_t v = 0; v < g.size(); ++v)
      if (rng() % 10 == 0) {
        values[v] = 0;
        sites.push_back(v);
      }
    squared_distance_transform(g, values);
    for (std::size_t v = 0; v < g.size(); ++v) {
      double best = std::numeric_limits<double>::infinity();
      const auto p = position(v);
      for (std::size_t w : sites) {
        const auto q = position(w);
        best = std::min(best, (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                  (p[2] - q[2]) * (p[2] - q[2]));
      }
      if (std::isinf(best)) {
        EXPECT_TRUE(std::isinf(values[v]));
      } else {
        EXPECT_NEAR(values[v], best, 1e-5 * (1 + best)) << "trial " << trial;
      }
    }
  }
}

// Slab of label 1, thickness t voxels along axis `axis`, in label 0. At a
// voxel centre at distance e from the nearer wall, the exact value of the
// definition is e + |t/2 - e| ... measured from the true mid-plane: the
// distance to the interface plus the distance to the mid-plane. The medial
// axis is found at voxel centres, so the tolerance is half a voxel along
// the normal.
TEST(FeatureSize, SlabIsHalfItsThicknessAtItsSurface) {
  for (int axis = 0; axis < 3; ++axis)
    for (int t = 1; t <= 8; ++t) {
      Dims d = {12, 12, 12};
      d[std::size_t(axis)] = std::size_t(t + 16);
      Spacing s = {1.0, 1.0, 1.0};
      s[std::size_t(axis)] = 1.5;
      const int k0 = 8;
      const Voxel_labels labels = make_labels(d, s, [&](int i, int j, int k) {
        const int c[3] = {i, j, k};
        return (c[axis] >= k0 && c[axis] < k0 + t) ? 1 : 0;
      });
      const std::vector<float> lfs = local_feature_size(labels);
      const double h = s[std::size_t(axis)];
      const double mid = (k0 + (t - 1) / 2.0) * h;
      const double wall0 = (k0 - 0.5) * h, wall1 = (k0 + t - 0.5) * h;
      for (int c = 0; c < int(d[std::size_t(axis)]); ++c) {
        std::size_t ijk[3] = {5, 6, 7};
        ijk[axis] = std::size_t(c);
        const double x = c * h;
        const double d_interface = std::min(std::abs(x - wall0), std::abs(x - wall1));
        const double expected = d_interface + std::abs(x - mid);
        const double got = lfs[index(d, ijk[0], ijk[1], ijk[2])];
        EXPECT_NEAR(got, expected, 0.5 * h + 1e-6) << "axis " << axis << " t " << t << " voxel " << c;
        if (c == k0 || c == k0 + t - 1) {  // the slab's surface voxels: half its physical thickness
          EXPECT_NEAR(got, t * h / 2, 0.5 * h + 1e-6) << "axis " << axis << " t " << t;
        }
      }
    }
}

TEST(FeatureSize, OneVoxelSheetHasHalfAVoxel) {
  const Dims d = {16, 15, 14};
  const Spacing s = {0.8, 1.1, 0.6};
  const Voxel_labels labels = make_labels(d, s, [](int, int j, int) { return j == 7 ? 3 : 1; });
  const std::vector<float> lfs = local_feature_size(labels);
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t i = 0; i < d[0]; ++i) EXPECT_NEAR(lfs[index(d, i, 7, k)], 0.55, 1e-6);
}

TEST(FeatureSize, ObliqueSheetStaysThin) {
  // A plane x + y + z = c, one voxel thick along its normal: lfs in the
  // sheet is at most one voxel.
  const Dims d = {20, 20, 20};
  const Voxel_labels labels = make_labels(d, {1, 1, 1}, [](int i, int j, int k) {
    const double e = (i + j + k - 28) / std::sqrt(3.0);
    return std::abs(e) <= 0.5 ? 1 : 0;
  });
  const std::vector<float> lfs = local_feature_size(labels);
  int sheet = 0;
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i)
        if (labels.voxel_material(i, j, k) == 1 && i > 0 && j > 0 && k > 0 && i + 1 < d[0] && j + 1 < d[1] &&
            k + 1 < d[2]) {  // (on the image border a neighbour is missing)
          ++sheet;
          EXPECT_LE(lfs[index(d, i, j, k)], 1.0 + 1e-6) << i << " " << j << " " << k;
        }
  EXPECT_GT(sheet, 100);
}

// Ball of radius r (voxel centres within r of its centre, which is put on a
// voxel centre, a voxel corner and in between): at its surface voxels the
// feature size is r. The medial axis (the centre) is found at voxel centres
// (up to sqrt(3)/2 voxel away) and the surface is a staircase of faces, hence
// a tolerance of 1.5 voxels. (Balls below 6 voxels digitise with one-voxel
// tips, where 0.5 is the right answer for the digital shape.)
TEST(FeatureSize, BallHasItsRadius) {
  for (const double r : {6.0, 9.0, 12.7})
    for (const double offset : {0.0, 0.5, 0.27}) {
      const int n = 2 * int(r) + 9;  // odd: the middle voxel's centre is at (n - 1) / 2
      const double c = (n - 1) / 2.0 + offset;
      const Dims d = {std::size_t(n), std::size_t(n), std::size_t(n)};
      const Voxel_labels labels = make_labels(d, {1, 1, 1}, [&](int i, int j, int k) {
        return (i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c) <= r * r ? 1 : 0;
      });
      const std::vector<float> lfs = local_feature_size(labels);
      int surface = 0;
      for (int k = 1; k + 1 < n; ++k)
        for (int j = 1; j + 1 < n; ++j)
          for (int i = 1; i + 1 < n; ++i) {
            if (labels.voxel_material(std::size_t(i), std::size_t(j), std::size_t(k)) != 1) continue;
            bool boundary = false;
            for (int a = 0; a < 3; ++a)
              for (int sgn = -1; sgn <= 1; sgn += 2) {
                int q[3] = {i, j, k};
                q[a] += sgn;
                boundary |=
                    labels.voxel_material(std::size_t(q[0]), std::size_t(q[1]), std::size_t(q[2])) == 0;
              }
            if (!boundary) continue;
            ++surface;
            EXPECT_NEAR(lfs[index(d, std::size_t(i), std::size_t(j), std::size_t(k))], r, 1.5)
                << "r " << r << " offset " << offset << " voxel " << i << " " << j << " " << k;
          }
      EXPECT_GT(surface, 100);
    }
}

TEST(FeatureSize, TwoInterfacesAtDistanceDAndManyLabels) {
  // Stripes of width w along x, each its own label (60 labels): the feature
  // size at every stripe's surface voxels is w/2, whatever the label count.
  const int w = 5, stripes = 60;
  const Dims d = {std::size_t(w * stripes), 6, 5};
  const Voxel_labels labels = make_labels(d, {1, 1, 1}, [&](int i, int, int) { return i / w; });
  const std::vector<float> lfs = local_feature_size(labels);
  for (int i = w; i < w * (stripes - 1); ++i) {
    const int e = std::min(i % w, w - 1 - i % w);  // voxels from the nearer wall
    EXPECT_NEAR(lfs[index(d, std::size_t(i), 3, 2)], (e + 0.5) + std::abs(i % w - (w - 1) / 2.0), 1e-5) << i;
  }
}

TEST(FeatureSize, IndicatorVolumesGiveTheArgmaxLabels) {
  using Scalar_image = CGAL::Lattice_cleaving_3::Scalar_image;
  const Dims d = {10, 9, 8};
  std::vector<Scalar_image> volumes(3);
  for (auto& v : volumes) {
    v.dims = d;
    v.spacing = {1, 1.2, 0.9};
    v.origin = {0, 0, 0};
    v.values.assign(d[0] * d[1] * d[2], 0.0f);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (auto& v : volumes)
    for (float& x : v.values) x = u(rng);
  const CGAL::Indicator_volumes_cleaving_domain_3<K> domain(volumes);
  const Voxel_labels labels = argmax_labels(domain);
  // The public entry point takes the indicator domain as it is.
  EXPECT_EQ(CGAL::Lattice_cleaving_3::local_feature_size(domain), local_feature_size(labels));
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) {
        int best = 0;
        for (int m = 1; m < 3; ++m)
          if (domain.value(m, i, j, k) > domain.value(best, i, j, k)) best = m;
        ASSERT_EQ(labels.voxel_material(i, j, k), best);
        ASSERT_EQ(domain.material_at(domain.voxel_center(i, j, k)), best);
      }
}

// ----------------------------------------------------------- Sizing_grid

struct Random_field {
  Dims d;
  Spacing s;
  std::vector<float> lfs;
};

Random_field random_field(std::mt19937& rng) {
  Random_field f;
  f.d = {std::size_t(2 + rng() % 9), std::size_t(2 + rng() % 8), std::size_t(1 + rng() % 7)};
  std::uniform_real_distribution<double> sp(0.4, 2.0);
  f.s = {sp(rng), sp(rng), sp(rng)};
  std::uniform_real_distribution<float> v(0.2f, 30.0f);
  f.lfs.resize(f.d[0] * f.d[1] * f.d[2]);
  for (float& x : f.lfs) x = rng() % 7 == 0 ? std::numeric_limits<float>::infinity() : v(rng);
  return f;
}

double distance(const Dims& d, const Spacing& s, std::size_t a, std::size_t b) {
  double r = 0;
  const std::size_t ca[3] = {a % d[0], (a / d[0]) % d[1], a / (d[0] * d[1])};
  const std::size_t cb[3] = {b % d[0], (b / d[0]) % d[1], b / (d[0] * d[1])};
  for (int x = 0; x < 3; ++x) {
    const double e = (double(ca[x]) - double(cb[x])) * s[std::size_t(x)];
    r += e * e;
  }
  return std::sqrt(r);
}

TEST(SizingGrid, ChamferRatioOfCubicVoxels) {
  // Facet of the hull of (1,0,0), (1,1,0)/sqrt2, (1,1,1)/sqrt3 nearest the origin.
  const double c = chamfer_ratio({1, 1, 1});
  EXPECT_GT(c, 1.0);
  EXPECT_LT(c, 1.2);
  // The chamfer norm of any integer displacement (by Dijkstra over the
  // 26 neighbours) is at most c times its length.
  for (const Spacing s : {Spacing{1, 1, 1}, Spacing{1, 1, 3}, Spacing{0.5, 1.7, 1.0}}) {
    const double ratio = chamfer_ratio(s);
    const int R = 6, n = 2 * R + 1;
    std::vector<double> dist(std::size_t(n * n * n), std::numeric_limits<double>::infinity());
    auto id = [&](int x, int y, int z) { return std::size_t((x + R) + n * ((y + R) + n * (z + R))); };
    dist[id(0, 0, 0)] = 0;
    for (int round = 0; round < 3 * n; ++round)  // Bellman-Ford, enough rounds for paths of length 3n
      for (int z = -R; z <= R; ++z)
        for (int y = -R; y <= R; ++y)
          for (int x = -R; x <= R; ++x)
            for (int dz = -1; dz <= 1; ++dz)
              for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                  const int X = x + dx, Y = y + dy, Z = z + dz;
                  if (std::abs(X) > R || std::abs(Y) > R || std::abs(Z) > R) continue;
                  const double len =
                      std::sqrt(dx * dx * s[0] * s[0] + dy * dy * s[1] * s[1] + dz * dz * s[2] * s[2]);
                  dist[id(X, Y, Z)] = std::min(dist[id(X, Y, Z)], dist[id(x, y, z)] + len);
                }
    for (int z = -R; z <= R; ++z)
      for (int y = -R; y <= R; ++y)
        for (int x = -R; x <= R; ++x) {
          if (!x && !y && !z) continue;
          const double e = std::sqrt(x * x * s[0] * s[0] + y * y * s[1] * s[1] + z * z * s[2] * s[2]);
          EXPECT_LE(dist[id(x, y, z)], ratio * e * (1 + 1e-12)) << x << " " << y << " " << z;
        }
  }
}

TEST(SizingGrid, GradingLimitHoldsExactlyAndIsTight) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const Random_field f = random_field(rng);
    Sizing_grid_options o;
    o.min_cell_size = 0.5 + 0.1 * (trial % 5);
    o.max_cell_size = trial % 3 ? 12.0 : std::numeric_limits<double>::infinity();
    o.feature_scale = 0.5 + 0.25 * (trial % 4);
    o.grading_rate = trial % 4 == 3 ? 0.0 : 0.05 + 0.3 * (trial % 4);
    if (trial % 5 == 0) o.sizing_field = [](double x, double, double) { return 1.0 + 0.3 * x; };
    const Sizing_grid grid(f.lfs, f.d, f.s, {0, 0, 0}, o);
    const std::size_t n = f.lfs.size();
    std::vector<double> size(n), target(n);
    double diagonal = 0;
    for (int a = 0; a < 3; ++a) diagonal += std::pow(double(f.d[std::size_t(a)]) * f.s[std::size_t(a)], 2);
    const double cap = std::max(o.min_cell_size, std::min(o.max_cell_size, std::sqrt(diagonal)));
    for (std::size_t v = 0; v < n; ++v) {
      const std::size_t i = v % f.d[0], j = (v / f.d[0]) % f.d[1], k = v / (f.d[0] * f.d[1]);
      size[v] = grid.voxel_size(i, j, k);
      double t = double(f.lfs[v]) / o.feature_scale;
      if (o.sizing_field) t = std::min(t, o.sizing_field(double(i) * f.s[0], 0, 0));
      target[v] = std::min(std::max(t, o.min_cell_size), cap);
    }
    const double q = grid.quantum();
    const double c = grid.chamfer_factor();
    for (std::size_t v = 0; v < n; ++v) {
      EXPECT_GE(size[v], o.min_cell_size);
      EXPECT_LE(size[v], std::max(target[v], o.min_cell_size + q));
      double upper = std::numeric_limits<double>::infinity(), lower = upper;
      for (std::size_t u = 0; u < n; ++u) {
        const double e = distance(f.d, f.s, u, v);
        // Exact, no tolerance: the property the octree relies on.
        ASSERT_LE(size[v], size[u] + o.grading_rate * e) << "trial " << trial;
        upper = std::min(upper, target[u] + o.grading_rate * e);
        lower = std::min(lower, target[u] + o.grading_rate / c * e);
      }
      // Tight: between the Euclidean envelopes of rate/c and rate (up to
      // the quantum per chamfer step).
      EXPECT_LE(size[v], upper + q);
      EXPECT_GE(size[v], std::max(o.min_cell_size, lower - q * double(f.d[0] + f.d[1] + f.d[2] + 1)));
    }
  }
}

TEST(SizingGrid, MinInBoxMatchesBruteForce) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    Random_field f = random_field(rng);
    f.d = {std::size_t(3 + rng() % 30), std::size_t(3 + rng() % 25), std::size_t(2 + rng() % 20)};
    f.lfs.resize(f.d[0] * f.d[1] * f.d[2]);
    std::uniform_real_distribution<float> v(0.2f, 30.0f);
    for (float& x : f.lfs) x = v(rng);
    const std::array<double, 3> origin = {-3.0, 1.5, 0.25};
    Sizing_grid_options o;
    o.min_cell_size = 0.3;
    o.grading_rate = trial % 2 ? 0.5 : std::numeric_limits<double>::infinity();
    const Sizing_grid grid(f.lfs, f.d, f.s, origin, o);
    std::uniform_real_distribution<double> unit(-0.2, 1.2);
    for (int query = 0; query < 300; ++query) {
      Vec3 lo, hi;
      for (int a = 0; a < 3; ++a) {
        const double extent = double(f.d[std::size_t(a)]) * f.s[std::size_t(a)];
        double x = origin[std::size_t(a)] + unit(rng) * extent,
               y = x + (query % 3 ? unit(rng) * extent * 0.3 : 0.0);
        lo[std::size_t(a)] = std::min(x, y);
        hi[std::size_t(a)] = std::max(x, y);
      }
      double expected = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < f.d[2]; ++k)
        for (std::size_t j = 0; j < f.d[1]; ++j)
          for (std::size_t i = 0; i < f.d[0]; ++i) {
            const std::size_t c[3] = {i, j, k};
            bool meets = true;
            for (int a = 0; a < 3; ++a) {
              // Closed extent of the voxel, the border voxels extended to infinity.
              double vlo = origin[std::size_t(a)] + (double(c[a]) - 0.5) * f.s[std::size_t(a)];
              double vhi = vlo + f.s[std::size_t(a)];
              if (c[a] == 0) vlo = -std::numeric_limits<double>::infinity();
              if (c[a] + 1 == f.d[std::size_t(a)]) vhi = std::numeric_limits<double>::infinity();
              meets &= vlo <= hi[std::size_t(a)] && lo[std::size_t(a)] <= vhi;
            }
            if (meets) expected = std::min(expected, grid.voxel_size(i, j, k));
          }
      ASSERT_EQ(grid.min_in_box(lo, hi), expected) << "trial " << trial << " query " << query;
      // The octree's question, answered without the minimum: the same
      // comparison bit for bit, also at the sizes where it turns.
      constexpr double tolerance = 1 + 1e-12;
      const double turn = expected * tolerance;
      for (double size : {0.5 * expected, expected, std::nextafter(turn, 0.0), turn,
                          std::nextafter(turn, 1e300), 1.7 * expected, 100 * expected})
        ASSERT_EQ(grid.exceeds_min_in_box(lo, hi, size, tolerance), size > expected * tolerance)
            << "trial " << trial << " query " << query << " size " << size;
      const Vec3 mid = 0.5 * (lo + hi);
      EXPECT_GE(grid.at(mid[0], mid[1], mid[2]), expected);
    }
  }
}

// The budget search builds each prediction's grid in the storage of the
// last one (make_cleaved_mesh_3.h): the values and the pyramid must be
// those of a fresh grid, whether the recycled grid was larger or smaller.
TEST(SizingGrid, RecycledStorageGivesTheSameGrid) {
  std::mt19937 rng(13);
  Sizing_grid previous;
  for (int trial = 0; trial < 12; ++trial) {
    Random_field f = random_field(rng);
    if (trial % 3 == 0) {  // larger grids, with more pyramid levels, in between
      f.d = {std::size_t(20 + rng() % 20), std::size_t(10 + rng() % 20), std::size_t(5 + rng() % 10)};
      f.lfs.assign(f.d[0] * f.d[1] * f.d[2], 0.0f);
      std::uniform_real_distribution<float> v(0.2f, 30.0f);
      for (float& x : f.lfs) x = v(rng);
    }
    Sizing_grid_options o;
    o.min_cell_size = 0.4 + 0.1 * (trial % 4);
    o.grading_rate = trial % 2 ? 0.3 : std::numeric_limits<double>::infinity();
    const Sizing_grid fresh(f.lfs, f.d, f.s, {0, 0, 0}, o);
    Sizing_grid recycled(f.lfs, f.d, f.s, {0, 0, 0}, o, std::move(previous));
    ASSERT_EQ(recycled.memory_bytes(), fresh.memory_bytes()) << "trial " << trial;
    for (std::size_t k = 0; k < f.d[2]; ++k)
      for (std::size_t j = 0; j < f.d[1]; ++j)
        for (std::size_t i = 0; i < f.d[0]; ++i)
          ASSERT_EQ(recycled.voxel_size(i, j, k), fresh.voxel_size(i, j, k)) << "trial " << trial;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int query = 0; query < 100; ++query) {
      Vec3 lo, hi;
      for (std::size_t a = 0; a < 3; ++a) {
        const double extent = double(f.d[a]) * f.s[a], x = unit(rng) * extent, y = unit(rng) * extent;
        lo[a] = std::min(x, y);
        hi[a] = std::max(x, y);
      }
      ASSERT_EQ(recycled.min_in_box(lo, hi), fresh.min_in_box(lo, hi)) << "trial " << trial;
    }
    previous = std::move(recycled);
  }
}

TEST(SizingGrid, RejectsBadParameters) {
  const std::vector<float> lfs(8, 1.0f);
  Sizing_grid_options o;
  EXPECT_THROW(Sizing_grid(lfs, {2, 2, 2}, {1, 1, 1}, {0, 0, 0}, o), std::invalid_argument);  // no min size
  o.min_cell_size = 1;
  o.max_cell_size = 0.5;
  EXPECT_THROW(Sizing_grid(lfs, {2, 2, 2}, {1, 1, 1}, {0, 0, 0}, o), std::invalid_argument);
  o.max_cell_size = 4;
  EXPECT_THROW(Sizing_grid(lfs, {2, 2, 3}, {1, 1, 1}, {0, 0, 0}, o), std::invalid_argument);  // wrong count
  o.sizing_field = [](double, double, double) { return std::nan(""); };
  EXPECT_THROW(Sizing_grid(lfs, {2, 2, 2}, {1, 1, 1}, {0, 0, 0}, o), std::invalid_argument);
}

// --------------------------------------------------------- Label_pyramid

TEST(LabelPyramid, MatchesBruteForce) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 12; ++trial) {
    const Dims d = {std::size_t(1 + rng() % 40), std::size_t(1 + rng() % 33), std::size_t(1 + rng() % 27)};
    // Blocky labels (so that uniform boxes of all sizes exist) with specks.
    const int block = 1 + int(rng() % 12);
    const Voxel_labels labels = make_labels(d, {1, 1, 1}, [&](int i, int j, int k) {
      if (rng() % 500 == 0) return 7;
      return ((i / block + 2 * (j / block) + 3 * (k / (block + 1))) % 3 == 0) ? 1 : 2;
    });
    const Label_pyramid<Voxel_labels> pyramid(labels);
    std::uniform_int_distribution<int> coord(-5, 45);
    for (int query = 0; query < 400; ++query) {
      std::array<std::int64_t, 3> lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[std::size_t(a)] = coord(rng) % (int(d[std::size_t(a)]) + 4);
        hi[std::size_t(a)] = lo[std::size_t(a)] + std::int64_t(rng() % (query % 4 == 0 ? 30 : 6));
      }
      const std::int64_t margin = std::int64_t(rng() % 3);
      int first = -1;
      bool uniform = true;
      for (std::int64_t k = std::max<std::int64_t>(0, lo[2] - margin);
           k <= std::min<std::int64_t>(std::int64_t(d[2]) - 1, hi[2] + margin); ++k)
        for (std::int64_t j = std::max<std::int64_t>(0, lo[1] - margin);
             j <= std::min<std::int64_t>(std::int64_t(d[1]) - 1, hi[1] + margin); ++j)
          for (std::int64_t i = std::max<std::int64_t>(0, lo[0] - margin);
               i <= std::min<std::int64_t>(std::int64_t(d[0]) - 1, hi[0] + margin); ++i) {
            const int m = labels.voxel_material(std::size_t(i), std::size_t(j), std::size_t(k));
            if (first < 0) first = m;
            uniform &= m == first;
          }
      // A box entirely outside the image means its clamped border voxels.
      if (first < 0) continue;
      ASSERT_EQ(pyramid.is_uniform(lo, hi, margin), uniform) << "trial " << trial << " query " << query;
      if (uniform) {
        EXPECT_EQ(int(pyramid.uniform_label(lo, hi, margin)), first);
      }
    }
    EXPECT_LE(pyramid.memory_bytes(), d[0] * d[1] * d[2] / 8 + 64);
  }
}

TEST(LabelPyramid, WorksOnTheImageDomain) {
  const Dims d = {9, 8, 7};
  std::vector<std::uint8_t> raw(d[0] * d[1] * d[2], 5);
  raw[index(d, 6, 2, 3)] = 9;
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(raw, d, {1, 1, 1}, {0, 0, 0});
  const Label_pyramid<CGAL::Labeled_image_cleaving_domain_3<K>> pyramid(domain);
  EXPECT_TRUE(pyramid.is_uniform({0, 0, 0}, {3, 7, 6}));
  EXPECT_FALSE(pyramid.is_uniform({0, 0, 0}, {3, 7, 6}, 3));
  EXPECT_TRUE(pyramid.is_uniform({0, 0, 0}, {4, 7, 6}, 0));
  EXPECT_FALSE(pyramid.is_uniform({6, 2, 3}, {6, 2, 3}, 1));
  EXPECT_EQ(pyramid.uniform_label({6, 2, 3}, {6, 2, 3}), 1u);  // material index of label 9
}

TEST(SizingField, DataSizingGridOfTheImageDomain) {
  // A plate 3 voxels thick (label 7) in label 1: in the plate the cell size
  // is its half thickness (1.5 mm) over feature_scale, graded away from it.
  const Dims d = {20, 20, 20};
  std::vector<std::uint8_t> raw(d[0] * d[1] * d[2], 1);
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 8; i <= 10; ++i) raw[index(d, i, j, k)] = 7;
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(raw, d, {1, 1, 1}, {0, 0, 0});
  CGAL::Lattice_cleaving_3::Sizing_grid_options o;
  o.min_cell_size = 0.25;
  o.feature_scale = 2;
  o.grading_rate = 0.5;
  const CGAL::Lattice_cleaving_3::Sizing_grid grid = CGAL::Lattice_cleaving_3::data_sizing_grid(domain, o);
  for (double x : {8.0, 9.0, 10.0}) EXPECT_DOUBLE_EQ(grid.at(x, 5, 5), 0.75);
  EXPECT_DOUBLE_EQ(grid.min_in_box({0, 0, 0}, {19, 19, 19}), 0.75);
  EXPECT_GT(grid.at(0, 5, 5), 0.75);
  EXPECT_LE(grid.at(0, 5, 5), 0.75 + 0.5 * 8 + grid.quantum());
}

// The real volumes of test/data (Cleaver's mickey, 5 labels; the TotalSegmentator abdomen, 42 labels at
// 3 mm): the feature size is at least half a voxel and finite at every interface voxel; the graded
// grid is exactly Lipschitz between all 26-neighbours; min_in_box and the label pyramid agree with
// brute force on random boxes.
TEST(SizingField, RealVolumes) {
  using Domain = CGAL::Labeled_image_cleaving_domain_3<K>;
  for (const char* name : {"cleaver_mickey.nrrd", "totalseg_abdomen_small.nrrd"}) {
    const Domain domain(
        CGAL::Lattice_cleaving_3::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/" + name));
    const Dims d = domain.dims();
    const Spacing s = domain.spacing();
    const double h = std::min(s[0], std::min(s[1], s[2]));
    const std::vector<float> lfs = CGAL::Lattice_cleaving_3::local_feature_size(domain);
    std::size_t interface_voxels = 0;
    for (std::size_t k = 0; k < d[2]; ++k)
      for (std::size_t j = 0; j < d[1]; ++j)
        for (std::size_t i = 0; i < d[0]; ++i) {
          const float f = lfs[index(d, i, j, k)];
          ASSERT_GE(f, 0.5 * h - 1e-6) << name;
          const bool interface =
              (i + 1 < d[0] && domain.voxel_material(i + 1, j, k) != domain.voxel_material(i, j, k)) ||
              (j + 1 < d[1] && domain.voxel_material(i, j + 1, k) != domain.voxel_material(i, j, k)) ||
              (k + 1 < d[2] && domain.voxel_material(i, j, k + 1) != domain.voxel_material(i, j, k));
          if (interface) {
            ++interface_voxels;
            ASSERT_TRUE(std::isfinite(f)) << name << " " << i << " " << j << " " << k;
          }
        }
    EXPECT_GT(interface_voxels, 1000u) << name;

    CGAL::Lattice_cleaving_3::Sizing_grid_options o;
    o.min_cell_size = h;
    o.max_cell_size = 16 * h;
    o.grading_rate = 0.3;
    const CGAL::Lattice_cleaving_3::Sizing_grid grid(lfs, d, s, domain.origin(), o);
    for (std::size_t k = 0; k < d[2]; ++k)
      for (std::size_t j = 0; j < d[1]; ++j)
        for (std::size_t i = 0; i < d[0]; ++i)
          for (int n = 0; n < 27; ++n) {
            const std::size_t x = i + std::size_t(n % 3) - 1, y = j + std::size_t((n / 3) % 3) - 1,
                              z = k + std::size_t(n / 9) - 1;
            if (x >= d[0] || y >= d[1] || z >= d[2]) continue;  // (wraps below 0)
            const double e = std::sqrt(std::pow((double(x) - double(i)) * s[0], 2) +
                                       std::pow((double(y) - double(j)) * s[1], 2) +
                                       std::pow((double(z) - double(k)) * s[2], 2));
            ASSERT_LE(grid.voxel_size(i, j, k), grid.voxel_size(x, y, z) + o.grading_rate * e) << name;
          }
    std::mt19937 rng(17);
    const Label_pyramid<Domain> pyramid(domain);
    for (int q = 0; q < 200; ++q) {
      std::array<std::int64_t, 3> lo, hi;
      Vec3 plo, phi;
      for (int a = 0; a < 3; ++a) {
        lo[std::size_t(a)] = std::int64_t(rng() % d[std::size_t(a)]);
        hi[std::size_t(a)] = std::min<std::int64_t>(std::int64_t(d[std::size_t(a)]) - 1,
                                                    lo[std::size_t(a)] + std::int64_t(rng() % 12));
        plo[std::size_t(a)] =
            domain.origin()[std::size_t(a)] + double(lo[std::size_t(a)]) * s[std::size_t(a)];
        phi[std::size_t(a)] =
            domain.origin()[std::size_t(a)] + double(hi[std::size_t(a)]) * s[std::size_t(a)];
      }
      double expected = std::numeric_limits<double>::infinity();
      bool uniform = true;
      const int first = domain.voxel_material(std::size_t(lo[0]), std::size_t(lo[1]), std::size_t(lo[2]));
      for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
        for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
          for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
            expected = std::min(expected, grid.voxel_size(std::size_t(i), std::size_t(j), std::size_t(k)));
            uniform &= domain.voxel_material(std::size_t(i), std::size_t(j), std::size_t(k)) == first;
          }
      // Box corners at voxel centres: exactly the voxels of the index box meet it... and their
      // neighbours touch it (closed extents), so shrink it by a quarter voxel.
      for (int a = 0; a < 3; ++a) {
        plo[std::size_t(a)] += 0.25 * s[std::size_t(a)];
        phi[std::size_t(a)] -= 0.25 * s[std::size_t(a)];
        if (phi[std::size_t(a)] < plo[std::size_t(a)]) phi[std::size_t(a)] = plo[std::size_t(a)];
      }
      ASSERT_EQ(grid.min_in_box(plo, phi), expected) << name << " query " << q;
      ASSERT_EQ(pyramid.is_uniform(lo, hi), uniform) << name << " query " << q;
    }
  }
}

}  // namespace
