// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// `cleave3 --info INPUT...` (and `cleave3 --info -I F1 F2 ...`): what the
// readers see in a volume: dims, spacing, origin, voxel type, and either the
// labels with their voxel counts or the value range of a scalar field.

#ifndef LC3_TOOLS_CLEAVE3_INFO_H
#define LC3_TOOLS_CLEAVE3_INFO_H

#include <string>
#include <vector>

/// Returns the exit code: 0, or 2 after a one-line error on stderr.
int run_info(const std::vector<std::string>& files, bool indicators);

#endif  // LC3_TOOLS_CLEAVE3_INFO_H
