// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_outputs.h"

#include "cleave3_plot.h"

#include <CGAL/IO/write_surfaces.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/IO/write_mesh_files.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <locale>
#include <ostream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace cleave3 {

namespace {

/// Throws unless `path` can be created: its directory exists and it is not
/// itself a directory.
void check_writable(const std::string& what, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(what + " '" + path + "' is a directory, not a file");
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw Error("cannot write " + what + " '" + path + "': the directory '" + dir.string() +
                "' does not exist");
  // The real test: create (and remove) a temporary where the file will go,
  // as the writer will (access() says yes to root on /proc, for instance).
  try {
    CGAL::Lattice_cleaving_3::IO::Temporary_file probe(path);
  } catch (const std::system_error& e) {
    throw Error("cannot write " + what + " '" + path + "': " + std::strerror(e.code().value()));
  }
}

void write_meshing_report(std::ostream& os, const Cleave3_options& o, const Run_summary& run) {
  using CGAL::Lattice_cleaving_3::internal::json_number;
  using CGAL::Lattice_cleaving_3::internal::json_string;
  const auto& r = run.report;
  const auto& s = run.statistics;
  os.imbue(std::locale::classic());
  os << "{\n";
  if (o.indicators.empty()) {
    os << "  \"input\": " << json_string(o.input) << ",\n";
  } else {
    os << "  \"input\": [";
    for (std::size_t i = 0; i < o.indicators.size(); ++i)
      os << (i ? ", " : "") << json_string(o.indicators[i]);
    os << "],\n";
  }
  os << "  \"output\": [";
  for (std::size_t i = 0; i < o.outputs.size(); ++i) os << (i ? ", " : "") << json_string(o.outputs[i]);
  os << "],\n";
  if (!o.strip.empty()) {
    os << "  \"stripped_materials\": [";
    for (std::size_t i = 0; i < o.strip.size(); ++i) os << (i ? ", " : "") << o.strip[i];
    os << "],\n";
  }
  os << "  \"valid\": " << (run.valid ? "true" : "false") << ",\n";
  os << "  \"warnings\": [";
  for (std::size_t i = 0; i < run.warnings.size(); ++i) os << (i ? ", " : "") << json_string(run.warnings[i]);
  os << "],\n";
  os << "  \"vertices\": " << r.vertices << ",\n";
  os << "  \"tetrahedra\": " << r.tetrahedra << ",\n";
  os << "  \"triangles\": " << r.triangles << ",\n";
  os << "  \"dihedral_min\": " << json_number(r.dihedral_min) << ",\n";
  os << "  \"dihedral_max\": " << json_number(r.dihedral_max) << ",\n";
  os << "  \"inverted_tetrahedra\": " << r.inverted_tetrahedra << ",\n";
  os << "  \"flat_tetrahedra\": " << r.flat_tetrahedra << ",\n";
  os << "  \"small_angle_tetrahedra\": " << r.small_angle_tetrahedra << ",\n";
  os << "  \"seconds\": " << json_number(run.seconds) << ",\n";
  os << "  \"meshing_seconds\": " << json_number(s.seconds_total) << ",\n";
  os << "  \"peak_rss_bytes\": " << run.peak_rss << ",\n";
  os << "  \"threads\": " << o.threads << ",\n";
  os << "  \"lattice_cells\": [" << s.lattice_cells[0] << ", " << s.lattice_cells[1] << ", "
     << s.lattice_cells[2] << "],\n";
  os << "  \"cell_size\": [" << json_number(s.lattice_spacing[0]) << ", " << json_number(s.lattice_spacing[1])
     << ", " << json_number(s.lattice_spacing[2]) << "],\n";
  os << "  \"cut_lattice_tetrahedra\": " << s.cut_tetrahedra << ",\n";
  os << "  \"warps\": " << s.warps << ",\n";
  // The quality pass inside the mesher (graded: the default sliver pass).
  os << "  \"quality_pass_vertices_moved\": " << s.quality_pass_vertices_moved << ",\n";
  os << "  \"dihedral_before_quality_pass\": [" << json_number(s.dihedral_min_before_quality_pass) << ", "
     << json_number(s.dihedral_max_before_quality_pass) << "],\n";
  os << "  \"graded\": " << (o.uniform ? "false" : "true") << ",\n";
  if (o.indicators.empty())
    os << "  \"label_indicators\": \"" << (o.label_indicators.empty() ? "faithful" : o.label_indicators)
       << "\",\n";
  os << "  \"octree_levels\": " << s.octree_levels << ",\n";
  if (!o.uniform) {
    // The tetrahedron budget (doc/grading.md): the smallest interface cell
    // chosen and the size predicted there (0: no budget).
    os << "  \"interface_floor\": " << json_number(s.interface_floor) << ",\n";
    os << "  \"predicted_tetrahedra\": " << s.predicted_tetrahedra << ",\n";
    os << "  \"budget_predictions\": " << s.budget_predictions << ",\n";
  }
  // Where the meshing time went (Cleaving_statistics; the budget search
  // is part of the background mesh's time, the sizing field is not).
  os << "  \"stage_seconds\": {\"sizing_field\": " << json_number(s.seconds_sizing)
     << ", \"background_mesh\": " << json_number(s.seconds_grading)
     << ", \"budget_search\": " << json_number(s.seconds_budget)
     << ", \"labels\": " << json_number(s.seconds_labels) << ", \"band\": " << json_number(s.seconds_band)
     << ", \"interface_points\": " << json_number(s.seconds_interfaces)
     << ", \"snap_and_warp\": " << json_number(s.seconds_snap_warp)
     << ", \"stencil_and_output\": " << json_number(s.seconds_stencil)
     << ", \"quality_pass\": " << json_number(s.seconds_quality_pass) << "},\n";
  // The background mesh that was cleaved (uniform: all at level 0).
  os << "  \"background_vertices\": " << s.lattice_vertices << ",\n";
  os << "  \"background_tetrahedra\": " << s.lattice_tetrahedra << ",\n";
  for (const auto& [key, counts] :
       {std::make_pair("background_tetrahedra_per_level", &s.background_tetrahedra_per_level),
        std::make_pair("background_leaves_per_level", &s.background_leaves_per_level)}) {
    os << "  \"" << key << "\": [";
    for (unsigned l = 0; l <= s.octree_levels && l < counts->size(); ++l)
      os << (l ? ", " : "") << (*counts)[l];
    os << "],\n";
  }
  CGAL::Lattice_cleaving_3::internal::write_materials_json(os, r.materials);
  os << "  \"histogram\": [";
  for (std::size_t b = 0; b < CGAL::Lattice_cleaving_3::Dihedral_angle_histogram::number_of_bins; ++b)
    os << (b ? ", " : "") << r.histogram[b];
  os << "]\n}\n";
}

}  // namespace

Cleave3_format output_format(const std::string& path) {
  return CGAL::Lattice_cleaving_3::IO::mesh_file_format(path);
}

std::vector<std::string> output_files(const std::string& path) {
  return CGAL::Lattice_cleaving_3::IO::mesh_output_files(path);
}

void check_outputs_writable(const Cleave3_options& o) {
  for (const auto& out : o.outputs)
    for (const auto& f : output_files(out)) check_writable("output", f);
  if (!o.report.empty()) check_writable("report", o.report);
  if (!o.histogram.empty()) check_writable("histogram", o.histogram);
  if (!o.plot.empty()) {
    check_writable("plot", o.plot);
    check_plotting_works(o.plot);
  }
  if (!o.surfaces.empty() && std::filesystem::exists(o.surfaces) &&
      !std::filesystem::is_directory(o.surfaces))
    throw Error("--surfaces '" + o.surfaces + "' exists and is not a directory");
}

std::vector<std::string> write_mesh_outputs(const Cleave3_options& o, const Mesh& mesh) {
  namespace LC = CGAL::Lattice_cleaving_3;
  for (const auto& out : o.outputs) {
    if (output_format(out) == Cleave3_format::unknown) throw Error("unknown output format '" + out + "'");
    auto options = o.output_options;
    options.threads = o.threads;  // 0: the library default, as for meshing
    LC::IO::write_mesh_files(out, mesh, options);
  }
  if (o.surfaces.empty()) return {};
  return CGAL::IO::write_interface_surfaces(o.surfaces, mesh, CGAL::parameters::threads = o.threads);
}

void write_run_files(const Cleave3_options& o, const Run_summary& run,
                     CGAL::Lattice_cleaving_3::IO::Temporary_file* plot) {
  namespace LC = CGAL::Lattice_cleaving_3;
  if (!o.report.empty())
    LC::IO::write_file_atomically(o.report, [&](std::ostream& os) { write_meshing_report(os, o, run); });
  if (!o.histogram.empty())
    LC::IO::write_file_atomically(o.histogram,
                                  [&](std::ostream& os) { write_histogram_csv(os, run.report.histogram); });
  if (plot) plot->commit();
}

void print_summary(const Cleave3_options& o, const Run_summary& run,
                   const std::vector<std::string>& surfaces) {
  const auto& report = run.report;
  const auto& stats = run.statistics;
  std::cout.imbue(std::locale::classic());
  for (const auto& out : o.outputs)
    for (const auto& f : output_files(out)) std::cout << "cleave3: wrote " << f << "\n";
  if (!surfaces.empty())
    std::cout << "cleave3: wrote " << surfaces.size() << " interface surfaces to " << o.surfaces << "\n";
  for (const auto* f : {&o.report, &o.histogram, &o.plot})
    if (!f->empty()) std::cout << "cleave3: wrote " << *f << "\n";
  std::cout << "  lattice: " << stats.lattice_cells[0] << "x" << stats.lattice_cells[1] << "x"
            << stats.lattice_cells[2] << " cells of " << stats.lattice_spacing[0] << " x "
            << stats.lattice_spacing[1] << " x " << stats.lattice_spacing[2]
            << (o.uniform ? ", uniform"
                          : ", adaptive (octree levels: " + std::to_string(stats.octree_levels) + ")")
            << "\n";
  if (!o.uniform && stats.predicted_tetrahedra > 0)
    std::cout << "  budget: interface cells from " << stats.interface_floor << " (predicted "
              << stats.predicted_tetrahedra << " tetrahedra; --max-tetrahedra sets the budget)\n";
  std::cout << "  mesh: " << report.vertices << " vertices, " << report.tetrahedra << " tetrahedra, "
            << report.triangles << " interface/boundary triangles";
  if (!o.strip.empty()) std::cout << " (after --strip)";
  std::cout << "\n";
  std::cout << "  valid: " << (run.valid ? "yes" : "NO") << " (inverted " << report.inverted_tetrahedra
            << ", flat " << report.flat_tetrahedra << ", open faces " << report.open_faces << ")\n";
  std::cout << std::setprecision(4) << "  dihedral angles: min " << report.dihedral_min << ", max "
            << report.dihedral_max << " degrees; " << report.small_angle_tetrahedra << " tets below "
            << report.min_dihedral_threshold << "\n";
  std::cout << "  materials (label: tetrahedra, volume):\n";
  for (const auto& m : report.materials)
    std::cout << "    " << m.first << ": " << m.second.tetrahedra << ", " << m.second.volume << "\n";
  std::cout << std::setprecision(3) << "  time: " << run.seconds << " s (meshing " << stats.seconds_total
            << " s), peak memory " << double(run.peak_rss) / 1e6 << " MB\n";
}

}  // namespace cleave3
