// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Downstream use of the installed package: builds a two-tetrahedron mesh by
// hand, checks it and writes it as medit. Exit code 0 if all went well.

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>

#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Cleaved_mesh_3<K> mesh;
  // Two positively oriented tetrahedra sharing the face (0, 1, 2): material
  // 1 above z = 0, material 2 below.
  mesh.points = {K::Point_3(0, 0, 0), K::Point_3(1, 0, 0), K::Point_3(0, 1, 0), K::Point_3(0, 0, 1),
                 K::Point_3(0, 0, -1)};
  mesh.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  mesh.materials = {1, 2};
  // The interface, normal +z: from material 2 into material 1.
  mesh.triangles = {{0, 1, 2}};
  mesh.triangle_materials = {{2, 1}};

  const auto report = CGAL::Lattice_cleaving_3::check_mesh(mesh);
  CGAL::Lattice_cleaving_3::write_report_text(std::cout, report);
  if (report.inverted_tetrahedra != 0 || report.flat_tetrahedra != 0 || report.interface_faces != 1 ||
      report.inconsistent_triangle_materials != 0) {
    std::cerr << "downstream: unexpected check result\n";
    return 1;
  }
  const std::string path = argc > 1 ? argv[1] : "downstream.mesh";
  std::ofstream out(path);
  if (!CGAL::IO::write_MEDIT(out, mesh) || !out.flush()) {
    std::cerr << "downstream: cannot write " << path << "\n";
    return 1;
  }
  std::cout << "wrote " << path << "\n";
  return 0;
}
