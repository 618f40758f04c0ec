// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Tests of label_accuracy() (octant-sampled Dice, volumes, lost labels) on
// box meshes split by a plane, where every count can be worked out by hand,
// and on a real mesh of ours.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/label_accuracy.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;

// A 4x4x4 image of unit voxels at the origin covers [-0.5, 3.5]^3; voxel
// column i (along x) gets label `low` for i < split, else `high`.
std::vector<std::int32_t> column_image(int split, int low, int high) {
  std::vector<std::int32_t> labels(64);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) labels[std::size_t(i + 4 * (j + 4 * k))] = i < split ? low : high;
  return labels;
}

const std::array<std::size_t, 3> dims4{{4, 4, 4}};
const std::array<double, 3> unit{{1, 1, 1}};
const std::array<double, 3> zero{{0, 0, 0}};
const CGAL::Bbox_3 box4(-0.5, -0.5, -0.5, 3.5, 3.5, 3.5);

// Kuhn mesh of box4 with n^3 cubes; tetrahedra whose centroid has x < plane get `low`.
Mesh split_box(int n, double plane, int low, int high) {
  Mesh m = LC::make_kuhn_box_mesh<K>(n, box4, low, high);
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    double cx = 0;
    for (auto v : m.tetrahedra[t]) cx += m.points[v].x() / 4;
    m.materials[t] = cx < plane ? low : high;
  }
  return m;
}

TEST(LabelAccuracy, MeshMatchingTheVoxelsGivesDiceOneAndExactVolumes) {
  const Mesh m = split_box(8, 1.5, 1, 2);
  const auto r = LC::label_accuracy(m, column_image(2, 1, 2), dims4, unit, zero);
  EXPECT_EQ(r.samples, 512u);
  EXPECT_EQ(r.outside_samples, 0u);
  EXPECT_EQ(r.extra_claims, 0u);
  ASSERT_NE(r.find(1), nullptr);
  ASSERT_NE(r.find(2), nullptr);
  for (int l : {1, 2}) {
    const auto& e = *r.find(l);
    EXPECT_EQ(e.voxels, 32u);
    EXPECT_EQ(e.common_samples, 256u);
    EXPECT_DOUBLE_EQ(e.dice(), 1.0);
    EXPECT_NEAR(e.mesh_volume, 32.0, 1e-12);
    EXPECT_NEAR(e.volume_error(), 0.0, 1e-12);
    EXPECT_EQ(e.tetrahedra, 6u * 256u);
  }
  // Label 0 is in the table (the outside) but has no voxel: not lost, not summarised.
  ASSERT_NE(r.find(0), nullptr);
  EXPECT_FALSE(r.find(0)->lost());
  EXPECT_TRUE(r.lost_labels().empty());
  EXPECT_DOUBLE_EQ(r.min_dice(1), 1.0);
  EXPECT_DOUBLE_EQ(r.mean_dice(1), 1.0);
}

TEST(LabelAccuracy, ShiftedInterfaceGivesTheHandComputedDice) {
  // Mesh interface at x = 1.5, voxel interface at x = 0.5: the mesh's label
  // 1 holds voxel columns 0 and 1, the image's only column 0.
  const Mesh m = split_box(8, 1.5, 1, 2);
  const auto r = LC::label_accuracy(m, column_image(1, 1, 2), dims4, unit, zero);
  const auto& a = *r.find(1);
  const auto& b = *r.find(2);
  EXPECT_EQ(a.image_samples, 128u);
  EXPECT_EQ(a.mesh_samples, 256u);
  EXPECT_EQ(a.common_samples, 128u);
  EXPECT_DOUBLE_EQ(a.dice(), 2.0 / 3.0);      // 2 x 128 / (128 + 256)
  EXPECT_DOUBLE_EQ(b.dice(), 0.8);            // 2 x 256 / (384 + 256)
  EXPECT_NEAR(a.volume_error(), 1.0, 1e-12);  // 32 against 16
  EXPECT_NEAR(b.volume_error(), -1.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.min_dice(1), 2.0 / 3.0);
  EXPECT_EQ(r.worst_dice(1)->label, 1);
  EXPECT_DOUBLE_EQ(r.mean_dice(1), (2.0 / 3.0 + 0.8) / 2);
  EXPECT_EQ(r.worst_volume_error(1)->label, 1);
  // Labels below the size threshold are left out of the summaries.
  EXPECT_EQ(r.worst_dice(1000), nullptr);
  EXPECT_DOUBLE_EQ(r.min_dice(1000), 1.0);
}

TEST(LabelAccuracy, SamplesOnFacesEdgesAndVerticesAreClaimedExactlyOnce) {
  // With 16^3 cubes of 0.25 every sample (x = -0.25 + 0.5 m) is a mesh
  // vertex, on faces, edges and the Kuhn diagonals of many tetrahedra, and
  // the interface plane x = 1.25 passes through a column of samples. The
  // perturbation (+x first) sends those to the high side: the low side
  // keeps the samples at x = -0.25, 0.25, 0.75, i.e. 3 of 8 per row.
  const Mesh m = split_box(16, 1.25, 1, 2);
  const auto r = LC::label_accuracy(m, column_image(2, 1, 2), dims4, unit, zero);
  EXPECT_EQ(r.outside_samples, 0u);
  EXPECT_EQ(r.extra_claims, 0u);
  const auto& a = *r.find(1);
  const auto& b = *r.find(2);
  EXPECT_EQ(a.mesh_samples, 192u);
  EXPECT_EQ(b.mesh_samples, 320u);
  EXPECT_EQ(a.common_samples, 192u);
  EXPECT_DOUBLE_EQ(a.dice(), 2.0 * 192 / (256 + 192));
  EXPECT_DOUBLE_EQ(b.dice(), 2.0 * 256 / (256 + 320));
  EXPECT_NEAR(a.mesh_volume, 1.75 * 16, 1e-9);
}

TEST(LabelAccuracy, UnmeshedBackgroundCountsAsLabelZero) {
  // Only the label-1 half is meshed (as Mesh_3 leaves label 0 unmeshed).
  Mesh m = LC::make_kuhn_box_mesh<K>(4, CGAL::Bbox_3(-0.5, -0.5, -0.5, 1.5, 3.5, 3.5), 1, 1);
  const auto r = LC::label_accuracy(m, column_image(2, 1, 0), dims4, unit, zero);
  EXPECT_EQ(r.outside_samples, 256u);
  EXPECT_DOUBLE_EQ(r.find(0)->dice(), 1.0);
  EXPECT_DOUBLE_EQ(r.find(1)->dice(), 1.0);
  EXPECT_EQ(r.find(0)->tetrahedra, 0u);
  EXPECT_FALSE(r.find(0)->lost());
  EXPECT_NEAR(r.find(0)->mesh_volume, 32.0, 1e-12);  // 256 uncovered samples of 1/8
  EXPECT_TRUE(r.lost_labels().empty());
}

TEST(LabelAccuracy, LabelWithoutTetrahedronIsLost) {
  const Mesh m = split_box(8, 1.5, 1, 2);
  auto labels = column_image(2, 1, 2);
  labels[21] = 7;  // voxel (1,1,1): a one-voxel speck the mesh does not have
  const auto r = LC::label_accuracy(m, labels, dims4, unit, zero);
  ASSERT_EQ(r.lost_labels(), std::vector<std::int32_t>{7});
  EXPECT_EQ(r.find(7)->voxels, 1u);
  EXPECT_DOUBLE_EQ(r.find(7)->dice(), 0.0);
  EXPECT_DOUBLE_EQ(r.min_dice(1), 0.0);
  EXPECT_NEAR(r.find(7)->volume_error(), -1.0, 1e-12);
  EXPECT_EQ(r.find(1)->common_samples, 248u);
}

TEST(LabelAccuracy, OverlappingTetrahedraAreCounted) {
  Mesh m = split_box(8, 1.5, 1, 2);
  const std::size_t n = m.tetrahedra.size();
  for (std::size_t t = 0; t < n; ++t) {
    m.tetrahedra.push_back(m.tetrahedra[t]);
    m.materials.push_back(m.materials[t]);
  }
  const auto r = LC::label_accuracy(m, column_image(2, 1, 2), dims4, unit, zero);
  EXPECT_EQ(r.extra_claims, 512u);
  EXPECT_DOUBLE_EQ(r.find(1)->dice(), 1.0);
}

TEST(LabelAccuracy, IndependentOfSpacingOriginAndTetrahedronOrientation) {
  const std::array<double, 3> spacing{{2.0, 1.0, 0.5}};
  const std::array<double, 3> origin{{10.0, -3.0, 1.0}};
  Mesh m = split_box(8, 1.5, 1, 2);
  for (auto& p : m.points)
    p = K::Point_3(origin[0] + spacing[0] * p.x(), origin[1] + spacing[1] * p.y(),
                   origin[2] + spacing[2] * p.z());
  for (auto& t : m.tetrahedra) std::swap(t[0], t[1]);  // all negatively oriented now
  const auto r = LC::label_accuracy(m, column_image(1, 1, 2), dims4, spacing, origin);
  EXPECT_EQ(r.extra_claims, 0u);
  EXPECT_EQ(r.outside_samples, 0u);
  EXPECT_DOUBLE_EQ(r.find(1)->dice(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.find(2)->dice(), 0.8);
  EXPECT_NEAR(r.find(1)->mesh_volume, 32.0, 1e-9);  // voxel volume 1
  EXPECT_NEAR(r.find(2)->volume_error(), -1.0 / 3.0, 1e-12);
}

TEST(LabelAccuracy, InconsistentInputIsRejected) {
  const Mesh m = split_box(2, 1.5, 1, 2);
  EXPECT_THROW(LC::label_accuracy(m, std::vector<std::int32_t>(63, 1), dims4, unit, zero),
               std::invalid_argument);
  EXPECT_THROW(LC::label_accuracy(m, column_image(2, 1, 2), dims4, std::array<double, 3>{{1, 0, 1}}, zero),
               std::invalid_argument);
  Mesh bad = m;
  bad.materials.pop_back();
  EXPECT_THROW(LC::label_accuracy(bad, column_image(2, 1, 2), dims4, unit, zero), std::invalid_argument);
}

TEST(LabelAccuracy, OurMeshOfMickeyCoversTheBoxOnceAndKeepsEveryLabel) {
  const LC::Label_image image = LC::read_label_image(LC3_TEST_DATA_DIR "/cleaver_mickey.nrrd");
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const CGAL::Cleaving_criteria_3<K> criteria;  // cell = voxel, graded
  const Mesh mesh = CGAL::make_cleaved_mesh_3(domain, criteria);
  const auto r = LC::label_accuracy(mesh, image);
  // A conforming mesh of the whole box: each sample in exactly one tetrahedron.
  EXPECT_EQ(r.outside_samples, 0u);
  EXPECT_EQ(r.extra_claims, 0u);
  EXPECT_EQ(r.samples, 8u * image.number_of_voxels());
  double volume = 0;
  for (const auto& e : r.labels) volume += e.mesh_volume;
  EXPECT_NEAR(volume, double(image.number_of_voxels()), 1e-6 * double(image.number_of_voxels()));
  EXPECT_TRUE(r.lost_labels().empty());
  // The labels of >= 1000 voxels are large smooth blobs: Dice near 1.
  EXPECT_GT(r.min_dice(1000), 0.95);
  EXPECT_LE(r.min_dice(1000), 1.0);
}

}  // namespace
