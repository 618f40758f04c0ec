// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Writes a known-good two-material mesh of the unit cube (Kuhn subdivision
// of an n^3 grid, materials 1 for x < 0.5 and 2 for x > 0.5), checks it and
// prints the report. Usage: write_reference_mesh OUTPUT.mesh [n]
// test/data/kuhn_box_two_materials.mesh was made with n = 4.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: write_reference_mesh OUTPUT.mesh [n]\n";
    return 2;
  }
  const int n = argc == 3 ? std::stoi(argv[2]) : 4;
  const auto mesh = CGAL::Lattice_cleaving_3::make_kuhn_box_mesh<K>(n, CGAL::Bbox_3(0, 0, 0, 1, 1, 1), 1, 2);
  try {
    CGAL::Lattice_cleaving_3::IO::write_file_atomically(argv[1], [&](std::ostream& os) {
      if (!CGAL::IO::write_MEDIT(os, mesh)) throw std::runtime_error("medit writer failed");
    });
  } catch (const std::exception& e) {
    std::cerr << "write_reference_mesh: " << e.what() << "\n";
    return 2;
  }
  const auto report = CGAL::Lattice_cleaving_3::check_mesh(mesh);
  CGAL::Lattice_cleaving_3::write_report_text(std::cout, report);
  return report.valid() && report.triangles_valid() ? 0 : 1;
}
