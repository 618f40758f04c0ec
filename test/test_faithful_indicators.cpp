// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Faithful label-image indicators (issue 10): meshes of generated phantoms
// with known answers (test/label_phantoms.h) at cell = voxel and at 2x.
// Volumes against voxel counts, topology of one-voxel sheets (interface
// Euler characteristic, background components), placement of interface
// vertices against the voxel-face surface, and the support radius that the
// adaptive octree relies on.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/mesh_faces.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <gtest/gtest.h>

#include "label_phantoms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Cleaved_mesh_3<K>;
using Domain = CGAL::Labeled_image_cleaving_domain_3<K>;
using Indicators = CGAL::Lattice_cleaving_3::Label_indicators;
using CGAL::Lattice_cleaving_3::Label_image;
namespace kw = CGAL::parameters;

Mesh mesh_of(const Domain& domain, double cell, bool graded = true) {
  const CGAL::Cleaving_criteria_3<K> criteria(kw::cell_size = cell, kw::grading = graded);
  return CGAL::make_cleaved_mesh_3(domain, criteria, kw::threads = 1);
}

double tet_volume(const Mesh& m, std::size_t t) {
  const auto& v = m.tetrahedra[t];
  return CGAL::to_double(CGAL::volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]));
}

std::map<int, double> volumes(const Mesh& m) {
  std::map<int, double> v;
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) v[m.materials[t]] += tet_volume(m, t);
  return v;
}

std::size_t voxels_of(const Label_image& im, int label) {
  return std::size_t(std::count(im.labels.begin(), im.labels.end(), label));
}

double relative_volume_error(const Mesh& m, const Label_image& im, int label) {
  const double v = volumes(m)[label];
  const double ref = double(voxels_of(im, label));
  return (v - ref) / ref;
}

// Euler characteristic V - E + F of the interface triangles between a and b.
int interface_euler_characteristic(const Mesh& m, int a, int b) {
  std::set<std::uint32_t> vertices;
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  int faces = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& mm = m.triangle_materials[i];
    if (!((mm[0] == a && mm[1] == b) || (mm[0] == b && mm[1] == a))) continue;
    ++faces;
    const auto& t = m.triangles[i];
    for (int k = 0; k < 3; ++k) {
      vertices.insert(t[std::size_t(k)]);
      const std::uint32_t p = t[std::size_t(k)], q = t[std::size_t((k + 1) % 3)];
      edges.insert({std::min(p, q), std::max(p, q)});
    }
  }
  return int(vertices.size()) - int(edges.size()) + faces;
}

// Connected components of the tetrahedra of one material, joined across shared faces.
int material_components(const Mesh& m, int material) {
  std::vector<std::uint32_t> parent(m.tetrahedra.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  CGAL::Lattice_cleaving_3::internal::for_each_face_group(
      m.points.size(), m.tetrahedra, std::vector<std::array<std::uint32_t, 3>>(),
      [&](std::size_t) { return false; }, [&](std::size_t) { return false; },
      [&](const CGAL::Lattice_cleaving_3::internal::Face_entry* e, std::size_t n) {
        for (std::size_t i = 1; i < n; ++i)
          if (m.materials[e[0].index] == material && m.materials[e[i].index] == material)
            parent[find(e[i].index)] = find(e[0].index);
      });
  std::set<std::uint32_t> roots;
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t)
    if (m.materials[t] == material) roots.insert(find(std::uint32_t(t)));
  return int(roots.size());
}

// Distance from p to the nearest voxel face between a voxel of label a and
// one of label b (spacing 1, origin 0); searched within 3 voxels of p.
double distance_to_voxel_faces(const Label_image& im, const Point& p, int a, int b) {
  const double x[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  const long n[3] = {long(im.dims[0]), long(im.dims[1]), long(im.dims[2])};
  auto label = [&](long i, long j, long k) {
    i = std::clamp(i, 0L, n[0] - 1), j = std::clamp(j, 0L, n[1] - 1), k = std::clamp(k, 0L, n[2] - 1);
    return im.labels[std::size_t(i + n[0] * (j + n[1] * k))];
  };
  double best = 1e9;
  const long c[3] = {long(std::lround(x[0])), long(std::lround(x[1])), long(std::lround(x[2]))};
  for (long k = c[2] - 3; k <= c[2] + 3; ++k)
    for (long j = c[1] - 3; j <= c[1] + 3; ++j)
      for (long i = c[0] - 3; i <= c[0] + 3; ++i)
        for (int axis = 0; axis < 3; ++axis) {
          const long v[3] = {i, j, k};
          long w[3] = {i, j, k};
          ++w[axis];
          const int la = label(v[0], v[1], v[2]), lb = label(w[0], w[1], w[2]);
          if (!((la == a && lb == b) || (la == b && lb == a))) continue;
          // The unit square between voxels v and w.
          double d2 = 0;
          for (int q = 0; q < 3; ++q) {
            double g;
            if (q == axis) g = x[q] - (double(v[q]) + 0.5);
            else g = std::max(0.0, std::abs(x[q] - double(v[q])) - 0.5);
            d2 += g * g;
          }
          best = std::min(best, std::sqrt(d2));
        }
  return best;
}

// Largest distance of an a|b interface vertex to the a|b voxel faces.
double worst_placement(const Mesh& m, const Label_image& im, int a, int b) {
  double worst = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& mm = m.triangle_materials[i];
    if (!((mm[0] == a && mm[1] == b) || (mm[0] == b && mm[1] == a))) continue;
    for (std::uint32_t v : m.triangles[i]) worst = std::max(worst, distance_to_voxel_faces(im, m.points[v], a, b));
  }
  return worst;
}

struct Expectation {
  const char* phantom;
  double cell;            // in voxels
  double max_loss;        // tolerated relative volume error of label 1 (both signs)
};

}  // namespace

// Volumes against voxel counts. Tolerances (faithful, sharpness 16, default
// graded criteria): at cell = voxel the only losses are the rounding of
// convex edges and corners, which the lattice's linear interfaces cut off:
// sheets 1%, tube and cube 2.5%, speck 12% (measured 0.0, 0.9, 1.1, 7.2%).
// At 2x the cells are larger than a one-voxel feature: the 2-voxel tube
// keeps its volume within 5% (1.7%), the 3-voxel cube within 35% (27%);
// sheets, speck are below the resolution (doc/label_images.md).
TEST(FaithfulIndicators, VolumesMatchVoxelCounts) {
  const Expectation cases[] = {{"axis_sheet", 1, 0.01}, {"oblique_sheet", 1, 0.01}, {"tube", 1, 0.025},
                               {"cube3", 1, 0.025},     {"speck", 1, 0.12},         {"edge_contact", 1, 0.01},
                               {"tube", 2, 0.05},       {"cube3", 2, 0.35},         {"edge_contact", 2, 0.01}};
  for (const auto& c : cases) {
    const Label_image im = lc3_phantoms::phantom(c.phantom);
    const Domain d(im);
    for (bool graded : {true, false}) {
      const Mesh m = mesh_of(d, c.cell, graded);
      for (int label : {1, 2}) {
        if (voxels_of(im, label) == 0) continue;
        const double e = relative_volume_error(m, im, label);
        std::printf("%-14s cell %.0f %-7s label %d: volume error %+.2f%%\n", c.phantom, c.cell,
                    graded ? "graded" : "uniform", label, 100 * e);
        EXPECT_LE(std::abs(e), c.max_loss) << c.phantom << " cell " << c.cell << " label " << label;
      }
    }
  }
}

// The old default (quadratic B-spline) loses what the faithful indicators
// keep: the same phantoms with the smoothing of before issue 10.
TEST(FaithfulIndicators, BsplineSmoothingShrinksThinStructures) {
  const Label_image tube = lc3_phantoms::phantom("tube");
  const Domain smooth(tube, kw::indicators = Indicators::bspline2);
  EXPECT_LT(relative_volume_error(mesh_of(smooth, 1), tube, 1), -0.10);
  const Label_image speck = lc3_phantoms::phantom("speck");
  const Domain smooth_speck(speck, kw::indicators = Indicators::bspline2);
  EXPECT_EQ(volumes(mesh_of(smooth_speck, 1)).count(1), 0u);
  const Domain faithful_speck(speck);
  EXPECT_GT(volumes(mesh_of(faithful_speck, 1))[1], 0.88);
}

// A one-voxel sheet spanning the box splits the background in two: its
// interface with label 0 is two disks (Euler characteristic 2) and the
// background tetrahedra form two face-connected components. A perforation
// would join them (one component, Euler characteristic <= 0).
TEST(FaithfulIndicators, SheetsAreNotPerforated) {
  for (const char* name : {"axis_sheet", "oblique_sheet"}) {
    const Label_image im = lc3_phantoms::phantom(name);
    const Domain d(im);
    for (bool graded : {true, false}) {
      const Mesh m = mesh_of(d, 1, graded);
      EXPECT_EQ(interface_euler_characteristic(m, 0, 1), 2) << name << (graded ? " graded" : " uniform");
      EXPECT_EQ(material_components(m, 0), 2) << name << (graded ? " graded" : " uniform");
      EXPECT_EQ(material_components(m, 1), 1) << name << (graded ? " graded" : " uniform");
    }
  }
}

// Interface vertices lie on the voxel-face surface, up to the rounding of
// edges and corners: the argmax boundary is within 0.51/sharpness voxel
// of the faces (a corner's diagonal, 0.032 at sharpness 16) and every cut
// is a root on it. Checked at cell = voxel and at 2x, for every phantom
// and label pair.
TEST(FaithfulIndicators, InterfaceVerticesLieOnVoxelFaces) {
  for (const auto& name : lc3_phantoms::phantom_names()) {
    const Label_image im = lc3_phantoms::phantom(name);
    const Domain d(im);
    const double bound = 0.51 / d.indicator_sharpness() + 1e-6;
    for (double cell : {1.0, 2.0}) {
      const Mesh m = mesh_of(d, cell);
      for (const auto& ab : {std::pair<int, int>{0, 1}, std::pair<int, int>{0, 2}}) {
        if (voxels_of(im, ab.second) == 0) continue;
        const double w = worst_placement(m, im, ab.first, ab.second);
        std::printf("%-14s cell %.0f interface %d|%d: worst distance to voxel faces %.4f voxel\n", name.c_str(), cell,
                    ab.first, ab.second, w);
        EXPECT_LE(w, bound) << name << " cell " << cell;
      }
    }
  }
}

// Labels 1 and 2 touch only along a line: the mesh has no 1|2 interface of
// positive area and both keep their voxel volume.
TEST(FaithfulIndicators, EdgeContactMakesNoSharedFace) {
  const Label_image im = lc3_phantoms::phantom("edge_contact");
  const Domain d(im);
  for (double cell : {1.0, 2.0}) {
    const Mesh m = mesh_of(d, cell);
    double area = 0;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      const auto& mm = m.triangle_materials[i];
      if (std::min(mm[0], mm[1]) != 1 || std::max(mm[0], mm[1]) != 2) continue;
      const auto& t = m.triangles[i];
      area += std::sqrt(CGAL::to_double(CGAL::squared_area(m.points[t[0]], m.points[t[1]], m.points[t[2]])));
    }
    EXPECT_LT(area, 1e-3) << "cell " << cell;
  }
}

// indicator_support_voxels(): changing every voxel farther than this
// Chebyshev distance from the voxel containing the point changes neither
// material_at() nor any indicator value there.
TEST(FaithfulIndicators, SupportRadius) {
  const std::size_t n = 12;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> lab(0, 3);
  Label_image im = lc3_phantoms::blank(n);
  for (auto& l : im.labels) l = lab(rng);
  const Indicators all[] = {Indicators::faithful, Indicators::bspline1, Indicators::bspline2, Indicators::bspline3};
  std::uniform_real_distribution<double> frac(-0.5, 0.5);
  for (Indicators ind : all) {
    const Domain d(im, kw::indicators = ind);
    const int r = d.indicator_support_voxels();
    for (int trial = 0; trial < 200; ++trial) {
      const long c[3] = {4 + long(rng() % 4), 4 + long(rng() % 4), 4 + long(rng() % 4)};
      Label_image far = im;  // label 9 (a new, largest material) beyond the support
      for (long k = 0; k < long(n); ++k)
        for (long j = 0; j < long(n); ++j)
          for (long i = 0; i < long(n); ++i)
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) > r)
              far.labels[std::size_t(i + long(n) * (j + long(n) * k))] = 9;
      const Domain e(far, kw::indicators = ind);
      const Point p(double(c[0]) + frac(rng), double(c[1]) + frac(rng), double(c[2]) + frac(rng));
      ASSERT_EQ(d.material_at(p), e.material_at(p)) << CGAL::Lattice_cleaving_3::to_string(ind);
      for (int m = 0; m < d.number_of_materials(); ++m) ASSERT_EQ(d.indicator(m, p), e.indicator(m, p));
      ASSERT_EQ(e.indicator(e.material_of_label(9), p), 0.0);
    }
  }
}

// Named parameters and names.
TEST(FaithfulIndicators, Parameters) {
  const Label_image im = lc3_phantoms::phantom("speck", 8);
  const Domain d(im);
  EXPECT_EQ(d.indicator_kind(), Indicators::faithful);
  EXPECT_EQ(d.indicator_sharpness(), Domain::default_sharpness);
  EXPECT_EQ(d.indicator_support_voxels(), 1);
  const Domain s(im, kw::indicator_sharpness = 4, kw::indicators = Indicators::faithful);
  EXPECT_EQ(s.indicator_sharpness(), 4.0);
  const Domain b(im, kw::indicators = Indicators::bspline3);
  EXPECT_EQ(b.smoothing_degree(), 3);
  EXPECT_EQ(b.indicator_support_voxels(), 2);
  for (Indicators i : {Indicators::faithful, Indicators::bspline1, Indicators::bspline2, Indicators::bspline3})
    EXPECT_EQ(CGAL::Lattice_cleaving_3::label_indicators_from_string(CGAL::Lattice_cleaving_3::to_string(i)), i);
  try {
    CGAL::Lattice_cleaving_3::label_indicators_from_string("gauss");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gauss"), std::string::npos);
  }
  // The sharpened tent interpolates between the tent (k = 1) and the voxel cubes.
  const Point near_face(4.4, 4.0, 4.0);  // 0.1 voxel inside the speck's face
  const Domain tent(im, kw::indicators = Indicators::bspline1);
  const Domain k1(im, kw::indicator_sharpness = 1);
  EXPECT_NEAR(k1.indicator(1, near_face), tent.indicator(1, near_face), 1e-4);
  EXPECT_EQ(d.indicator(1, near_face), 1.0);  // beyond 1/(2k) of the face: the voxel's own label only
}
