// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The cleave3 flags -> CGAL::Cleaving_criteria_3 (cell sizes, grading,
// violation thresholds, sizing field). Threads and progress are execution
// options of make_cleaved_mesh_3 (cleave3_domain.cpp).

#ifndef LC3_TOOLS_CLEAVE3_CRITERIA_H
#define LC3_TOOLS_CLEAVE3_CRITERIA_H

#include "cleave3_common.h"
#include "cleave3_options.h"

#include <CGAL/Cleaving_criteria_3.h>

namespace cleave3 {

using Criteria = CGAL::Cleaving_criteria_3<Kernel>;

/// Reads --sizing-field if given (its errors name the file; `progress` says
/// it is reading).
Criteria make_criteria(const Cleave3_options& o, Progress_printer& progress);

}  // namespace cleave3

#endif  // LC3_TOOLS_CLEAVE3_CRITERIA_H
