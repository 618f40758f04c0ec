// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// `cleave3 --check MESH.mesh [--json] [--open-boundary]`: reads a medit
// mesh and checks it with exact predicates.

#ifndef LC3_TOOLS_CLEAVE3_CHECK_H
#define LC3_TOOLS_CLEAVE3_CHECK_H

#include <string>

/// Returns the exit code: 0 valid, 1 invalid, 2 unreadable.
int run_check(const std::string& path, bool json, bool open_boundary);

#endif  // LC3_TOOLS_CLEAVE3_CHECK_H
