// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_meshing.h"

#include "cleave3_checks.h"
#include "cleave3_common.h"
#include "cleave3_criteria.h"
#include "cleave3_domain.h"
#include "cleave3_outputs.h"
#include "cleave3_plot.h"

#include <CGAL/Lattice_cleaving_3/improve_quality.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace {

std::string quality_summary(const CGAL::Lattice_cleaving_3::Quality_statistics& q) {
  char line[256];
  std::snprintf(
      line, sizeof line,
      "--improve: dihedral angles [%.2f, %.2f] -> [%.2f, %.2f] degrees, %zu vertices moved, %zu flips, "
      "largest material volume change %.3f%%, %.1f s",
      q.dihedral_min_before, q.dihedral_max_before, q.dihedral_min_after, q.dihedral_max_after,
      q.vertices_moved, q.flips, 100 * q.max_relative_volume_change, q.seconds);
  return line;
}

}  // namespace

int run_meshing(const Cleave3_options& options) {
  using namespace cleave3;
  // Ctrl-C, kill or a closed terminal must not leave *.tmp-XXXXXX files.
  CGAL::Lattice_cleaving_3::IO::remove_temporary_files_on_signals();
  const auto start = std::chrono::steady_clock::now();
  Progress_printer progress(options.quiet);
  // Errors from the library are prefixed with this (the readers name the
  // file themselves; meshing errors need the input's name).
  std::string context;
  std::unique_ptr<CGAL::Lattice_cleaving_3::IO::Temporary_file> plot;
  try {
    // Everything that can be checked before reading is checked first.
    check_outputs_writable(options);
    const Criteria criteria = make_criteria(options, progress);
    CGAL::Lattice_cleaving_3::Cleaving_statistics stats;
    Input_summary input;
    Mesh mesh = mesh_input(options, criteria, progress, &stats, &context, &input);
    if (options.improve) {
      progress("improving quality", 0);
      const auto q = CGAL::Lattice_cleaving_3::improve_quality(mesh);
      progress.message(quality_summary(q));
    }
    const Checked_mesh checked = check_and_strip(options, progress, &mesh);
    context.clear();
    // Never silently wrong: a lost or shrunken label is said on every run.
    std::vector<std::string> warnings = input.warnings;  // already said
    progress.finish();
    std::vector<std::string> found = volume_warnings(input, checked.report, options.strip,
                                                     volume_remedy(criteria.max_tetrahedra(), stats));
    if (std::string w = budget_warning(criteria.max_tetrahedra(), stats, mesh.tetrahedra.size()); !w.empty())
      found.push_back(std::move(w));
    for (auto& w : found) {
      std::cerr << "cleave3: warning: " << w << "\n";
      warnings.push_back(std::move(w));
    }

    if (!options.plot.empty()) {
      progress("plotting the histogram", 0);
      plot = render_plot(options.plot, checked.report.histogram,
                         std::filesystem::path(options.input_name()).filename().string());
    }
    progress("writing the mesh", 0);
    const std::vector<std::string> surfaces = write_mesh_outputs(options, mesh);
    progress.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Run_summary run{checked.report, stats, seconds, peak_rss_bytes(), checked.valid, warnings};
    write_run_files(options, run, plot.get());
    if (!options.quiet) print_summary(options, run, surfaces);
    if (!checked.valid) {
      std::cerr
          << "cleave3: the mesh failed the checker; run cleave3 --check on the .mesh output for details\n";
      return exit_invalid;
    }
    if (options.strict && !warnings.empty()) {
      std::cerr << "cleave3: --strict: " << warnings.size() << " warning" << (warnings.size() > 1 ? "s" : "")
                << " (see above): exit code 1\n";
      return exit_invalid;
    }
    return exit_valid;
  } catch (const std::bad_alloc&) {
    progress.finish();
    std::cerr << "cleave3: " << (context.empty() ? options.input_name() : context)
              << ": out of memory (try a larger --cell-size)\n";
    return exit_usage;
  } catch (const std::exception& e) {
    progress.finish();
    std::cerr << "cleave3: " << (context.empty() ? std::string() : context + ": ") << one_line(e.what())
              << "\n";
    return exit_usage;
  }
}
