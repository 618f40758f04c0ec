// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Downstream use of the installed package: builds a mesh of the unit cube
// by hand (the 6 tetrahedra of its Kuhn subdivision, two materials), checks
// it and writes it as medit. Exit code 0 if all went well.

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>

#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Cleaved_mesh_3<K> mesh;
  // Vertex i + 2j + 4k is the cube corner (i, j, k).
  for (int v = 0; v < 8; ++v) mesh.points.emplace_back(v & 1, (v >> 1) & 1, (v >> 2) & 1);
  // All six share the diagonal 0-7; each is positively oriented.
  mesh.tetrahedra = {{0, 1, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 1, 7, 5}, {0, 4, 7, 6}, {0, 2, 7, 3}};
  mesh.materials = {1, 1, 1, 2, 2, 2};
  // Interface and boundary triangles with their material pairs.
  CGAL::Lattice_cleaving_3::add_interface_triangles(mesh);

  const auto report = CGAL::Lattice_cleaving_3::check_mesh(mesh);
  CGAL::Lattice_cleaving_3::write_report_text(std::cout, report);
  if (!report.valid() || !report.triangles_valid() || report.boundary_faces != 12 ||
      report.interface_faces != 6 || report.volume_relative_error > 1e-15) {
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
