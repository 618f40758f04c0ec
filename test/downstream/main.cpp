// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Downstream use of the installed package, exactly the public contract of
// DESIGN.md: mesh a ball in a box from two indicator functions, check the
// mesh with exact predicates and write it as medit. Exit code 0 if the mesh
// is valid.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  auto radius = [](const K::Point_3& p) {
    return std::sqrt(CGAL::to_double((p - CGAL::ORIGIN).squared_length()));
  };
  auto outside = [&](const K::Point_3& p) { return radius(p) - 0.6; };
  auto inside = [&](const K::Point_3& p) { return 0.6 - radius(p); };
  std::vector<std::function<double(const K::Point_3&)>> f = {
      outside, inside};  // material i wins where f[i] is largest
  CGAL::Implicit_functions_cleaving_domain_3<K> domain(f, K::Iso_cuboid_3(-1, -1, -1, 1, 1, 1));
  CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = 0.1);
  CGAL::Cleaved_mesh_3<K> mesh = CGAL::make_cleaved_mesh_3(domain, criteria);

  const auto report = CGAL::Lattice_cleaving_3::check_mesh(mesh);
  CGAL::Lattice_cleaving_3::write_report_text(std::cout, report);
  const std::string path = argc > 1 ? argv[1] : "downstream.mesh";
  std::ofstream out(path);
  if (!out || !CGAL::IO::write_MEDIT(out, mesh)) {
    std::cerr << "downstream: cannot write " << path << "\n";
    return 1;
  }
  return report.valid() && report.triangles_valid() ? 0 : 1;
}
