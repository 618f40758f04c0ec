// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_checks.h"

#include <CGAL/Lattice_cleaving_3/strip_materials.h>

#include <algorithm>
#include <cmath>
#include <locale>
#include <set>
#include <sstream>

namespace cleave3 {

Checked_mesh check_and_strip(const Cleave3_options& o, Progress_printer& progress, Mesh* mesh) {
  namespace LC = CGAL::Lattice_cleaving_3;
  Checked_mesh result;
  progress("checking the mesh", 0);
  result.report = LC::check_mesh(*mesh, CGAL::parameters::threads = o.threads);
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
  result.report = LC::check_mesh(*mesh, check_options, CGAL::parameters::threads = o.threads);
  // Valid only if the mesh was valid before stripping and still is.
  result.valid = result.valid && result.report.valid() && result.report.triangles_valid();
  return result;
}

std::string volume_remedy(std::size_t budget, const CGAL::Lattice_cleaving_3::Cleaving_statistics& stats) {
  // One prediction: the finest cell fitted, so the budget did not coarsen
  // anything; more: the budget raised the interface floor above it.
  return budget > 0 && stats.budget_predictions > 1 ? "try a larger --max-tetrahedra"
                                                    : "try a smaller --cell-size";
}

std::vector<std::string> volume_warnings(const Input_summary& input,
                                         const CGAL::Lattice_cleaving_3::Mesh_check_report& report,
                                         const std::vector<std::int32_t>& strip, const std::string& remedy) {
  std::vector<std::string> warnings;
  for (const auto& v : input.voxel_volumes) {
    const std::int32_t label = v.first;
    if (std::find(strip.begin(), strip.end(), label) != strip.end() || v.second <= 0) continue;
    const std::size_t voxels = input.voxel_counts.at(label);
    std::ostringstream s;
    s.imbue(std::locale::classic());
    s.precision(6);
    const auto m = report.materials.find(label);
    if (m == report.materials.end() || m->second.tetrahedra == 0) {
      s << "label " << label << " is lost: " << voxels << " voxels (volume " << v.second
        << ") but no tetrahedron in the mesh (" << remedy << ")";
    } else {
      const double ratio = m->second.volume / v.second - 1.0;
      if (!(std::abs(ratio) > volume_warning_tolerance)) continue;
      s << "label " << label << ": mesh volume " << m->second.volume << " is " << std::abs(ratio) * 100
        << "% " << (ratio < 0 ? "below" : "above") << " its voxel volume " << v.second << " (" << voxels
        << " voxels; tolerance " << volume_warning_tolerance * 100 << "%, " << remedy << ")";
    }
    warnings.push_back(s.str());
  }
  return warnings;
}

std::string budget_warning(std::size_t budget, const CGAL::Lattice_cleaving_3::Cleaving_statistics& stats,
                           std::size_t tetrahedra) {
  if (budget == 0 || stats.predicted_tetrahedra <= budget) return {};
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << "the tetrahedron budget of " << budget << " (--max-tetrahedra) cannot be met without losing labels: "
    << "the mesh has " << tetrahedra << " tetrahedra (the smallest prediction was "
    << stats.predicted_tetrahedra << ")";
  return s.str();
}

}  // namespace cleave3
