// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The meshing mode of cleave3: read a label volume, run
// make_cleaved_mesh_3, check the result with exact predicates, print the
// quality summary, write the medit file atomically and the --report JSON.
// Contract with cleave3.cpp: return 0 on success, 1 when the mesh fails the
// checker (still written, so it can be inspected), 2 on an input or usage
// error; errors go to std::cerr prefixed with "cleave3: ".

#ifndef LC3_TOOLS_CLEAVE3_MESHING_H
#define LC3_TOOLS_CLEAVE3_MESHING_H

#include "cleave3_options.h"

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <locale>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

namespace cleave3 {

inline std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::size_t(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

/// Progress on stderr: a rewritten line on a terminal, one line per stage
/// otherwise (logs stay short).
class Progress_printer {
 public:
  Progress_printer() : tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
  void operator()(const char* stage, double fraction) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (stage_ != stage) {
      if (tty_ && !stage_.empty()) std::cerr << "\n";
      stage_ = stage;
      last_ = -1;
      if (!tty_) std::cerr << "cleave3: [" << std::fixed << std::setprecision(1) << t << " s] " << stage << "\n";
    }
    const int percent = int(fraction * 100);
    if (tty_ && percent != last_) {
      std::cerr << "\rcleave3: [" << std::fixed << std::setprecision(1) << t << " s] " << stage << " " << percent
                << "%" << std::flush;
      last_ = percent;
    }
  }
  void finish() {
    if (tty_ && !stage_.empty()) std::cerr << "\n";
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::string stage_;
  int last_ = -1;
};

inline void write_meshing_report(std::ostream& os, const CGAL::Lattice_cleaving_3::Mesh_check_report& r,
                                 const CGAL::Lattice_cleaving_3::Cleaving_statistics& s, const Cleave3_options& o,
                                 double seconds, std::size_t rss) {
  using CGAL::Lattice_cleaving_3::internal::json_number;
  using CGAL::Lattice_cleaving_3::internal::json_string;
  os.imbue(std::locale::classic());
  os << "{\n";
  os << "  \"input\": " << json_string(o.input) << ",\n";
  os << "  \"output\": " << json_string(o.output) << ",\n";
  os << "  \"valid\": " << (r.valid() ? "true" : "false") << ",\n";
  os << "  \"vertices\": " << r.vertices << ",\n";
  os << "  \"tetrahedra\": " << r.tetrahedra << ",\n";
  os << "  \"triangles\": " << r.triangles << ",\n";
  os << "  \"dihedral_min\": " << json_number(r.dihedral_min) << ",\n";
  os << "  \"dihedral_max\": " << json_number(r.dihedral_max) << ",\n";
  os << "  \"inverted_tetrahedra\": " << r.inverted_tetrahedra << ",\n";
  os << "  \"flat_tetrahedra\": " << r.flat_tetrahedra << ",\n";
  os << "  \"small_angle_tetrahedra\": " << r.small_angle_tetrahedra << ",\n";
  os << "  \"seconds\": " << json_number(seconds) << ",\n";
  os << "  \"meshing_seconds\": " << json_number(s.seconds_total) << ",\n";
  os << "  \"peak_rss_bytes\": " << rss << ",\n";
  os << "  \"lattice_cells\": [" << s.lattice_cells[0] << ", " << s.lattice_cells[1] << ", " << s.lattice_cells[2]
     << "],\n";
  os << "  \"cell_size\": [" << json_number(s.lattice_spacing[0]) << ", " << json_number(s.lattice_spacing[1])
     << ", " << json_number(s.lattice_spacing[2]) << "],\n";
  os << "  \"cut_lattice_tetrahedra\": " << s.cut_tetrahedra << ",\n";
  os << "  \"warps\": " << s.warps << ",\n";
  os << "  \"materials\": {";
  bool first = true;
  for (const auto& m : r.materials) {
    os << (first ? "\n" : ",\n") << "    " << json_string(std::to_string(m.first))
       << ": {\"tetrahedra\": " << m.second.tetrahedra << ", \"volume\": " << json_number(m.second.volume) << "}";
    first = false;
  }
  os << (first ? "},\n" : "\n  },\n");
  os << "  \"histogram\": [";
  for (std::size_t b = 0; b < CGAL::Lattice_cleaving_3::Dihedral_angle_histogram::number_of_bins; ++b)
    os << (b ? ", " : "") << r.histogram[b];
  os << "]\n}\n";
}

}  // namespace cleave3

inline int run_meshing(const Cleave3_options& options) {
  namespace LC = CGAL::Lattice_cleaving_3;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto start = std::chrono::steady_clock::now();
  cleave3::Progress_printer progress;
  try {
    std::cerr << "cleave3: reading " << options.input << "\n";
    const LC::Label_image image = LC::read_label_image(options.input);
    if (!image.warning.empty()) std::cerr << "cleave3: warning: " << image.warning << "\n";
    std::set<std::int32_t> values(image.labels.begin(), image.labels.end());
    if (values.size() < 2) {
      std::cerr << "cleave3: " << options.input << " has a single label (" << *values.begin()
                << "): nothing to mesh\n";
      return 2;
    }
    std::cerr << "cleave3: " << image.dims[0] << "x" << image.dims[1] << "x" << image.dims[2] << " voxels of "
              << image.spacing[0] << " x " << image.spacing[1] << " x " << image.spacing[2] << ", "
              << values.size() << " labels\n";
    CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
    LC::Cleaving_parameters p;
    if (options.cell_size) p = p.cell_size(*options.cell_size);
    if (options.alpha_short) p = p.alpha_short(*options.alpha_short);
    if (options.alpha_long) p = p.alpha_long(*options.alpha_long);
    p = p.progress([&](const char* stage, double f) { progress(stage, f); });
    CGAL::Cleaving_criteria_3<K> criteria(p);

    LC::Cleaving_statistics stats;
    const CGAL::Cleaved_mesh_3<K> mesh = CGAL::make_cleaved_mesh_3(domain, criteria, &stats);
    progress("checking the mesh", 0);
    const LC::Mesh_check_report report = LC::check_mesh(mesh);
    progress("writing the mesh", 0);
    LC::IO::write_file_atomically(options.output, [&](std::ostream& os) {
      if (!CGAL::IO::write_MEDIT(os, mesh)) throw std::runtime_error("writing the medit file failed");
    });
    progress.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t rss = cleave3::peak_rss_bytes();
    if (!options.report.empty())
      LC::IO::write_file_atomically(options.report, [&](std::ostream& os) {
        cleave3::write_meshing_report(os, report, stats, options, seconds, rss);
      });

    std::cout.imbue(std::locale::classic());
    std::cout << "cleave3: wrote " << options.output << "\n";
    std::cout << "  lattice: " << stats.lattice_cells[0] << "x" << stats.lattice_cells[1] << "x"
              << stats.lattice_cells[2] << " cells of " << stats.lattice_spacing[0] << " x "
              << stats.lattice_spacing[1] << " x " << stats.lattice_spacing[2] << "\n";
    std::cout << "  mesh: " << report.vertices << " vertices, " << report.tetrahedra << " tetrahedra, "
              << report.triangles << " interface/boundary triangles\n";
    std::cout << "  valid: " << (report.valid() ? "yes" : "NO") << " (inverted " << report.inverted_tetrahedra
              << ", flat " << report.flat_tetrahedra << ", open faces " << report.open_faces << ")\n";
    std::cout << std::setprecision(4) << "  dihedral angles: min " << report.dihedral_min << ", max "
              << report.dihedral_max << " degrees; " << report.small_angle_tetrahedra << " tets below "
              << report.min_dihedral_threshold << "\n";
    std::cout << "  materials (label: tetrahedra, volume):\n";
    for (const auto& m : report.materials)
      std::cout << "    " << m.first << ": " << m.second.tetrahedra << ", " << m.second.volume << "\n";
    std::cout << std::setprecision(3) << "  time: " << seconds << " s (meshing " << stats.seconds_total
              << " s), peak memory " << double(rss) / 1e6 << " MB\n";
    if (!report.valid()) {
      std::cerr << "cleave3: the mesh failed the checker; run cleave3 --check " << options.output
                << " for details\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    progress.finish();
    std::cerr << "cleave3: " << e.what() << "\n";
    return 2;
  }
}

#endif  // LC3_TOOLS_CLEAVE3_MESHING_H
