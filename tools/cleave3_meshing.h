// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The meshing mode of cleave3: read a label volume (or one indicator volume
// per material), run make_cleaved_mesh_3, check the result with exact
// predicates, optionally strip materials, print the quality summary, and
// write every requested file atomically.
// Contract with cleave3.cpp: return 0 on success, 1 when the mesh fails the
// checker (still written, so it can be inspected), 2 on an input, output or
// usage error; an error is ONE line on std::cerr prefixed with "cleave3: ".

#ifndef LC3_TOOLS_CLEAVE3_MESHING_H
#define LC3_TOOLS_CLEAVE3_MESHING_H

#include "cleave3_options.h"

int run_meshing(const Cleave3_options& options);

#endif  // LC3_TOOLS_CLEAVE3_MESHING_H
