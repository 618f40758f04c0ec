// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The checks of the meshing mode: every mesh is checked with exact
// predicates before it is written; --strip removes materials and checks
// again.

#ifndef LC3_TOOLS_CLEAVE3_CHECKS_H
#define LC3_TOOLS_CLEAVE3_CHECKS_H

#include "cleave3_common.h"
#include "cleave3_domain.h"
#include "cleave3_options.h"

#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>

#include <cstddef>

#include <string>
#include <vector>

namespace cleave3 {

struct Checked_mesh {
  CGAL::Lattice_cleaving_3::Mesh_check_report report;  ///< of the mesh as written
  bool valid = false;  ///< the mesh passed the checker (before and after --strip)
};

/// Checks `mesh`, applies --strip to it, and checks the stripped mesh.
Checked_mesh check_and_strip(const Cleave3_options& o, Progress_printer& progress, Mesh* mesh);

/// Relative difference between a label's mesh volume and its voxel volume
/// above which cleave3 warns.
constexpr double volume_warning_tolerance = 0.10;

/// What a volume warning advises: a larger --max-tetrahedra where the
/// budget (0 = none) raised the interface floor above the finest cell (the
/// finest cell then does not bound the interfaces), else a smaller
/// --cell-size.
std::string volume_remedy(std::size_t budget, const CGAL::Lattice_cleaving_3::Cleaving_statistics& stats);

/// One sentence per label (not stripped) that the mesh lost, or whose mesh
/// volume is off its voxel volume by more than volume_warning_tolerance,
/// ending with `remedy` (volume_remedy).
std::vector<std::string> volume_warnings(const Input_summary& input,
                                         const CGAL::Lattice_cleaving_3::Mesh_check_report& report,
                                         const std::vector<std::int32_t>& strip, const std::string& remedy);

/// A sentence when the tetrahedron budget (criteria max_tetrahedra, 0 =
/// none) could not be met: the search took its smallest prediction, above
/// the budget, because no coarser interface keeps every label. Else empty.
std::string budget_warning(std::size_t budget, const CGAL::Lattice_cleaving_3::Cleaving_statistics& stats,
                           std::size_t tetrahedra);

}  // namespace cleave3

#endif  // LC3_TOOLS_CLEAVE3_CHECKS_H
