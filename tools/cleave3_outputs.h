// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The outputs of the meshing mode: mesh files (format by the -o extension),
// interface surfaces, the JSON report, the histogram CSV, the PNG plot and
// the summary on stdout. Every file is written atomically.

#ifndef LC3_TOOLS_CLEAVE3_OUTPUTS_H
#define LC3_TOOLS_CLEAVE3_OUTPUTS_H

#include "cleave3_common.h"
#include "cleave3_options.h"

#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cleave3 {

Cleave3_format output_format(const std::string& path);

/// The files an -o path stands for (TetGen: both .node and .ele).
std::vector<std::string> output_files(const std::string& path);

/// Throws unless every output of `o` can be created (and --plot can run).
/// Run before any work so that a typo costs nothing.
void check_outputs_writable(const Cleave3_options& o);

/// What was measured about a run, for the report and the summary.
struct Run_summary {
  const CGAL::Lattice_cleaving_3::Mesh_check_report& report;
  const CGAL::Lattice_cleaving_3::Cleaving_statistics& statistics;
  double seconds;
  std::size_t peak_rss;
  bool valid;
  const std::vector<std::string>& warnings;  ///< readers' and volume warnings
};

/// Writes the -o mesh files and the --surfaces; returns the surface files.
std::vector<std::string> write_mesh_outputs(const Cleave3_options& o, const Mesh& mesh);

/// Writes --report and --histogram, and commits the rendered plot (if any)
/// over --plot.
void write_run_files(const Cleave3_options& o, const Run_summary& run,
                     CGAL::Lattice_cleaving_3::IO::Temporary_file* plot);

/// The quality summary on stdout (not with --quiet).
void print_summary(const Cleave3_options& o, const Run_summary& run,
                   const std::vector<std::string>& surfaces);

}  // namespace cleave3

#endif  // LC3_TOOLS_CLEAVE3_OUTPUTS_H
