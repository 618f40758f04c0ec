// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The meshing mode of cleave3: read a label volume (or one indicator volume
// per material), run make_cleaved_mesh_3, check the result with exact
// predicates, optionally strip materials, print the quality summary, and
// write every requested file atomically (mesh formats chosen by the -o
// extension, interface surfaces, JSON report, histogram CSV, PNG plot).
// Contract with cleave3.cpp: return 0 on success, 1 when the mesh fails the
// checker (still written, so it can be inspected), 2 on an input, output or
// usage error; an error is ONE line on std::cerr prefixed with "cleave3: ".

#ifndef LC3_TOOLS_CLEAVE3_MESHING_H
#define LC3_TOOLS_CLEAVE3_MESHING_H

#include "cleave3_options.h"

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_VTU.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/IO/write_gmsh.h>
#include <CGAL/IO/write_surfaces.h>
#include <CGAL/IO/write_tetgen.h>
#include <CGAL/Indicator_volumes_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>
#include <CGAL/Lattice_cleaving_3/strip_materials.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <locale>
#include <map>
#include <memory>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#ifndef LC3_PYTHON_EXECUTABLE
#define LC3_PYTHON_EXECUTABLE "/usr/bin/python3"
#endif
#ifndef LC3_PLOT_SCRIPT_SOURCE
#define LC3_PLOT_SCRIPT_SOURCE ""
#endif

namespace cleave3 {

/// Error raised by cleave3 itself, already worded for the user.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One line: newlines and tabs of nested messages become spaces.
inline std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

inline std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

inline Cleave3_format output_format(const std::string& path) {
  const std::string l = lower(path);
  if (ends_with(l, ".mesh")) return Cleave3_format::medit;
  if (ends_with(l, ".vtu")) return Cleave3_format::vtu;
  if (ends_with(l, ".msh")) return Cleave3_format::gmsh;
  if (ends_with(l, ".node") || ends_with(l, ".ele")) return Cleave3_format::tetgen;
  return Cleave3_format::unknown;
}

/// The files an -o path stands for (TetGen: both .node and .ele).
inline std::vector<std::string> output_files(const std::string& path) {
  if (output_format(path) != Cleave3_format::tetgen) return {path};
  const std::string stem = path.substr(0, path.find_last_of('.'));
  return {stem + ".node", stem + ".ele"};
}

/// Throws unless `path` can be created: its directory exists and it is not
/// itself a directory. Run before any work so that a typo costs nothing.
inline void check_writable(const std::string& what, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(what + " '" + path + "' is a directory, not a file");
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw Error("cannot write " + what + " '" + path + "': the directory '" + dir.string() +
                "' does not exist");
  if (::access(dir.empty() ? "." : dir.c_str(), W_OK) != 0)
    throw Error("cannot write " + what + " '" + path + "': " + std::strerror(errno));
}

inline std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::size_t(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

/// Progress on stderr: a rewritten line on a terminal, one line per stage
/// otherwise (logs stay short). Silent with --quiet.
class Progress_printer {
 public:
  explicit Progress_printer(bool quiet)
      : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
  void operator()(const char* stage, double fraction) {
    if (quiet_) return;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (stage_ != stage) {
      if (tty_ && !stage_.empty()) std::cerr << "\n";
      stage_ = stage;
      last_ = -1;
      if (!tty_)
        std::cerr << "cleave3: [" << std::fixed << std::setprecision(1) << t << " s] " << stage << "\n";
    }
    const int percent = int(fraction * 100);
    if (tty_ && percent != last_) {
      std::cerr << "\rcleave3: [" << std::fixed << std::setprecision(1) << t << " s] " << stage << " "
                << percent << "%" << std::flush;
      last_ = percent;
    }
  }
  void message(const std::string& s) {
    if (quiet_) return;
    finish();
    std::cerr << "cleave3: " << s << "\n";
  }
  void finish() {
    if (tty_ && !stage_.empty()) std::cerr << "\n";
    stage_.clear();
  }

 private:
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::string stage_;
  int last_ = -1;
};

inline void write_meshing_report(std::ostream& os, const CGAL::Lattice_cleaving_3::Mesh_check_report& r,
                                 const CGAL::Lattice_cleaving_3::Cleaving_statistics& s,
                                 const Cleave3_options& o, double seconds, std::size_t rss, bool valid) {
  using CGAL::Lattice_cleaving_3::internal::json_number;
  using CGAL::Lattice_cleaving_3::internal::json_string;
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
  os << "  \"valid\": " << (valid ? "true" : "false") << ",\n";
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
  os << "  \"threads\": " << o.threads << ",\n";
  os << "  \"lattice_cells\": [" << s.lattice_cells[0] << ", " << s.lattice_cells[1] << ", "
     << s.lattice_cells[2] << "],\n";
  os << "  \"cell_size\": [" << json_number(s.lattice_spacing[0]) << ", " << json_number(s.lattice_spacing[1])
     << ", " << json_number(s.lattice_spacing[2]) << "],\n";
  os << "  \"cut_lattice_tetrahedra\": " << s.cut_tetrahedra << ",\n";
  os << "  \"warps\": " << s.warps << ",\n";
  os << "  \"graded\": " << (o.uniform ? "false" : "true") << ",\n";
  os << "  \"octree_levels\": " << s.octree_levels << ",\n";
  CGAL::Lattice_cleaving_3::internal::write_materials_json(os, r.materials);
  os << "  \"histogram\": [";
  for (std::size_t b = 0; b < CGAL::Lattice_cleaving_3::Dihedral_angle_histogram::number_of_bins; ++b)
    os << (b ? ", " : "") << r.histogram[b];
  os << "]\n}\n";
}

/// The 180 one-degree bins as CSV.
inline void write_histogram_csv(std::ostream& os,
                                const CGAL::Lattice_cleaving_3::Dihedral_angle_histogram& h) {
  os.imbue(std::locale::classic());
  os << "bin_start_degrees,bin_end_degrees,count\n";
  for (std::size_t b = 0; b < CGAL::Lattice_cleaving_3::Dihedral_angle_histogram::number_of_bins; ++b)
    os << b << "," << b + 1 << "," << h[b] << "\n";
}

// ------------------------------------------------------------------ --plot

inline std::string python_executable() {
  const char* env = std::getenv("CLEAVE3_PYTHON");
  return env && *env ? std::string(env) : std::string(LC3_PYTHON_EXECUTABLE);
}

/// The plotting script: next to an installed cleave3
/// (`<prefix>/share/LatticeCleaving3/`), else in the source tree.
inline std::string plot_script() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        exe.parent_path().parent_path() / "share" / "LatticeCleaving3" / "cleave3_plot_histogram.py";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  const std::string source = LC3_PLOT_SCRIPT_SOURCE;
  if (!source.empty() && fs::is_regular_file(source, ec)) return source;
  throw Error("--plot: cannot find cleave3_plot_histogram.py (looked in " +
              (exe.empty() ? std::string("<prefix>") : exe.parent_path().parent_path().string()) +
              "/share/LatticeCleaving3 and '" + source + "')");
}

/// Runs `python args...` with stdout discarded and stderr captured; returns
/// the exit status (127 when it cannot be started) and the last stderr line.
inline int run_python(const std::vector<std::string>& args, std::string* last_line) {
  const std::string python = python_executable();
  char log_name[] = "/tmp/cleave3-python-XXXXXX";
  const int log = ::mkstemp(log_name);
  if (log < 0) throw Error(std::string("--plot: cannot create a temporary file: ") + std::strerror(errno));
  ::unlink(log_name);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log, STDERR_FILENO);
  std::vector<std::string> all = {python};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ::close(log);
    *last_line = "cannot run the Python interpreter '" + python + "': " + std::strerror(rc) +
                 " (install python3 and python3-matplotlib, or set CLEAVE3_PYTHON)";
    return 127;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string text;
  ::lseek(log, 0, SEEK_SET);
  char buf[4096];
  ssize_t n;
  while ((n = ::read(log, buf, sizeof(buf))) > 0) text.append(buf, std::size_t(n));
  ::close(log);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const std::size_t nl = text.find_last_of('\n');
  *last_line = nl == std::string::npos ? text : text.substr(nl + 1);
  if (WIFEXITED(status)) {
    if (WEXITSTATUS(status) == 127 && last_line->empty())
      *last_line = "cannot run the Python interpreter '" + python + "'";
    return WEXITSTATUS(status);
  }
  *last_line = "the Python interpreter '" + python + "' was killed by a signal";
  return 128;
}

/// Before any work: python3 runs and has matplotlib.
inline void check_plotting_works(const std::string& plot) {
  std::string line;
  const std::string script = plot_script();
  const int rc = run_python({"-c", "import matplotlib"}, &line);
  if (rc == 127 || rc == 128) throw Error("--plot " + plot + ": " + line);
  if (rc != 0)
    throw Error("--plot " + plot + ": matplotlib is not available for " + python_executable() +
                " (Debian: apt-get install python3-matplotlib): " + line);
  (void)script;
}

/// Renders the histogram into a temporary next to `plot`; returns its name
/// (renamed over `plot` once every other output is written).
inline std::string render_plot(const std::string& plot,
                               const CGAL::Lattice_cleaving_3::Dihedral_angle_histogram& h,
                               const std::string& title) {
  const std::string csv = CGAL::Lattice_cleaving_3::IO::internal::create_temporary_file(plot + ".csv");
  const std::string png = CGAL::Lattice_cleaving_3::IO::internal::create_temporary_file(plot);
  {
    std::ofstream out(csv);
    write_histogram_csv(out, h);
    if (!out) {
      std::remove(csv.c_str());
      std::remove(png.c_str());
      throw Error("--plot: cannot write the temporary file '" + csv + "'");
    }
  }
  std::string line;
  const int rc = run_python({plot_script(), csv, png, title}, &line);
  std::remove(csv.c_str());
  if (rc != 0) {
    std::remove(png.c_str());
    throw Error("--plot " + plot + ": the plotting script failed: " + line);
  }
  return png;
}

/// Labels of a label image, with voxel counts.
inline std::map<std::int32_t, std::size_t> label_counts(const std::vector<std::int32_t>& labels) {
  std::map<std::int32_t, std::size_t> counts;
  if (labels.empty()) return counts;
  const auto mm = std::minmax_element(labels.begin(), labels.end());
  if (std::int64_t(*mm.second) - *mm.first < (std::int64_t(1) << 24)) {
    std::vector<std::size_t> dense(std::size_t(std::int64_t(*mm.second) - *mm.first + 1), 0);
    for (std::int32_t l : labels) ++dense[std::size_t(std::int64_t(l) - *mm.first)];
    for (std::size_t i = 0; i < dense.size(); ++i)
      if (dense[i]) counts[std::int32_t(std::int64_t(i) + *mm.first)] = dense[i];
  } else {
    for (std::int32_t l : labels) ++counts[l];
  }
  return counts;
}

}  // namespace cleave3

inline int run_meshing(const Cleave3_options& options) {
  namespace LC = CGAL::Lattice_cleaving_3;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Cleaved_mesh_3<K>;
  const auto start = std::chrono::steady_clock::now();
  cleave3::Progress_printer progress(options.quiet);
  // Errors from the library are prefixed with this (the readers name the
  // file themselves; meshing errors need the input's name).
  std::string context;
  std::string plot_temp;
  try {
    // Everything that can be checked before reading is checked first.
    for (const auto& o : options.outputs)
      for (const auto& f : cleave3::output_files(o)) cleave3::check_writable("output", f);
    if (!options.report.empty()) cleave3::check_writable("report", options.report);
    if (!options.histogram.empty()) cleave3::check_writable("histogram", options.histogram);
    if (!options.plot.empty()) {
      cleave3::check_writable("plot", options.plot);
      cleave3::check_plotting_works(options.plot);
    }
    if (!options.surfaces.empty() && std::filesystem::exists(options.surfaces) &&
        !std::filesystem::is_directory(options.surfaces))
      throw cleave3::Error("--surfaces '" + options.surfaces + "' exists and is not a directory");

    LC::Cleaving_parameters p;
    if (options.cell_size) p = p.cell_size(*options.cell_size);
    if (options.alpha_short) p = p.alpha_short(*options.alpha_short);
    if (options.alpha_long) p = p.alpha_long(*options.alpha_long);
    if (options.threads) p = p.threads(options.threads);
    p = p.grading(!options.uniform);
    if (options.max_cell_size) p = p.max_cell_size(*options.max_cell_size);
    if (options.grading_rate) p = p.grading_rate(*options.grading_rate);
    if (!options.sizing_field.empty()) {
      progress.message("reading " + options.sizing_field);
      p = p.sizing_field(
          LC::sizing_field_from_image(LC::read_scalar_image(options.sizing_field), options.sizing_field));
    }
    if (!options.quiet) p = p.progress([&](const char* stage, double f) { progress(stage, f); });
    CGAL::Cleaving_criteria_3<K> criteria(p);

    LC::Cleaving_statistics stats;
    Mesh mesh;
    if (options.indicators.empty()) {
      progress.message("reading " + options.input);
      LC::Label_image image;
      try {
        image = LC::read_label_image(options.input);
      } catch (const std::runtime_error& e) {
        std::string what = e.what();
        const std::string hint = "(read it with read_scalar_image)";
        const std::size_t at = what.find(hint);
        if (at != std::string::npos)
          what.replace(at, hint.size(), "(give indicator volumes with -I F1 F2 ...)");
        throw cleave3::Error(what);
      }
      if (!image.warning.empty()) progress.message("warning: " + image.warning);
      const auto counts = cleave3::label_counts(image.labels);
      if (counts.size() < 2)
        throw cleave3::Error(options.input + ": a single label (" + std::to_string(counts.begin()->first) +
                             ") in all " + std::to_string(image.number_of_voxels()) +
                             " voxels: nothing to mesh (at least two labels are needed)");
      {
        std::ostringstream s;
        s << image.dims[0] << "x" << image.dims[1] << "x" << image.dims[2] << " voxels of "
          << image.spacing[0] << " x " << image.spacing[1] << " x " << image.spacing[2] << ", "
          << counts.size() << " labels";
        progress.message(s.str());
      }
      context = options.input;
      CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
      image.labels.clear();
      image.labels.shrink_to_fit();
      mesh = CGAL::make_cleaved_mesh_3(domain, criteria, &stats);
    } else {
      if (options.indicators.size() < 2)
        throw cleave3::Error(
            options.indicators[0] +
            ": a single indicator volume is a single material: nothing to mesh (give one volume "
            "per material, at least two)");
      {
        std::string list;
        for (const auto& f : options.indicators) list += " " + f;
        progress.message("reading " + std::to_string(options.indicators.size()) +
                         " indicator volumes:" + list);
      }
      CGAL::Indicator_volumes_cleaving_domain_3<K> domain(options.indicators);
      {
        std::ostringstream s;
        const auto& d = domain.dims();
        const auto& sp = domain.spacing();
        s << d[0] << "x" << d[1] << "x" << d[2] << " voxels of " << sp[0] << " x " << sp[1] << " x " << sp[2]
          << ", " << domain.number_of_materials() << " indicator volumes (materials 1.."
          << domain.number_of_materials() << ")";
        progress.message(s.str());
      }
      context = options.input_name();
      mesh = CGAL::make_cleaved_mesh_3(domain, criteria, &stats);
    }
    progress("checking the mesh", 0);
    LC::Mesh_check_report report = LC::check_mesh(mesh);
    bool valid = report.valid();
    if (!options.strip.empty()) {
      const std::set<std::int32_t> present(mesh.materials.begin(), mesh.materials.end());
      for (std::int32_t l : options.strip)
        if (!present.count(l))
          progress.message("warning: --strip: material " + std::to_string(l) + " is not in the mesh");
      progress("stripping materials", 0);
      mesh = LC::strip_materials(mesh, options.strip);
      if (mesh.empty())
        throw cleave3::Error("--strip removes every material of the mesh: nothing left to write");
      LC::Mesh_check_options check_options;
      check_options.boundary_triangles_close_faces = true;
      progress("checking the stripped mesh", 0);
      report = LC::check_mesh(mesh, check_options);
      // Valid only if the mesh was valid before stripping and still is.
      valid = valid && report.valid() && report.triangles_valid();
    }
    context.clear();

    if (!options.plot.empty()) {
      progress("plotting the histogram", 0);
      plot_temp = cleave3::render_plot(options.plot, report.histogram,
                                       std::filesystem::path(options.input_name()).filename().string());
    }
    progress("writing the mesh", 0);
    for (const auto& o : options.outputs) {
      auto write = [&](const std::string& path, auto&& writer) {
        LC::IO::write_file_atomically(path, [&](std::ostream& os) {
          if (!writer(os)) throw std::runtime_error("cannot write '" + path + "' (writer failed)");
        });
      };
      switch (cleave3::output_format(o)) {
        case Cleave3_format::medit:
          write(o, [&](std::ostream& os) { return CGAL::IO::write_MEDIT(os, mesh); });
          break;
        case Cleave3_format::vtu:
          write(o, [&](std::ostream& os) { return CGAL::IO::write_VTU(os, mesh); });
          break;
        case Cleave3_format::gmsh:
          write(o, [&](std::ostream& os) { return CGAL::IO::write_GMSH(os, mesh); });
          break;
        case Cleave3_format::tetgen: {
          const auto files = cleave3::output_files(o);
          write(files[0], [&](std::ostream& os) { return CGAL::IO::write_TETGEN_node(os, mesh); });
          write(files[1], [&](std::ostream& os) { return CGAL::IO::write_TETGEN_ele(os, mesh); });
          break;
        }
        default:
          throw cleave3::Error("unknown output format '" + o + "'");
      }
    }
    std::vector<std::string> surfaces;
    if (!options.surfaces.empty()) surfaces = CGAL::IO::write_interface_surfaces(options.surfaces, mesh);
    progress.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t rss = cleave3::peak_rss_bytes();
    if (!options.report.empty())
      LC::IO::write_file_atomically(options.report, [&](std::ostream& os) {
        cleave3::write_meshing_report(os, report, stats, options, seconds, rss, valid);
      });
    if (!options.histogram.empty())
      LC::IO::write_file_atomically(
          options.histogram, [&](std::ostream& os) { cleave3::write_histogram_csv(os, report.histogram); });
    if (!plot_temp.empty()) {
      if (std::rename(plot_temp.c_str(), options.plot.c_str()) != 0)
        throw cleave3::Error("cannot rename the temporary file to '" + options.plot +
                             "': " + std::strerror(errno));
      plot_temp.clear();
    }

    if (!options.quiet) {
      std::cout.imbue(std::locale::classic());
      for (const auto& o : options.outputs)
        for (const auto& f : cleave3::output_files(o)) std::cout << "cleave3: wrote " << f << "\n";
      if (!surfaces.empty())
        std::cout << "cleave3: wrote " << surfaces.size() << " interface surfaces to " << options.surfaces
                  << "\n";
      for (const auto* f : {&options.report, &options.histogram, &options.plot})
        if (!f->empty()) std::cout << "cleave3: wrote " << *f << "\n";
      std::cout << "  lattice: " << stats.lattice_cells[0] << "x" << stats.lattice_cells[1] << "x"
                << stats.lattice_cells[2] << " cells of " << stats.lattice_spacing[0] << " x "
                << stats.lattice_spacing[1] << " x " << stats.lattice_spacing[2]
                << (options.uniform ? ", uniform"
                                    : ", graded (octree levels: " + std::to_string(stats.octree_levels) + ")")
                << "\n";
      std::cout << "  mesh: " << report.vertices << " vertices, " << report.tetrahedra << " tetrahedra, "
                << report.triangles << " interface/boundary triangles";
      if (!options.strip.empty()) std::cout << " (after --strip)";
      std::cout << "\n";
      std::cout << "  valid: " << (valid ? "yes" : "NO") << " (inverted " << report.inverted_tetrahedra
                << ", flat " << report.flat_tetrahedra << ", open faces " << report.open_faces << ")\n";
      std::cout << std::setprecision(4) << "  dihedral angles: min " << report.dihedral_min << ", max "
                << report.dihedral_max << " degrees; " << report.small_angle_tetrahedra << " tets below "
                << report.min_dihedral_threshold << "\n";
      std::cout << "  materials (label: tetrahedra, volume):\n";
      for (const auto& m : report.materials)
        std::cout << "    " << m.first << ": " << m.second.tetrahedra << ", " << m.second.volume << "\n";
      std::cout << std::setprecision(3) << "  time: " << seconds << " s (meshing " << stats.seconds_total
                << " s), peak memory " << double(rss) / 1e6 << " MB\n";
    }
    if (!valid) {
      std::cerr
          << "cleave3: the mesh failed the checker; run cleave3 --check on the .mesh output for details\n";
      return 1;
    }
    return 0;
  } catch (const std::bad_alloc&) {
    if (!plot_temp.empty()) std::remove(plot_temp.c_str());
    progress.finish();
    std::cerr << "cleave3: " << (context.empty() ? options.input_name() : context)
              << ": out of memory (try a larger --cell-size)\n";
    return 2;
  } catch (const std::exception& e) {
    if (!plot_temp.empty()) std::remove(plot_temp.c_str());
    progress.finish();
    std::cerr << "cleave3: " << (context.empty() ? std::string() : context + ": ")
              << cleave3::one_line(e.what()) << "\n";
    return 2;
  }
}

#endif  // LC3_TOOLS_CLEAVE3_MESHING_H
