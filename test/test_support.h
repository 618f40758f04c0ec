// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Helpers shared by the test programs: a temporary directory, byte order,
// and a mesh with its statistics and check report (run(), expect_valid()).

#ifndef LC3_TEST_SUPPORT_H
#define LC3_TEST_SUPPORT_H

#include <CGAL/Bbox_3.h>
#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <CGAL/number_utils.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <stdlib.h>

namespace lc3_test {

/// A private temporary directory, removed when the program ends.
struct Temp_dir {
  std::string path;
  Temp_dir() {
    char buf[] = "/tmp/lc3_test_XXXXXX";
    const char* d = ::mkdtemp(buf);
    path = d ? d : "/tmp";
  }
  ~Temp_dir() { std::system(("rm -rf '" + path + "'").c_str()); }
  Temp_dir(const Temp_dir&) = delete;
  Temp_dir& operator=(const Temp_dir&) = delete;
  std::string file(const std::string& name) const { return path + "/" + name; }
};

/// The test program's temporary directory.
inline Temp_dir& tmp() {
  static Temp_dir t;
  return t;
}

/// The bytes of v in little- or big-endian order (what a file would hold).
template <class T>
std::vector<unsigned char> to_bytes(const std::vector<T>& v, bool big_endian) {
  std::vector<unsigned char> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  if (big_endian)
    for (std::size_t i = 0; i < b.size(); i += sizeof(T))
      std::reverse(b.begin() + long(i), b.begin() + long(i + sizeof(T)));
  return b;
}

/// The worst dihedral angles the paper reports for the default alphas
/// (section 5.1), in degrees.
constexpr double min_angle_bound = 2.76;
constexpr double max_angle_bound = 175.426;

/// A mesh, its statistics and its check report.
template <class K>
struct Mesh_result {
  CGAL::Cleaved_mesh_3<K> mesh;
  CGAL::Lattice_cleaving_3::Cleaving_statistics stats;
  CGAL::Lattice_cleaving_3::Mesh_check_report report;
};

/// Meshes `domain` with `criteria` and checks the mesh against the domain's
/// box (so a mesh that does not fill it is reported).
template <class Domain, class K>
Mesh_result<K> run(const Domain& domain, const CGAL::Cleaving_criteria_3<K>& criteria) {
  Mesh_result<K> r;
  r.mesh = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::statistics = &r.stats);
  CGAL::Lattice_cleaving_3::Mesh_check_options options;
  const auto& b = domain.bbox();
  options.box = CGAL::Bbox_3(CGAL::to_double(b.xmin()), CGAL::to_double(b.ymin()), CGAL::to_double(b.zmin()),
                             CGAL::to_double(b.xmax()), CGAL::to_double(b.ymax()), CGAL::to_double(b.zmax()));
  r.report = CGAL::Lattice_cleaving_3::check_mesh(r.mesh, options);
  return r;
}

/// The statistics and the text report, for failure messages.
template <class K>
std::string describe(const Mesh_result<K>& r) {
  std::ostringstream s;
  s << r.stats << "\n";
  CGAL::Lattice_cleaving_3::write_report_text(s, r.report);
  return s.str();
}

/// What every mesh must satisfy: valid, complete interface triangles, the
/// box filled exactly, dihedral angles in [min_angle, max_angle].
template <class K>
void expect_valid(const Mesh_result<K>& r, double min_angle = min_angle_bound,
                  double max_angle = max_angle_bound) {
  EXPECT_TRUE(r.report.valid()) << describe(r);
  EXPECT_TRUE(r.report.triangles_valid()) << describe(r);
  EXPECT_EQ(r.report.inverted_tetrahedra, 0u);
  EXPECT_EQ(r.report.flat_tetrahedra, 0u);
  EXPECT_EQ(r.report.open_faces, 0u);
  EXPECT_EQ(r.report.unreferenced_vertices, 0u);
  EXPECT_EQ(r.stats.unresolved_tetrahedra, 0u);
  EXPECT_LT(r.report.volume_relative_error, 1e-12) << "the mesh must fill the box exactly";
  EXPECT_GE(r.report.dihedral_min, min_angle) << describe(r);
  EXPECT_LE(r.report.dihedral_max, max_angle) << describe(r);
}

/// The volume of material `m` in the report (0 if absent).
template <class K>
double material_volume(const Mesh_result<K>& r, int m) {
  const auto it = r.report.materials.find(m);
  return it == r.report.materials.end() ? 0.0 : it->second.volume;
}

}  // namespace lc3_test

#endif  // LC3_TEST_SUPPORT_H
