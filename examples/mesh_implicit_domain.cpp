// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Three materials from indicator functions: two overlapping balls in a
// background box, meshed with a graded lattice (the default) and with a
// uniform one, then checked and written as medit.
//
//   build/bin/mesh_implicit_domain [cell_size] [output.mesh]

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

int main(int argc, char** argv) {
  const double h = argc > 1 ? std::atof(argv[1]) : 0.04;
  auto ball = [](double x, double y, double z, double r) {
    return [=](const Point& p) {
      const double dx = CGAL::to_double(p.x()) - x, dy = CGAL::to_double(p.y()) - y,
                   dz = CGAL::to_double(p.z()) - z;
      return r - std::sqrt(dx * dx + dy * dy + dz * dz);  // > 0 inside
    };
  };
  const auto a = ball(-0.2, 0, 0, 0.45), b = ball(0.25, 0.05, 0, 0.35);
  // Material i is where f[i] is largest: background, ball a, ball b.
  std::vector<std::function<double(const Point&)>> f = {
      [=](const Point& p) { return -std::max(a(p), b(p)); },
      [=](const Point& p) { return a(p) - std::max(0.0, b(p)); },
      [=](const Point& p) { return b(p) - std::max(0.0, a(p)); }};
  CGAL::Implicit_functions_cleaving_domain_3<K> domain(f, K::Iso_cuboid_3(-1, -1, -1, 1, 1, 1), {0, 10, 20});

  for (bool graded : {true, false}) {
    CGAL::Lattice_cleaving_3::Cleaving_statistics stats;
    const CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = h,
                                                CGAL::parameters::grading = graded);
    const auto mesh = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::statistics = &stats);
    const auto report = CGAL::Lattice_cleaving_3::check_mesh(mesh);
    std::cout << (graded ? "graded" : "uniform") << ": " << mesh.number_of_tetrahedra() << " tetrahedra, "
              << mesh.number_of_vertices() << " vertices, octree levels " << stats.octree_levels << ", "
              << stats.seconds_total << " s, valid " << report.valid() << ", dihedral angles ["
              << report.dihedral_min << ", " << report.dihedral_max << "]\n";
    for (const auto& m : report.materials)
      std::cout << "  material " << m.first << ": volume " << m.second.volume << "\n";
    if (!report.valid()) return 1;
    if (graded) {
      std::ofstream out(argc > 2 ? argv[2] : "two_balls.mesh");
      CGAL::IO::write_MEDIT(out, mesh);
    }
  }
  return 0;
}
