// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// `cleave3 --plot`: the dihedral-angle histogram rendered as PNG by
// cleave3_plot_histogram.py with Debian's python3 and matplotlib.

#ifndef LC3_TOOLS_CLEAVE3_PLOT_H
#define LC3_TOOLS_CLEAVE3_PLOT_H

#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/quality.h>

#include <memory>
#include <ostream>
#include <string>

namespace cleave3 {

/// The 180 one-degree bins as CSV (also the --histogram file).
void write_histogram_csv(std::ostream& os, const CGAL::Lattice_cleaving_3::Dihedral_angle_histogram& h);

/// Before any work: python3 runs and has matplotlib; throws Error otherwise.
void check_plotting_works(const std::string& plot);

/// Renders the histogram into a temporary next to `plot`, committed over
/// `plot` once every other output is written (removed if the run fails).
std::unique_ptr<CGAL::Lattice_cleaving_3::IO::Temporary_file> render_plot(
    const std::string& plot, const CGAL::Lattice_cleaving_3::Dihedral_angle_histogram& h,
    const std::string& title);

}  // namespace cleave3

#endif  // LC3_TOOLS_CLEAVE3_PLOT_H
