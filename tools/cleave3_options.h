// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The validated command line of `cleave3 INPUT -o OUTPUT.mesh ...`, handed
// to run_meshing() (tools/cleave3_meshing.h).

#ifndef LC3_TOOLS_CLEAVE3_OPTIONS_H
#define LC3_TOOLS_CLEAVE3_OPTIONS_H

#include <optional>
#include <string>

struct Cleave3_options {
  std::string input;                  ///< label volume (.nrrd, .nhdr, ...); exists and is readable
  std::string output;                 ///< medit file to write
  std::optional<double> cell_size;    ///< --cell-size, > 0; unset: smallest voxel spacing
  std::optional<double> alpha_short;  ///< --alpha-short, in (0, 0.5); unset: library default
  std::optional<double> alpha_long;   ///< --alpha-long, in (0, 0.5); unset: library default
  std::string report;                 ///< --report JSON path, empty if not asked
};

#endif  // LC3_TOOLS_CLEAVE3_OPTIONS_H
