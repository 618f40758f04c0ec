// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Tests of the mesh checker, the dihedral angle measures, medit I/O and the
// atomic file writer, on reference meshes generated here.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/quality.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>
#include <CGAL/Lattice_cleaving_3/version.h>
#include <CGAL/Simple_cartesian.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;
using Point = K::Point_3;
using CGAL::Lattice_cleaving_3::check_mesh;
using CGAL::Lattice_cleaving_3::make_kuhn_box_mesh;
using CGAL::Lattice_cleaving_3::Mesh_check_report;

constexpr double pi = 3.14159265358979323846;
const double regular_tet_angle = std::acos(1.0 / 3.0) * 180.0 / pi;  // 70.5288 degrees, not 60

Mesh box_mesh(int n = 4) { return make_kuhn_box_mesh<K>(n); }

std::string to_medit(const Mesh& mesh) {
  std::ostringstream os;
  EXPECT_TRUE(CGAL::IO::write_MEDIT(os, mesh));
  return os.str();
}

Mesh from_medit(const std::string& text) {
  std::istringstream is(text);
  Mesh mesh;
  std::string error;
  EXPECT_TRUE(CGAL::IO::read_MEDIT(is, mesh, &error)) << error;
  return mesh;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void expect_no_errors(const Mesh_check_report& r) {
  EXPECT_EQ(r.inverted_tetrahedra, 0u);
  EXPECT_EQ(r.flat_tetrahedra, 0u);
  EXPECT_EQ(r.index_errors, 0u);
  EXPECT_EQ(r.repeated_index_tetrahedra, 0u);
  EXPECT_FALSE(r.material_count_mismatch);
  EXPECT_EQ(r.non_finite_vertices, 0u);
  EXPECT_EQ(r.duplicated_vertices, 0u);
  EXPECT_EQ(r.nonmanifold_faces, 0u);
  EXPECT_EQ(r.open_faces, 0u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  EXPECT_TRUE(r.valid());
  EXPECT_TRUE(r.triangles_valid());
  EXPECT_TRUE(r.messages.empty()) << r.messages.front();
}

// ---------------------------------------------------------------- angles

TEST(Quality, RegularTetrahedronHasSixEqualAnglesOfAcosOneThird) {
  const Point a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1);
  for (double x : CGAL::Lattice_cleaving_3::dihedral_angles(a, b, c, d))
    EXPECT_NEAR(x, 70.52877936550931, 1e-10);
  EXPECT_NEAR(regular_tet_angle, 70.52877936550931, 1e-12);
}

TEST(Quality, BccTetrahedronHasTwoRightAnglesAndFourSixtyDegreeAngles) {
  // Two primal vertices (an axis edge, length h) and two dual vertices.
  const Point p0(0, 0, 0), p1(1, 0, 0), d0(0.5, 0.5, 0.5), d1(0.5, 0.5, -0.5);
  const auto a = CGAL::Lattice_cleaving_3::dihedral_angles(p0, p1, d0, d1);
  int right = 0, sixty = 0;
  for (double x : a) {
    if (std::abs(x - 90) < 1e-10) ++right;
    if (std::abs(x - 60) < 1e-10) ++sixty;
  }
  EXPECT_EQ(right, 2);
  EXPECT_EQ(sixty, 4);
  // The right angles sit on the two length-h edges: p0p1 (edge 0) and d0d1 (edge 5).
  EXPECT_NEAR(a[0], 90, 1e-10);
  EXPECT_NEAR(a[5], 90, 1e-10);
}

TEST(Quality, CornerTetrahedronAndOrientationIndependence) {
  const Point o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const auto a = CGAL::Lattice_cleaving_3::dihedral_angles(o, x, y, z);
  const double oblique = std::acos(1 / std::sqrt(3.0)) * 180 / pi;  // 54.7356
  EXPECT_NEAR(a[0], 90, 1e-12);
  EXPECT_NEAR(a[1], 90, 1e-12);
  EXPECT_NEAR(a[2], 90, 1e-12);
  EXPECT_NEAR(a[3], oblique, 1e-12);
  EXPECT_NEAR(a[4], oblique, 1e-12);
  EXPECT_NEAR(a[5], oblique, 1e-12);
  const auto b = CGAL::Lattice_cleaving_3::dihedral_angles(o, y, x, z);  // inverted copy
  std::vector<double> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sa[i], sb[i], 1e-12);
  const auto r = CGAL::Lattice_cleaving_3::min_max_dihedral_angles(o, x, y, z);
  EXPECT_NEAR(r.min, oblique, 1e-12);
  EXPECT_NEAR(r.max, 90, 1e-12);
}

TEST(Quality, FlatTetrahedronGivesZeroAnd180NotNaN) {
  const Point a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(1, 1, 0);
  for (double x : CGAL::Lattice_cleaving_3::dihedral_angles(a, b, c, d)) {
    EXPECT_FALSE(std::isnan(x));
    EXPECT_TRUE(x == 0 || x == 180) << x;
  }
}

TEST(Quality, HistogramBins) {
  CGAL::Lattice_cleaving_3::Dihedral_angle_histogram h;
  h.add(0.0);
  h.add(0.999);
  h.add(70.5288);
  h.add(179.9);
  h.add(180.0);
  h.add(std::nan(""));
  EXPECT_EQ(h[0], 2u);
  EXPECT_EQ(h[70], 1u);
  EXPECT_EQ(h[179], 2u);
  EXPECT_EQ(h.total(), 5u);
}

// ---------------------------------------------------------------- checker on valid meshes

TEST(Checker, KuhnBoxMeshIsValid) {
  const int n = 4;
  const Mesh mesh = box_mesh(n);
  ASSERT_EQ(mesh.points.size(), 125u);
  ASSERT_EQ(mesh.tetrahedra.size(), 384u);
  const auto r = check_mesh(mesh);
  expect_no_errors(r);
  EXPECT_EQ(r.vertices, 125u);
  EXPECT_EQ(r.tetrahedra, 384u);
  EXPECT_EQ(r.boundary_faces, 12u * n * n);
  EXPECT_EQ(r.interface_faces, 2u * n * n);
  EXPECT_EQ(r.triangles, 14u * n * n);
  EXPECT_NEAR(r.volume, 1.0, 1e-12);
  EXPECT_EQ(r.box_volume, 1.0);
  EXPECT_LT(r.volume_relative_error, 1e-12);
  ASSERT_EQ(r.materials.size(), 2u);
  EXPECT_EQ(r.materials.at(0).tetrahedra, 192u);
  EXPECT_EQ(r.materials.at(1).tetrahedra, 192u);
  EXPECT_NEAR(r.materials.at(0).volume, 0.5, 1e-12);
  EXPECT_NEAR(r.materials.at(1).volume, 0.5, 1e-12);
  // Kuhn tetrahedra: dihedral angles 45, 60 and 90 degrees.
  EXPECT_NEAR(r.dihedral_min, 45, 1e-9);
  EXPECT_NEAR(r.dihedral_max, 90, 1e-9);
  EXPECT_EQ(r.histogram.total(), 6u * 384u);
  EXPECT_EQ(r.histogram[45] + r.histogram[44] + r.histogram[59] + r.histogram[60] + r.histogram[89] +
                r.histogram[90],
            6u * 384u);
  EXPECT_EQ(r.small_angle_tetrahedra, 0u);
  EXPECT_EQ(r.large_angle_tetrahedra, 0u);
}

TEST(Checker, NonUnitBoxAndGeometricTriangleOrientation) {
  const CGAL::Bbox_3 box(-1, 0, 2, 2, 0.5, 5);
  const Mesh mesh = make_kuhn_box_mesh<K>(6, box, 3, 7);
  const auto r = check_mesh(mesh);
  expect_no_errors(r);
  EXPECT_NEAR(r.volume, 4.5, 4.5e-12);
  EXPECT_NEAR(r.materials.at(3).volume, 2.25, 1e-11);
  EXPECT_NEAR(r.materials.at(7).volume, 2.25, 1e-11);
  // Independent of the combinatorial code: boundary normals point out of the
  // box, interface normals point from material 3 (x < 0.5) into 7.
  const Point centre(0.5, 0.25, 3.5);
  std::size_t boundary = 0, interface = 0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const Point &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
    const auto normal = CGAL::cross_product(b - a, c - a);
    const auto ab = mesh.triangle_materials[i];
    if (ab[1] == Mesh::outside_material) {
      ++boundary;
      EXPECT_GT(normal * (a - centre), 0);
    } else {
      ++interface;
      EXPECT_EQ(ab[0], 3);
      EXPECT_EQ(ab[1], 7);
      EXPECT_GT(normal.x(), 0);
      EXPECT_EQ(a.x(), 0.5);
    }
  }
  EXPECT_EQ(boundary, 12u * 36u);
  EXPECT_EQ(interface, 2u * 36u);
}

TEST(Checker, ThresholdCountsFollowTheOptions) {
  CGAL::Lattice_cleaving_3::Mesh_check_options options;
  options.min_dihedral_threshold = 50;  // Kuhn tets have 45-degree angles
  options.max_dihedral_threshold = 80;  // and 90-degree angles
  const auto r = check_mesh(box_mesh(2), options);
  EXPECT_EQ(r.small_angle_tetrahedra, 48u);
  EXPECT_EQ(r.large_angle_tetrahedra, 48u);
}

TEST(Checker, OtherKernelIsConvertedForThePredicates) {
  using SK = CGAL::Simple_cartesian<double>;
  const auto mesh = make_kuhn_box_mesh<SK>(2);
  const auto r = check_mesh(mesh);
  EXPECT_TRUE(r.valid());
  EXPECT_TRUE(r.triangles_valid());
  EXPECT_NEAR(r.volume, 1.0, 1e-12);
}

TEST(Checker, GivenBoxTurnsFacesOffTheBoxIntoOpenFaces) {
  CGAL::Lattice_cleaving_3::Mesh_check_options options;
  options.box = CGAL::Bbox_3(0, 0, 0, 1, 1, 2);  // the mesh fills only half of it
  const auto r = check_mesh(box_mesh(2), options);
  EXPECT_FALSE(r.valid());
  EXPECT_EQ(r.open_faces, 8u);  // the z = 1 face: 4 squares, 2 triangles each
  EXPECT_NEAR(r.volume_relative_error, 0.5, 1e-12);
}

TEST(Checker, EmptyMesh) {
  const auto r = check_mesh(Mesh());
  EXPECT_TRUE(r.valid());
  EXPECT_EQ(r.volume, 0.0);
  EXPECT_EQ(r.dihedral_min, 0.0);
}

// ---------------------------------------------------------------- checker on broken meshes

TEST(Checker, CatchesFlippedTetrahedron) {
  Mesh mesh = box_mesh();
  std::swap(mesh.tetrahedra[100][1], mesh.tetrahedra[100][2]);
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.inverted_tetrahedra, 1u);
  EXPECT_EQ(r.flat_tetrahedra, 0u);
  EXPECT_EQ(r.open_faces, 0u);
  EXPECT_FALSE(r.valid());
  EXPECT_NEAR(r.volume, 1.0 - 2.0 / 384, 1e-12);
  ASSERT_FALSE(r.messages.empty());
  EXPECT_NE(r.messages[0].find("tetrahedron 101 is inverted"), std::string::npos) << r.messages[0];
}

TEST(Checker, CatchesFlatTetrahedron) {
  Mesh mesh = box_mesh();
  // Four vertices of the z = 0 face: coplanar; its faces all lie on the box.
  mesh.points.emplace_back(0.1, 0.2, 0.0);
  const auto extra = static_cast<Mesh::Index>(mesh.points.size() - 1);
  mesh.tetrahedra.push_back({0, 1, 5, extra});
  mesh.materials.push_back(0);
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.flat_tetrahedra, 1u);
  EXPECT_EQ(r.inverted_tetrahedra, 0u);
  EXPECT_FALSE(r.valid());
}

TEST(Checker, ExactPredicatesSeeTinyButPositiveVolume) {
  // The fourth point is 1e-300 above the plane: any double determinant
  // underflows to 0, the exact predicate still sees a positive tetrahedron.
  Mesh mesh;
  mesh.points = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0.25, 0.25, 1e-300)};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  mesh.materials = {0};
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.flat_tetrahedra, 0u);
  EXPECT_EQ(r.inverted_tetrahedra, 0u);
}

TEST(Checker, CatchesCrackAtDuplicatedInterfaceVertices) {
  const int n = 4;
  Mesh mesh = box_mesh(n);
  // Give material 1 its own copies of the vertices on x = 0.5.
  std::vector<Mesh::Index> copy(mesh.points.size(), 0);
  const std::size_t original = mesh.points.size();
  for (std::size_t v = 0; v < original; ++v) {
    if (mesh.points[v].x() == 0.5) {
      copy[v] = static_cast<Mesh::Index>(mesh.points.size());
      mesh.points.push_back(mesh.points[v]);
    }
  }
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t)
    if (mesh.materials[t] == 1)
      for (auto& v : mesh.tetrahedra[t])
        if (copy[v] != 0) v = copy[v];
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.duplicated_vertices, std::size_t((n + 1) * (n + 1)));
  EXPECT_EQ(r.open_faces, 2u * 2 * n * n);  // each interface face, seen once from each side
  EXPECT_EQ(r.inverted_tetrahedra, 0u);
  EXPECT_EQ(r.nonmanifold_faces, 0u);
  EXPECT_NEAR(r.volume, 1.0, 1e-12);  // volume cannot see a crack
  EXPECT_FALSE(r.valid());
}

TEST(Checker, CatchesHoleFromRemovedTetrahedron) {
  Mesh mesh = box_mesh(4);
  // A tetrahedron of the interior cube (1,1,1): all its faces are inside.
  const std::size_t t = 6 * (1 + 4 * (1 + 4 * 1)) + 2;
  mesh.tetrahedra.erase(mesh.tetrahedra.begin() + t);
  mesh.materials.erase(mesh.materials.begin() + t);
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.open_faces, 4u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  EXPECT_NEAR(r.volume_relative_error, 1.0 / 384, 1e-12);
  EXPECT_FALSE(r.valid());
}

TEST(Checker, CatchesIndexOutOfRangeWithoutCrashing) {
  Mesh mesh = box_mesh(2);
  mesh.tetrahedra[5][2] = static_cast<Mesh::Index>(mesh.points.size() + 3);
  mesh.triangles[0][1] = static_cast<Mesh::Index>(mesh.points.size());
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.index_errors, 1u);
  EXPECT_EQ(r.triangle_index_errors, 1u);
  EXPECT_FALSE(r.valid());
  EXPECT_FALSE(r.triangles_valid());
}

TEST(Checker, CatchesRepeatedIndexAndMaterialCountMismatch) {
  Mesh mesh = box_mesh(2);
  mesh.tetrahedra[5][2] = mesh.tetrahedra[5][0];
  mesh.materials.pop_back();
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.repeated_index_tetrahedra, 1u);
  EXPECT_TRUE(r.material_count_mismatch);
  EXPECT_FALSE(r.valid());
}

TEST(Checker, CatchesDuplicatedVertex) {
  Mesh mesh = box_mesh(2);
  mesh.points.push_back(mesh.points[13]);
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.duplicated_vertices, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_FALSE(r.valid());
  // -0.0 and 0.0 are the same point.
  Mesh zero = box_mesh(2);
  zero.points.emplace_back(-0.0, 0.0, 0.0);
  EXPECT_EQ(check_mesh(zero).duplicated_vertices, 1u);
}

TEST(Checker, CatchesNonFiniteVertex) {
  Mesh mesh = box_mesh(2);
  mesh.points.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  const auto r = check_mesh(mesh);
  EXPECT_EQ(r.non_finite_vertices, 1u);
  EXPECT_FALSE(r.valid());
}

TEST(Checker, CatchesNonManifoldFace) {
  Mesh mesh = box_mesh(2);
  // A copy of a tetrahedron: its interior faces get 4 owners, its boundary
  // faces 2 (which hides them from the crack count).
  const std::size_t t = 6 * (1 + 2 * (1 + 2 * 1)) + 0;  // in cube (1,1,1), at the box corner
  mesh.tetrahedra.push_back(mesh.tetrahedra[t]);
  mesh.materials.push_back(mesh.materials[t]);
  const auto r = check_mesh(mesh);
  EXPECT_GT(r.nonmanifold_faces, 0u);
  EXPECT_FALSE(r.valid());
}

TEST(Checker, InterfaceTriangleConsistency) {
  const Mesh good = box_mesh(2);
  std::size_t interface_index = 0;
  while (good.triangle_materials[interface_index][1] == Mesh::outside_material) ++interface_index;
  {
    Mesh m = good;  // one interface triangle missing
    m.triangles.erase(m.triangles.begin() + interface_index);
    m.triangle_materials.erase(m.triangle_materials.begin() + interface_index);
    const auto r = check_mesh(m);
    EXPECT_EQ(r.missing_interface_triangles, 1u);
    EXPECT_FALSE(r.triangles_valid());
    EXPECT_TRUE(r.valid());
  }
  {
    Mesh m = good;  // one boundary triangle missing
    m.triangles.erase(m.triangles.begin());
    m.triangle_materials.erase(m.triangle_materials.begin());
    EXPECT_EQ(check_mesh(m).missing_boundary_triangles, 1u);
  }
  {
    Mesh m = good;  // listed twice
    m.triangles.push_back(m.triangles[3]);
    m.triangle_materials.push_back(m.triangle_materials[3]);
    EXPECT_EQ(check_mesh(m).duplicated_triangles, 1u);
  }
  {
    Mesh m = good;  // wrong side order
    std::swap(m.triangle_materials[interface_index][0], m.triangle_materials[interface_index][1]);
    EXPECT_EQ(check_mesh(m).inconsistent_triangle_materials, 1u);
  }
  {
    Mesh m = good;  // a face inside cube 0, between two tetrahedra of material 0
    const auto f = CGAL::Lattice_cleaving_3::internal::tetrahedron_face(m.tetrahedra[0], 1);
    m.triangles.push_back(f);
    m.triangle_materials.push_back({0, 0});
    const auto r = check_mesh(m);
    EXPECT_EQ(r.extra_triangles, 1u);
    EXPECT_EQ(r.duplicated_triangles, 0u);
  }
  {
    Mesh m = good;  // not a face at all
    m.triangles.push_back({0, 4, 26});
    m.triangle_materials.push_back({0, 1});
    EXPECT_EQ(check_mesh(m).triangles_not_faces, 1u);
  }
}

TEST(Checker, TetrahedronFacesPointOutward) {
  // The convention used by add_interface_triangles().
  const std::array<Point, 4> p = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1)};
  const std::array<std::uint32_t, 4> t = {0, 1, 2, 3};
  for (int f = 0; f < 4; ++f) {
    const auto face = CGAL::Lattice_cleaving_3::internal::tetrahedron_face(t, f);
    EXPECT_EQ(CGAL::orientation(p[face[0]], p[face[1]], p[face[2]], p[f]), CGAL::NEGATIVE) << f;
    EXPECT_FALSE(CGAL::Lattice_cleaving_3::internal::triangle_normal_points_into(face, t, f));
  }
}

TEST(Checker, ReportPrintsTextAndJson) {
  Mesh mesh = box_mesh(2);
  std::swap(mesh.tetrahedra[0][1], mesh.tetrahedra[0][2]);
  const auto r = check_mesh(mesh);
  std::ostringstream text, json;
  CGAL::Lattice_cleaving_3::write_report_text(text, r);
  CGAL::Lattice_cleaving_3::write_report_json(json, r);
  EXPECT_NE(text.str().find("Validity: INVALID"), std::string::npos);
  EXPECT_NE(text.str().find("inverted tetrahedra: 1  <-- ERROR"), std::string::npos) << text.str();
  EXPECT_NE(json.str().find("\"valid\": false"), std::string::npos);
  EXPECT_NE(json.str().find("\"inverted_tetrahedra\": 1,"), std::string::npos);
  EXPECT_NE(json.str().find("\"materials\": {\n    \"0\": {\"tetrahedra\": 24, \"volume\": "),
            std::string::npos)
      << json.str();
  const std::string j = json.str();
  EXPECT_EQ(std::count(j.begin(), j.end(), '{'), std::count(j.begin(), j.end(), '}'));
  EXPECT_EQ(std::count(j.begin(), j.end(), '['), std::count(j.begin(), j.end(), ']'));
}

// ---------------------------------------------------------------- medit

TEST(Medit, RoundTripIsBitExact) {
  // Box corners with awkward doubles (and a -0.0 bound), plus unreferenced
  // points with extreme values.
  const CGAL::Bbox_3 box(0.1, 1.0 / 3.0, -0.0, 0.7, 2.0 / 3.0, 1e-300);
  Mesh mesh = make_kuhn_box_mesh<K>(3, box, -5, 2147483647);
  const double extremes[] = {5e-324,
                             std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             std::nextafter(1.0, 2.0),
                             0.1 + 0.2,
                             -1.0 / 3.0,
                             123456789.123456789,
                             1e300};
  for (double x : extremes) mesh.points.emplace_back(x, -x, 0.1);
  const std::string text = to_medit(mesh);
  const Mesh back = from_medit(text);
  ASSERT_EQ(back.points.size(), mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_TRUE(same_bits(back.points[i][c], mesh.points[i][c]))
          << "point " << i << " coordinate " << c << ": " << back.points[i][c] << " vs " << mesh.points[i][c];
  EXPECT_TRUE(std::signbit(back.points[0].z()));  // -0.0 survived
  EXPECT_EQ(back.tetrahedra, mesh.tetrahedra);
  EXPECT_EQ(back.materials, mesh.materials);
  EXPECT_EQ(back.triangles, mesh.triangles);
  EXPECT_EQ(back.triangle_materials, mesh.triangle_materials);
  EXPECT_EQ(to_medit(back), text);
  // The tiny box is still a valid mesh after the round trip (exact predicates).
  Mesh referenced = back;
  referenced.points.resize(64);
  const auto r = check_mesh(referenced);
  EXPECT_TRUE(r.valid());
  EXPECT_TRUE(r.triangles_valid());
}

TEST(Medit, OutputLayoutAndReferences) {
  const Mesh mesh = make_kuhn_box_mesh<K>(1, CGAL::Bbox_3(0, 0, 0, 1, 1, 1), 4, 4);
  const std::string text = to_medit(mesh);
  EXPECT_EQ(text.rfind("MeshVersionFormatted 1\nDimension 3\n", 0), 0u);
  EXPECT_NE(text.find("# patch 1 = materials -1 4\n"), std::string::npos);
  EXPECT_NE(text.find("\nVertices\n8\n0 0 0 0\n1 0 0 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nTetrahedra\n6\n1 2 4 8 4\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nTriangles\n12\n"), std::string::npos);
  EXPECT_EQ(text.substr(text.size() - 4), "End\n");
  const std::size_t tri = text.find("\nTriangles\n12\n") + 14;
  std::istringstream rows(text.substr(tri));
  for (int i = 0; i < 12; ++i) {
    int a, b, c, ref;
    rows >> a >> b >> c >> ref;
    EXPECT_EQ(ref, 1);
  }
}

TEST(Medit, WriterIgnoresTheStreamLocale) {
  struct Comma : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
    char do_thousands_sep() const override { return '.'; }
    std::string do_grouping() const override { return "\1"; }
  };
  Mesh mesh = box_mesh(1);
  mesh.points[0] = Point(0.5, 1234567.25, -0.125);
  std::ostringstream os;
  os.imbue(std::locale(std::locale::classic(), new Comma));
  os << std::setprecision(3);
  ASSERT_TRUE(CGAL::IO::write_MEDIT(os, mesh));
  EXPECT_NE(os.str().find("\n0.5 1234567.25 -0.125 0\n"), std::string::npos) << os.str();
  EXPECT_NE(os.str().find("\nVertices\n8\n"), std::string::npos);
  EXPECT_EQ(os.precision(), 3);
}

TEST(Medit, WriterRejectsInconsistentArrays) {
  Mesh mesh = box_mesh(1);
  mesh.materials.pop_back();
  std::ostringstream os;
  EXPECT_FALSE(CGAL::IO::write_MEDIT(os, mesh));
  EXPECT_TRUE(os.str().empty());
}

// A file as CGAL Mesh_3's output_to_medit(os, c3t3) writes it (rebind=false,
// show_patches=false): vertex references, Triangles before Tetrahedra, each
// facet twice (once per side, ref = the subdomain on that side, 0 = outside),
// plus Corners/Edges sections and comments.
const char* const mesh_3_style_file = R"(MeshVersionFormatted 1
Dimension 3
# two tetrahedra of subdomains 1 and 2 sharing the face 1 2 3
Vertices
6
0 0 0 2
1 0 0 2
0 1 0 2
0 0 1 1
0 0 -1 2
5 5 5 -1
Corners
2
1
2
Edges
1
1 2 5
Triangles
14
1 2 3 2
3 2 1 1
1 2 4 0
4 2 1 1
1 4 3 1
3 4 1 0
2 3 4 1
4 3 2 0
1 5 2 0
2 5 1 2
1 3 5 2
5 3 1 0
2 5 3 2
3 5 2 0
Tetrahedra
2
1 2 3 4 1
1 3 2 5 2
End
)";

TEST(Medit, ReadsMesh3StyleFile) {
  const Mesh mesh = from_medit(mesh_3_style_file);
  ASSERT_EQ(mesh.points.size(), 6u);
  ASSERT_EQ(mesh.tetrahedra.size(), 2u);
  EXPECT_EQ(mesh.materials, (std::vector<Mesh::Material>{1, 2}));
  EXPECT_EQ(mesh.points[4], Point(0, 0, -1));
  ASSERT_EQ(mesh.triangles.size(), 7u);  // each facet kept once
  // First copies kept, in file order.
  EXPECT_EQ(mesh.triangles[0], (Mesh::Triangle{0, 1, 2}));
  EXPECT_EQ(mesh.triangles[1], (Mesh::Triangle{0, 1, 3}));
  EXPECT_EQ(mesh.triangles[6], (Mesh::Triangle{1, 4, 2}));
  // (1,2,3) has normal +z, towards tetrahedron 1 (subdomain 1): from 2 into 1.
  EXPECT_EQ(mesh.triangle_materials[0], (Mesh::Material_pair{2, 1}));
  // (1,2,4) has normal -y, out of tetrahedron 1.
  EXPECT_EQ(mesh.triangle_materials[1], (Mesh::Material_pair{1, -1}));
  // (1,5,2): normal (0,0,-1)x(1,0,0) = (0,-1,0): out of tetrahedron 2.
  EXPECT_EQ(mesh.triangle_materials[4], (Mesh::Material_pair{2, -1}));
  const auto r = check_mesh(mesh);
  EXPECT_TRUE(r.triangles_valid()) << r.messages.front();
  EXPECT_EQ(r.inverted_tetrahedra, 0u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);  // (5,5,5), like Mesh_3's far vertices
  EXPECT_EQ(r.interface_faces, 1u);
}

TEST(Medit, ReaderErrorsNameTheLine) {
  auto error_of = [](const std::string& text) {
    std::istringstream is(text);
    Mesh mesh;
    std::string error;
    EXPECT_FALSE(CGAL::IO::read_MEDIT(is, mesh, &error)) << text;
    EXPECT_TRUE(mesh.points.empty());
    return error;
  };
  const std::string head = "MeshVersionFormatted 1\nDimension 3\nVertices\n2\n0 0 0 0\n1 1 1 0\n";
  EXPECT_EQ(error_of(head + "Tetrahedra\n1\n1 2 3 4 0\nEnd\n"),
            "medit, line 9: tetrahedron 1: vertex index 3 out of range [1, 2]");
  EXPECT_EQ(error_of(head + "Tetrahedra\n1\n1 2 3\n"),
            "medit, line 10: expected a tetrahedron vertex index, found end of file");
  EXPECT_EQ(error_of(head + "Frobnicate\n1\n"), "medit, line 7: unknown keyword 'Frobnicate'");
  EXPECT_EQ(error_of(head + "Hexahedra\n0\n"),
            "medit, line 7: unsupported element section 'Hexahedra' (only tetrahedral meshes can be read)");
  EXPECT_EQ(error_of("MeshVersionFormatted 1\nDimension 2\n"),
            "medit, line 2: only Dimension 3 is supported, not 2");
  EXPECT_EQ(error_of("MeshVersionFormatted 1\nDimension 3\nVertices\n1\n0 nan 0 0\n"),
            "medit, line 5: expected a vertex coordinate, found 'nan'");
  EXPECT_EQ(error_of(""), "medit, line 1: no Vertices section");
  EXPECT_EQ(error_of(head + "Triangles\n1\n1 2 2 0\n"), "medit, line 9: triangle 1 repeats a vertex index");
  // The overload without a message still reports failure.
  std::istringstream is(head + "Tetrahedra\n1\n1 2 3 4 0\n");
  Mesh mesh;
  EXPECT_FALSE(CGAL::IO::read_MEDIT(is, mesh));
}

TEST(Medit, UnmatchedTriangleUsesPatchComment) {
  const std::string text =
      "MeshVersionFormatted 1\nDimension 3\n# patch 1 = materials 3 9\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 "
      "0\n"
      "Triangles\n2\n1 2 3 1\n1 3 2 5\nEnd\n";
  const Mesh mesh = from_medit(text);
  ASSERT_EQ(mesh.triangles.size(), 1u);  // the second is the same triangle
  EXPECT_EQ(mesh.triangle_materials[0], (Mesh::Material_pair{3, 9}));
}

TEST(Medit, BundledReferenceMeshIsCurrentAndValid) {
  const std::string path = std::string(LC3_TEST_DATA_DIR) + "/kuhn_box_two_materials.mesh";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << "missing " << path;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Regenerate with: build/bin/write_reference_mesh test/data/kuhn_box_two_materials.mesh 4
  EXPECT_EQ(text, to_medit(make_kuhn_box_mesh<K>(4, CGAL::Bbox_3(0, 0, 0, 1, 1, 1), 1, 2)));
  const auto r = check_mesh(from_medit(text));
  EXPECT_TRUE(r.valid());
  EXPECT_TRUE(r.triangles_valid());
}

// ---------------------------------------------------------------- atomic files

class Atomic_file : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(LC3_BINARY_DIR) / "test_atomic_file" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir_), {}));
  }
  static std::string read(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  std::filesystem::path dir_;
};

TEST_F(Atomic_file, WritesAndReplaces) {
  const auto path = (dir_ / "out.mesh").string();
  CGAL::Lattice_cleaving_3::IO::write_file_atomically(path, [](std::ostream& os) { os << "first"; });
  EXPECT_EQ(read(path), "first");
  CGAL::Lattice_cleaving_3::IO::write_file_atomically(path, [](std::ostream& os) { os << "second"; });
  EXPECT_EQ(read(path), "second");
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary left behind
}

TEST_F(Atomic_file, WriterExceptionKeepsOldFileAndRemovesTemporary) {
  const auto path = (dir_ / "out.mesh").string();
  CGAL::Lattice_cleaving_3::IO::write_file_atomically(path, [](std::ostream& os) { os << "old"; });
  EXPECT_THROW(CGAL::Lattice_cleaving_3::IO::write_file_atomically(path,
                                                                   [](std::ostream& os) {
                                                                     os << "partial";
                                                                     throw std::logic_error("stop");
                                                                   }),
               std::logic_error);
  EXPECT_EQ(read(path), "old");
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(Atomic_file, MissingDirectoryGivesClearError) {
  const auto path = (dir_ / "no" / "such" / "out.mesh").string();
  try {
    CGAL::Lattice_cleaving_3::IO::write_file_atomically(path, [](std::ostream& os) { os << "x"; });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

TEST_F(Atomic_file, RenameOntoDirectoryFailsCleanly) {
  const auto path = dir_ / "is_a_dir";
  std::filesystem::create_directories(path / "child");
  EXPECT_THROW(
      CGAL::Lattice_cleaving_3::IO::write_file_atomically(path.string(), [](std::ostream& os) { os << "x"; }),
      std::runtime_error);
  EXPECT_EQ(files_in_dir(), 1u);  // only the directory, no temporary
}

TEST_F(Atomic_file, WriteErrorNamesTheSystemError) {
  // /dev/full fails every write with ENOSPC, like a full disk.
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  CGAL::Lattice_cleaving_3::IO::internal::Fd_streambuf buffer(fd);
  std::ostream out(&buffer);
  out << std::string(3 << 20, 'x');
  out.flush();
  ::close(fd);
  EXPECT_FALSE(out);
  EXPECT_EQ(buffer.error(), ENOSPC);
}

TEST_F(Atomic_file, FileTooLargeIsReportedAndTemporaryRemoved) {
  // RLIMIT_FSIZE makes write() fail with EFBIG (SIGXFSZ ignored) once the
  // file reaches the limit: the error names it, no file is left.
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 1 << 20;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const auto path = (dir_ / "big.mesh").string();
  std::string what;
  try {
    CGAL::Lattice_cleaving_3::IO::write_file_atomically(path, [](std::ostream& os) {
      os << std::string(3 << 20, 'x');
      if (!os) throw std::runtime_error("writer failed");
    });
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(what, "cannot write '" + path + "': " + std::strerror(EFBIG));
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(Atomic_file, TemporaryFileIsRemovedUnlessCommitted) {
  using CGAL::Lattice_cleaving_3::IO::Temporary_file;
  const auto path = (dir_ / "out.png").string();
  std::string name;
  {
    Temporary_file t(path);
    name = t.path();
    EXPECT_TRUE(std::filesystem::exists(name));
  }
  EXPECT_FALSE(std::filesystem::exists(name));
  {
    Temporary_file t(path);
    std::ofstream(t.path()) << "png";
    t.commit();
  }
  EXPECT_EQ(read(path), "png");
  EXPECT_EQ(files_in_dir(), 1u);
}

// The handler removes the temporaries being written and dies of the signal
// (run in a child process); an ignored signal stays ignored.
TEST_F(Atomic_file, SignalRemovesTemporariesAndReraises) {
  namespace LIO = CGAL::Lattice_cleaving_3::IO;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const auto path = (dir_ / "out.mesh").string();
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      std::signal(sig, SIG_DFL);
      LIO::remove_temporary_files_on_signals();
      try {
        LIO::write_file_atomically(path, [&](std::ostream& os) {
          os << std::string(2 << 20, 'x');  // data on disk, then the signal
          ::raise(sig);
        });
      } catch (...) {
      }
      ::_exit(0);  // not reached: the signal kills the child
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig << ", status " << status;
    EXPECT_EQ(files_in_dir(), 0u) << "signal " << sig;
  }
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGHUP, SIG_IGN);  // as under nohup
    LIO::remove_temporary_files_on_signals();
    ::raise(SIGHUP);
    ::_exit(7);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 7) << status;
}

// ---------------------------------------------------------------- data

TEST(Data, BundledDefaultInputMatchesSharedCopy) {
  const std::string shared = std::string(LC3_SHARED_DATA_DIR) + "/totalseg_abdomen_small.nrrd";
  std::ifstream a(shared, std::ios::binary);
  if (!a) GTEST_SKIP() << "shared data not available at " << shared;
  std::ifstream b(std::string(LC3_TEST_DATA_DIR) + "/totalseg_abdomen_small.nrrd", std::ios::binary);
  ASSERT_TRUE(b) << "test/data/totalseg_abdomen_small.nrrd missing";
  const std::string sa((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string sb((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_EQ(sa, sb);
}

TEST(Version, StringMatchesNumbers) {
  EXPECT_EQ(std::string(LC3_VERSION_STRING), std::to_string(LC3_VERSION_MAJOR) + "." +
                                                 std::to_string(LC3_VERSION_MINOR) + "." +
                                                 std::to_string(LC3_VERSION_PATCH));
}

}  // namespace
