// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// `cleave3 --check MESH.mesh [--json] [--open-boundary] [--threads N]`:
// reads a medit mesh and checks it with exact predicates on N threads.

#ifndef LC3_TOOLS_CLEAVE3_CHECK_H
#define LC3_TOOLS_CLEAVE3_CHECK_H

#include <string>

/// Returns the exit code: 0 valid, 1 invalid, 2 unreadable. `threads`: 0 for
/// all hardware threads; the report does not depend on it.
int run_check(const std::string& path, bool json, bool open_boundary, unsigned threads);

#endif  // LC3_TOOLS_CLEAVE3_CHECK_H
