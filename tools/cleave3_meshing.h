// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// PLACEHOLDER, to be replaced by the meshing driver: reads the input, runs
// make_cleaved_mesh_3, writes the mesh (atomically) and the --report JSON.
// Contract: return 0 on success, 2 on an input/usage error, print errors to
// std::cerr prefixed with "cleave3: ".

#ifndef LC3_TOOLS_CLEAVE3_MESHING_H
#define LC3_TOOLS_CLEAVE3_MESHING_H

#include "cleave3_options.h"

#include <iostream>

inline int run_meshing(const Cleave3_options& options) {
  std::cerr << "cleave3: meshing not available yet (input '" << options.input << "')\n";
  return 2;
}

#endif  // LC3_TOOLS_CLEAVE3_MESHING_H
