// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The input side of the meshing mode: reads the label volume (or the
// indicator volumes), builds the cleaving domain and meshes it.

#ifndef LC3_TOOLS_CLEAVE3_DOMAIN_H
#define LC3_TOOLS_CLEAVE3_DOMAIN_H

#include "cleave3_common.h"
#include "cleave3_criteria.h"
#include "cleave3_options.h"

#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cleave3 {

/// What the input says the mesh should be, to compare the mesh with.
struct Input_summary {
  /// Per material label: its voxels (label images: voxels with that label;
  /// indicator volumes: voxels where it is the largest) x the voxel volume.
  std::map<std::int32_t, double> voxel_volumes;
  std::map<std::int32_t, std::size_t> voxel_counts;
  std::vector<std::string> warnings;  ///< from the readers
};

/// Meshes the input of `o`. Before meshing starts, `*context` is set to the
/// input's name, so that the caller can prefix library errors with it.
Mesh mesh_input(const Cleave3_options& o, const Criteria& criteria, Progress_printer& progress,
                CGAL::Lattice_cleaving_3::Cleaving_statistics* stats, std::string* context,
                Input_summary* input);

}  // namespace cleave3

#endif  // LC3_TOOLS_CLEAVE3_DOMAIN_H
