// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_checks.h"

#include <CGAL/Lattice_cleaving_3/strip_materials.h>

#include <set>

namespace cleave3 {

Checked_mesh check_and_strip(const Cleave3_options& o, Progress_printer& progress, Mesh* mesh) {
  namespace LC = CGAL::Lattice_cleaving_3;
  Checked_mesh result;
  progress("checking the mesh", 0);
  result.report = LC::check_mesh(*mesh);
  result.valid = result.report.valid();
  if (o.strip.empty()) return result;
  const std::set<std::int32_t> present(mesh->materials.begin(), mesh->materials.end());
  for (std::int32_t l : o.strip)
    if (!present.count(l))
      progress.message("warning: --strip: material " + std::to_string(l) + " is not in the mesh");
  progress("stripping materials", 0);
  *mesh = LC::strip_materials(*mesh, o.strip);
  if (mesh->empty()) throw Error("--strip removes every material of the mesh: nothing left to write");
  LC::Mesh_check_options check_options;
  check_options.boundary_triangles_close_faces = true;
  progress("checking the stripped mesh", 0);
  result.report = LC::check_mesh(*mesh, check_options);
  // Valid only if the mesh was valid before stripping and still is.
  result.valid = result.valid && result.report.valid() && result.report.triangles_valid();
  return result;
}

}  // namespace cleave3
