// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_check.h"

#include "cleave3_common.h"

#include <CGAL/IO/read_medit.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <locale>

int run_check(const std::string& path, bool json, bool open_boundary, unsigned threads) {
  using namespace cleave3;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "cleave3: cannot open '" << path << "': " << std::strerror(errno) << "\n";
    return exit_usage;
  }
  Mesh mesh;
  std::string error;
  if (!CGAL::IO::read_MEDIT(in, mesh, &error)) {
    std::cerr << "cleave3: cannot read '" << path << "': " << error << "\n";
    return exit_usage;
  }
  CGAL::Lattice_cleaving_3::Mesh_check_options check_options;
  check_options.boundary_triangles_close_faces = open_boundary;
  const auto report =
      CGAL::Lattice_cleaving_3::check_mesh(mesh, check_options, CGAL::parameters::threads = threads);
  std::cout.imbue(std::locale::classic());
  if (json) {
    CGAL::Lattice_cleaving_3::write_report_json(std::cout, report);
  } else {
    std::cout << "File: " << path << "\n";
    CGAL::Lattice_cleaving_3::write_report_text(std::cout, report);
  }
  // A file without triangles is a plain volume mesh; if it lists triangles,
  // they must be right.
  const bool ok = report.valid() && (mesh.triangles.empty() || report.triangles_valid());
  return ok ? exit_valid : exit_invalid;
}
