// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// benchmark_cleaving: meshes every label volume (*.nrrd) of a data folder
// with CGAL::make_cleaved_mesh_3 and reports time, memory, sizes and quality
// per case (issue #3). A plain program, not a Google Benchmark one.
//
//   benchmark_cleaving --data DIR --out-csv FILE --out-md FILE [--repeat N]
//                      [--only NAME[,NAME...]] [--histograms DIR]
//                      [--modes uniform,graded] [--threads N]
//                      [--max-tets N] [--repeat-large N --large-tets N]
//                      [--note TEXT]   (a line for the generated markdown)
//
// Two modes per volume (issue #4):
// - uniform (`grading = false`): cell size = the voxel size (smallest
//   spacing) when the estimated output (12 tetrahedra per lattice cell) is
//   at most --max-tets (default 60M), else 2x, else 3x the voxel size. When
//   that is 3x, a uniform reference at 2x is run as well (its tet count x 8
//   estimates the uniform mesh at voxel size).
// - graded (default criteria, grading on): finest cells = the voxel size,
//   for every volume.
// Each graded row reports its tet count against the uniform mesh at the
// same finest cell size: measured where the uniform row is at 1x, else
// estimated as 8 x the uniform count at 2x (marked "est."), and, where the
// uniform 1x mesh exists, the largest per-material volume difference.
// --threads (default 1) is passed as CGAL::parameters::threads: only the
// labelling stage is multi-threaded, so 1 gives the single-threaded figure.
// A case whose first run gives more than --large-tets (default 30M) output
// tets is run --repeat-large (default 1) times instead of --repeat.
//
// Every case runs in its own process (fork + exec of this program with the
// internal --child option), so its peak RSS is its own and not polluted by
// earlier cases. Inside the child the case is meshed N times (median wall
// time reported; stage times are medians too); the previous mesh is freed
// before each run. Peaks reported: "peak RSS" = VmHWM of the child read
// right after the last make_cleaved_mesh_3 (input image + domain + meshing,
// before the checker runs; this is the number per output tet), "peak RSS
// with checker" = VmHWM at the end of the child, and child_ru_maxrss = the
// child's ru_maxrss from wait4() in the parent (a cross-check: it also
// covers the forked copy of the small parent before exec).
//
// --out-md: if FILE exists and contains the lines
//   <!-- BEGIN GENERATED: benchmark_cleaving -->
//   <!-- END GENERATED: benchmark_cleaving -->
// only the text between them is replaced (the prose around it is kept);
// otherwise FILE is written with the generated section alone.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <locale>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
namespace LC = CGAL::Lattice_cleaving_3;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_image_cleaving_domain_3<K>;
using Mesh = CGAL::Cleaved_mesh_3<K>;

constexpr double tets_per_cell = 12.0;  // BCC: 12 lattice tetrahedra per cell
constexpr std::size_t min_voxels_for_volume_error = 1000;

struct Options {
  std::string data, out_csv, out_md, histograms, note;
  std::set<std::string> only;
  std::set<std::string> modes = {"uniform", "graded"};
  int repeat = 3;
  unsigned threads = 1;
  double max_tets = 60e6;
  int repeat_large = 1;
  double large_tets = 30e6;
  // Internal (child mode).
  bool child = false;
  std::string child_input, child_result, child_mode = "uniform";
  double child_cell_size = 0;
  int child_repeat = 3;
};

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "benchmark_cleaving: " << error << "\n"
            << "usage: benchmark_cleaving --data DIR --out-csv FILE --out-md FILE [--repeat N] [--only NAME[,NAME]]\n"
            << "                          [--histograms DIR] [--max-tets N] [--repeat-large N] [--large-tets N]\n"
            << "                          [--modes uniform,graded] [--threads N] [--note TEXT]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--data") o.data = value();
    else if (a == "--out-csv") o.out_csv = value();
    else if (a == "--out-md") o.out_md = value();
    else if (a == "--histograms") o.histograms = value();
    else if (a == "--note") o.note = value();
    else if (a == "--repeat") o.repeat = std::atoi(value().c_str());
    else if (a == "--repeat-large") o.repeat_large = std::atoi(value().c_str());
    else if (a == "--large-tets") o.large_tets = std::atof(value().c_str());
    else if (a == "--max-tets") o.max_tets = std::atof(value().c_str());
    else if (a == "--threads") o.threads = unsigned(std::atoi(value().c_str()));
    else if (a == "--modes") {
      std::stringstream s(value());
      std::string m;
      o.modes.clear();
      while (std::getline(s, m, ',')) {
        if (m != "uniform" && m != "graded") usage("--modes takes uniform and/or graded");
        o.modes.insert(m);
      }
      if (o.modes.empty()) usage("--modes needs at least one mode");
    }
    else if (a == "--only") {
      std::stringstream s(value());
      std::string name;
      while (std::getline(s, name, ',')) {
        if (name.size() > 5 && name.substr(name.size() - 5) == ".nrrd") name.resize(name.size() - 5);
        if (!name.empty()) o.only.insert(name);
      }
    } else if (a == "--child") o.child = true;
    else if (a == "--child-input") o.child_input = value();
    else if (a == "--child-result") o.child_result = value();
    else if (a == "--child-cell-size") o.child_cell_size = std::atof(value().c_str());
    else if (a == "--child-repeat") o.child_repeat = std::atoi(value().c_str());
    else if (a == "--child-mode") o.child_mode = value();
    else if (a == "--child-threads") o.threads = unsigned(std::atoi(value().c_str()));
    else if (a == "--child-large-tets") o.large_tets = std::atof(value().c_str());
    else if (a == "--child-repeat-large") o.repeat_large = std::atoi(value().c_str());
    else if (a == "-h" || a == "--help") usage("help");
    else usage("unknown argument " + a);
  }
  if (o.child) {
    if (o.child_input.empty() || o.child_result.empty() || !(o.child_cell_size > 0) || o.child_repeat < 1)
      usage("bad internal child arguments");
    return o;
  }
  if (o.data.empty() || o.out_csv.empty() || o.out_md.empty()) usage("--data, --out-csv and --out-md are required");
  if (o.repeat < 1) usage("--repeat must be >= 1");
  if (o.repeat_large < 1) usage("--repeat-large must be >= 1");
  return o;
}

/// Peak resident set size of this process so far (VmHWM), in bytes.
std::size_t vm_hwm_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::size_t(std::strtoull(line.c_str() + 6, nullptr, 10)) * 1024;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::size_t(u.ru_maxrss) * 1024;
}

std::string fmt(double x, int precision) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::fixed << std::setprecision(precision) << x;
  return s.str();
}

std::string fmt_g(double x, int precision) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(precision) << x;
  return s.str();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ------------------------------------------------------------------ child

/// Meshes one volume `repeat` times and writes "key value" lines to the
/// result file (the histogram as "histogram c0 c1 ... c179").
int run_child(const Options& o) {
  std::map<std::string, std::string> r;
  try {
    const LC::Label_image image = LC::read_label_image(o.child_input);
    std::map<std::int32_t, std::size_t> voxels;
    for (std::int32_t l : image.labels) ++voxels[l];
    const Domain domain(image);
    const std::size_t rss_input = vm_hwm_bytes();

    // Uniform: grading = false; graded: the default criteria (grading on).
    if (o.child_mode != "uniform" && o.child_mode != "graded")
      throw std::invalid_argument("unknown mode " + o.child_mode);
    const CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = o.child_cell_size,
                                                CGAL::parameters::grading = o.child_mode == "graded");

    std::vector<double> seconds, s_labels, s_band, s_interfaces, s_snap, s_grading, s_stencil;
    LC::Cleaving_statistics stats;
    std::optional<Mesh> mesh;
    int repeats = o.child_repeat;
    for (int run = 0; run < repeats; ++run) {
      mesh.reset();  // free the previous mesh first: it must not add to the peak
      const auto t0 = std::chrono::steady_clock::now();
      mesh.emplace(CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = o.threads,
                                             CGAL::parameters::statistics = &stats));
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      seconds.push_back(t);
      s_labels.push_back(stats.seconds_labels);
      s_band.push_back(stats.seconds_band);
      s_interfaces.push_back(stats.seconds_interfaces);
      s_snap.push_back(stats.seconds_snap_warp);
      s_grading.push_back(stats.seconds_grading);
      s_stencil.push_back(stats.seconds_stencil);
      if (run == 0 && double(mesh->tetrahedra.size()) > o.large_tets) repeats = std::min(repeats, o.repeat_large);
      std::cerr << "benchmark_cleaving:   run " << (run + 1) << "/" << repeats << ": " << fmt(t, 3) << " s, "
                << mesh->tetrahedra.size() << " tets\n";
    }
    const std::size_t rss_mesh = vm_hwm_bytes();

    const auto t_check = std::chrono::steady_clock::now();
    LC::Mesh_check_options copt;
    const auto& b = domain.bbox();
    copt.box = CGAL::Bbox_3(b.xmin(), b.ymin(), b.zmin(), b.xmax(), b.ymax(), b.zmax());
    const LC::Mesh_check_report report = LC::check_mesh(*mesh, copt);
    const double check_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_check).count();

    // Per-label volume error against the voxel-count volume.
    const double voxel_volume = image.spacing[0] * image.spacing[1] * image.spacing[2];
    double max_err = 0;
    std::int32_t max_err_label = 0;
    std::size_t lost = 0, checked_labels = 0;
    std::string lost_list, volumes;
    for (const auto& [label, count] : voxels) {
      const auto it = report.materials.find(label);
      const double v = it == report.materials.end() ? 0.0 : it->second.volume;
      volumes += (volumes.empty() ? "" : " ") + std::to_string(label) + ":" + std::to_string(count) + ":" +
                 fmt_g(v, 12);
      if (it == report.materials.end() || it->second.tetrahedra == 0) {
        ++lost;
        lost_list += (lost_list.empty() ? "" : ";") + std::to_string(label) + "(" + std::to_string(count) + "vx)";
      }
      if (count < min_voxels_for_volume_error) continue;
      ++checked_labels;
      const double ref = double(count) * voxel_volume;
      const double err = std::abs(v - ref) / ref;
      if (err > max_err) {
        max_err = err;
        max_err_label = label;
      }
    }

    const double med = median(seconds);
    const double tets = double(report.tetrahedra);
    r["status"] = "ok";
    r["dims"] = std::to_string(image.dims[0]) + "x" + std::to_string(image.dims[1]) + "x" + std::to_string(image.dims[2]);
    r["spacing"] = fmt_g(image.spacing[0], 6) + "x" + fmt_g(image.spacing[1], 6) + "x" + fmt_g(image.spacing[2], 6);
    r["labels"] = std::to_string(voxels.size());
    r["cell_size"] = fmt_g(o.child_cell_size, 6);
    r["lattice_cells"] = std::to_string(stats.lattice_cells[0]) + "x" + std::to_string(stats.lattice_cells[1]) + "x" +
                         std::to_string(stats.lattice_cells[2]);
    r["lattice_cells_total"] =
        std::to_string(stats.lattice_cells[0] * stats.lattice_cells[1] * stats.lattice_cells[2]);
    r["lattice_vertices"] = std::to_string(stats.lattice_vertices);
    r["lattice_tets"] = std::to_string(stats.lattice_tetrahedra);
    r["cut_lattice_tets"] = std::to_string(stats.cut_tetrahedra);
    r["output_vertices"] = std::to_string(report.vertices);
    r["output_tets"] = std::to_string(report.tetrahedra);
    r["repeats"] = std::to_string(repeats);
    r["mode"] = o.child_mode;
    r["threads"] = std::to_string(o.threads);
    r["octree_levels"] = std::to_string(stats.octree_levels);
    r["s_grading"] = fmt(median(s_grading), 3);
    r["label_volumes"] = volumes;
    r["seconds_median"] = fmt(med, 3);
    r["seconds_min"] = fmt(*std::min_element(seconds.begin(), seconds.end()), 3);
    r["seconds_max"] = fmt(*std::max_element(seconds.begin(), seconds.end()), 3);
    r["s_labels"] = fmt(median(s_labels), 3);
    r["s_band"] = fmt(median(s_band), 3);
    r["s_interfaces"] = fmt(median(s_interfaces), 3);
    r["s_snap_warp"] = fmt(median(s_snap), 3);
    r["s_stencil"] = fmt(median(s_stencil), 3);
    r["peak_rss_bytes"] = std::to_string(rss_mesh);
    r["input_rss_bytes"] = std::to_string(rss_input);
    r["band_bytes"] = std::to_string(stats.band_bytes);
    r["us_per_tet"] = tets > 0 ? fmt(med / tets * 1e6, 3) : "nan";
    r["bytes_per_tet"] = tets > 0 ? fmt(double(rss_mesh) / tets, 1) : "nan";
    r["dihedral_min"] = fmt(report.dihedral_min, 3);
    r["dihedral_max"] = fmt(report.dihedral_max, 3);
    r["pct_min_dihedral_lt10"] = tets > 0 ? fmt(100.0 * double(report.small_angle_tetrahedra) / tets, 4) : "nan";
    r["small_angle_tets"] = std::to_string(report.small_angle_tetrahedra);
    r["valid"] = report.valid() ? "yes" : "NO";
    r["triangles_valid"] = report.triangles_valid() ? "yes" : "NO";
    r["inverted"] = std::to_string(report.inverted_tetrahedra);
    r["flat"] = std::to_string(report.flat_tetrahedra);
    r["open_faces"] = std::to_string(report.open_faces);
    r["unresolved"] = std::to_string(stats.unresolved_tetrahedra);
    r["steiner"] = std::to_string(stats.steiner_points);
    r["face_fallbacks"] = std::to_string(stats.face_fallbacks);
    r["quad_fallbacks"] = std::to_string(stats.quad_fallbacks);
    r["volume_labels_checked"] = std::to_string(checked_labels);
    r["max_rel_volume_error"] = fmt_g(max_err, 4);
    r["max_error_label"] = std::to_string(max_err_label);
    r["labels_lost"] = std::to_string(lost);
    r["labels_lost_list"] = lost_list.empty() ? "-" : lost_list;
    r["check_seconds"] = fmt(check_seconds, 3);
    r["peak_rss_with_checker_bytes"] = std::to_string(vm_hwm_bytes());
    std::string h;
    for (std::size_t i = 0; i < LC::Dihedral_angle_histogram::number_of_bins; ++i)
      h += (i ? " " : "") + std::to_string(report.histogram[i]);
    r["histogram"] = h;
    for (const std::string& m : report.messages) r["message"] += (r["message"].empty() ? "" : " | ") + m;
  } catch (const std::exception& e) {
    r.clear();
    r["status"] = std::string("error: ") + e.what();
  }
  std::ofstream out(o.child_result);
  out.imbue(std::locale::classic());
  for (const auto& [k, v] : r) {
    std::string one_line = v;
    std::replace(one_line.begin(), one_line.end(), '\n', ' ');
    out << k << " " << one_line << "\n";
  }
  out.close();
  return out ? 0 : 3;
}

// ----------------------------------------------------------------- parent

struct Case {
  std::string name, path, mode = "uniform";
  double cell_size = 0;
  int factor = 1;
  double estimated_tets = 0;  // uniform lattice tets at this cell size
  int repeats = 0;
  /// Row id, used for the histogram file: <input>_<mode>_x<factor>.
  std::string id() const { return name + "_" + mode + "_x" + std::to_string(factor); }
};

std::map<std::string, std::string> read_result(const std::string& path) {
  std::map<std::string, std::string> r;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto sp = line.find(' ');
    if (sp == std::string::npos) r[line] = "";
    else r[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return r;
}

std::map<std::string, std::string> run_case(const char* self, const Case& c, const Options& o,
                                            const std::string& tmp_result) {
  std::vector<std::string> args = {self, "--child", "--child-input", c.path, "--child-result", tmp_result,
                                   "--child-cell-size", fmt_g(c.cell_size, 17), "--child-repeat",
                                   std::to_string(c.repeats), "--child-mode", c.mode, "--child-threads",
                                   std::to_string(o.threads), "--child-large-tets", fmt_g(o.large_tets, 17),
                                   "--child-repeat-large", std::to_string(o.repeat_large)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::remove(tmp_result.c_str());
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    std::exit(3);
  }
  if (pid == 0) {
    execv("/proc/self/exe", argv.data());
    std::perror("execv");
    _exit(127);
  }
  int status = 0;
  rusage u{};
  if (wait4(pid, &status, 0, &u) != pid) {
    std::perror("wait4");
    std::exit(3);
  }
  std::map<std::string, std::string> r = read_result(tmp_result);
  std::remove(tmp_result.c_str());
  r["child_ru_maxrss_bytes"] = std::to_string(std::size_t(u.ru_maxrss) * 1024);
  if (WIFSIGNALED(status))
    r["status"] = "killed by signal " + std::to_string(WTERMSIG(status)) + (WTERMSIG(status) == 9 ? " (OOM?)" : "");
  else if (r.find("status") == r.end())
    r["status"] = "child exited with code " + std::to_string(WEXITSTATUS(status)) + " and no result";
  return r;
}

const std::vector<std::pair<std::string, std::string>>& csv_columns() {
  // (key, CSV header)
  static const std::vector<std::pair<std::string, std::string>> c = {
      {"input", "input"},
      {"id", "id"},
      {"mode", "mode"},
      {"threads", "threads"},
      {"dims", "dims"},
      {"spacing", "spacing"},
      {"labels", "labels"},
      {"cell_size", "cell_size"},
      {"cell_factor", "cell_size_over_voxel"},
      {"octree_levels", "octree_levels"},
      {"lattice_cells", "lattice_cells"},
      {"lattice_cells_total", "lattice_cells_total"},
      {"lattice_vertices", "lattice_vertices"},
      {"lattice_tets", "lattice_tets"},
      {"cut_lattice_tets", "cut_lattice_tets"},
      {"output_vertices", "output_vertices"},
      {"output_tets", "output_tets"},
      {"repeats", "repeats"},
      {"seconds_median", "seconds_median"},
      {"seconds_min", "seconds_min"},
      {"seconds_max", "seconds_max"},
      {"s_labels", "seconds_labels"},
      {"s_band", "seconds_band"},
      {"s_interfaces", "seconds_interfaces"},
      {"s_snap_warp", "seconds_snap_warp"},
      {"s_grading", "seconds_grading"},
      {"s_stencil", "seconds_stencil"},
      {"peak_rss_bytes", "peak_rss_bytes"},
      {"peak_rss_with_checker_bytes", "peak_rss_with_checker_bytes"},
      {"child_ru_maxrss_bytes", "child_ru_maxrss_bytes"},
      {"input_rss_bytes", "input_rss_bytes"},
      {"band_bytes", "band_bytes"},
      {"us_per_tet", "us_per_output_tet"},
      {"bytes_per_tet", "peak_rss_bytes_per_output_tet"},
      {"dihedral_min", "dihedral_min"},
      {"dihedral_max", "dihedral_max"},
      {"pct_min_dihedral_lt10", "pct_tets_min_dihedral_lt10"},
      {"valid", "valid"},
      {"triangles_valid", "triangles_valid"},
      {"inverted", "inverted"},
      {"flat", "flat"},
      {"open_faces", "open_faces"},
      {"unresolved", "unresolved"},
      {"steiner", "steiner"},
      {"face_fallbacks", "face_fallbacks"},
      {"quad_fallbacks", "quad_fallbacks"},
      {"volume_labels_checked", "volume_labels_ge1000vx"},
      {"max_rel_volume_error", "max_rel_volume_error"},
      {"max_error_label", "max_volume_error_label"},
      {"labels_lost", "labels_without_tets"},
      {"labels_lost_list", "labels_without_tets_list"},
      {"uniform_ref_tets", "uniform_tets_same_finest_cell"},
      {"uniform_ref_kind", "uniform_tets_kind"},
      {"tet_ratio", "uniform_over_graded_tets"},
      {"volume_diff_vs_uniform", "max_rel_volume_diff_vs_uniform"},
      {"volume_diff_label", "max_volume_diff_label"},
      {"check_seconds", "check_seconds"},
      {"status", "status"},
  };
  return c;
}

std::string get(const std::map<std::string, std::string>& r, const std::string& k) {
  const auto it = r.find(k);
  return it == r.end() ? "" : it->second;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string millions(const std::string& s, int precision = 2) {
  if (s.empty()) return "-";
  return fmt(std::atof(s.c_str()) / 1e6, precision) + "M";
}

std::string mb(const std::string& s) {
  if (s.empty()) return "-";
  return fmt(std::atof(s.c_str()) / 1e6, 0);
}

std::string read_first(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) {
        std::string v = line.substr(c + 1);
        v.erase(0, v.find_first_not_of(" \t"));
        return v;
      }
    }
  return "";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string generated_markdown(const std::vector<std::map<std::string, std::string>>& rows, const Options& o,
                               const std::string& command, const std::string& started, const std::string& finished,
                               const std::string& load_start, const std::string& load_end) {
  std::ostringstream md;
  md.imbue(std::locale::classic());
  md << "Generated by `benchmark_cleaving` (do not edit between the markers; rerun `scripts/benchmark.sh`).\n\n";
  md << "- command: `" << command << "`\n";
  if (!o.note.empty()) md << "- " << o.note << "\n";
  md << "- started " << started << ", finished " << finished << "; load average (1/5/15 min) at start " << load_start
     << ", at end " << load_end << "\n";
  md << "- CPU: " << read_first("/proc/cpuinfo", "model name") << ", " << sysconf(_SC_NPROCESSORS_ONLN)
     << " logical cores online; RAM " << fmt(double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE)) / 1e9, 1)
     << " GB\n";
  md << "- `CGAL::parameters::threads = " << o.threads << "`"
     << (o.threads == 1 ? " (single-threaded: only the labelling stage has threads)" : "") << "\n";
  md << "- repeats per case: " << o.repeat << " (median reported), " << o.repeat_large
     << " for cases whose first run gives more than " << fmt(o.large_tets / 1e6, 0) << "M tets (marked [1 run])\n";
  md << "- uniform rows (`grading = false`): cell size = voxel size (smallest spacing) x factor, factor 2 or 3 "
        "when 12 x lattice cells > "
     << fmt(o.max_tets / 1e6, 0)
     << "M (plus a 2x reference where that factor is 3); graded rows (default criteria, grading on): finest "
        "cell = voxel size\n\n";

  auto label = [](const std::map<std::string, std::string>& r) {
    return get(r, "input") + " | " + get(r, "mode");
  };
  md << "### Time and memory\n\n";
  md << "| input | mode | dims | labels | cell (x voxel) | octree levels | lattice cells | lattice verts | "
        "cut lattice tets | out verts | out tets | median s (min-max) | labels / band / interfaces / snap-warp / "
        "grading / stencil s | peak RSS MB (w/ checker) | us / tet | bytes / tet |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (get(r, "status") != "ok") {
      md << "| " << label(r) << " | " << get(r, "dims") << " | | " << get(r, "cell_size") << " (x"
         << get(r, "cell_factor") << ") | | | | | | | **" << get(r, "status") << "** | | | | |\n";
      continue;
    }
    md << "| " << label(r) << " | " << get(r, "dims") << " | " << get(r, "labels") << " | " << get(r, "cell_size")
       << " (x" << get(r, "cell_factor") << ") | " << get(r, "octree_levels") << " | " << get(r, "lattice_cells")
       << " | " << millions(get(r, "lattice_vertices")) << " | " << millions(get(r, "cut_lattice_tets")) << " | "
       << millions(get(r, "output_vertices")) << " | " << millions(get(r, "output_tets")) << " | "
       << get(r, "seconds_median") << " (" << get(r, "seconds_min") << "-" << get(r, "seconds_max") << ")"
       << (get(r, "repeats") == "1" ? " [1 run]" : "") << " | " << get(r, "s_labels") << " / " << get(r, "s_band")
       << " / " << get(r, "s_interfaces") << " / " << get(r, "s_snap_warp") << " / " << get(r, "s_grading") << " / "
       << get(r, "s_stencil") << " | " << mb(get(r, "peak_rss_bytes")) << " ("
       << mb(get(r, "peak_rss_with_checker_bytes")) << ") | " << fmt(std::atof(get(r, "us_per_tet").c_str()), 2)
       << " | " << fmt(std::atof(get(r, "bytes_per_tet").c_str()), 0) << " |\n";
  }
  md << "\n### Graded against uniform at the same finest cell size\n\n";
  md << "| input | finest cell | octree levels | graded tets | uniform tets (same cell) | uniform / graded | "
        "max material volume diff graded vs uniform (label) | graded us / tet | graded bytes / tet |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (get(r, "status") != "ok" || get(r, "mode") != "graded") continue;
    const std::string kind = get(r, "uniform_ref_kind");
    md << "| " << get(r, "input") << " | " << get(r, "cell_size") << " | " << get(r, "octree_levels") << " | "
       << millions(get(r, "output_tets")) << " | "
       << (get(r, "uniform_ref_tets").empty() ? "-" : millions(get(r, "uniform_ref_tets")))
       << (kind == "estimated" ? " (est. 8 x 2x)" : kind == "measured" ? " (measured)" : "") << " | "
       << (get(r, "tet_ratio").empty() ? "-" : fmt(std::atof(get(r, "tet_ratio").c_str()), 2) + "x") << " | ";
    if (get(r, "volume_diff_vs_uniform").empty()) md << "- (no uniform mesh at this cell size)";
    else
      md << fmt(100 * std::atof(get(r, "volume_diff_vs_uniform").c_str()), 3) << "% ("
         << get(r, "volume_diff_label") << ")";
    md << " | " << fmt(std::atof(get(r, "us_per_tet").c_str()), 2) << " | "
       << fmt(std::atof(get(r, "bytes_per_tet").c_str()), 0) << " |\n";
  }
  md << "\n### Quality and validity\n\n";
  md << "| input | mode | cell (x voxel) | out tets | dihedral min | dihedral max | % tets min dihedral < 10 | valid | "
        "triangles valid | unresolved | steiner | fallbacks face / quad | max rel. volume error vs voxels (label) | "
        "labels >= 1000 vx | labels without tets |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (get(r, "status") != "ok") continue;
    const double err = std::atof(get(r, "max_rel_volume_error").c_str());
    md << "| " << label(r) << " | x" << get(r, "cell_factor") << " | " << millions(get(r, "output_tets")) << " | "
       << get(r, "dihedral_min") << " | " << get(r, "dihedral_max") << " | " << get(r, "pct_min_dihedral_lt10")
       << " | " << (get(r, "valid") == "yes" ? "yes" : "**NO**") << " | "
       << (get(r, "triangles_valid") == "yes" ? "yes" : "**NO**") << " | " << get(r, "unresolved") << " | "
       << get(r, "steiner") << " | " << get(r, "face_fallbacks") << " / " << get(r, "quad_fallbacks") << " | "
       << fmt(100 * err, 2) << "% (" << get(r, "max_error_label") << ") | " << get(r, "volume_labels_checked")
       << " | " << get(r, "labels_lost");
    if (get(r, "labels_lost") != "0") md << ": " << get(r, "labels_lost_list");
    md << " |\n";
  }
  md << "\n";
  return md.str();
}

/// label -> (voxel count, mesh volume) from the child's "label_volumes".
std::map<std::string, std::pair<double, double>> parse_volumes(const std::string& s) {
  std::map<std::string, std::pair<double, double>> v;
  std::stringstream in(s);
  std::string item;
  while (in >> item) {
    const auto a = item.find(':'), b = item.rfind(':');
    if (a == std::string::npos || a == b) continue;
    v[item.substr(0, a)] = {std::atof(item.substr(a + 1, b - a - 1).c_str()), std::atof(item.substr(b + 1).c_str())};
  }
  return v;
}

/// Fills the graded rows' comparison with the uniform rows of the same input.
void compare_graded_with_uniform(std::vector<std::map<std::string, std::string>>& rows) {
  for (auto& g : rows) {
    if (get(g, "mode") != "graded" || get(g, "status") != "ok") continue;
    const std::map<std::string, std::string>* u1 = nullptr;
    const std::map<std::string, std::string>* u2 = nullptr;
    for (const auto& u : rows) {
      if (get(u, "mode") != "uniform" || get(u, "status") != "ok" || get(u, "input") != get(g, "input")) continue;
      if (get(u, "cell_factor") == "1") u1 = &u;
      if (get(u, "cell_factor") == "2") u2 = &u;
    }
    const double gt = std::atof(get(g, "output_tets").c_str());
    double ut = 0;
    if (u1) {
      ut = std::atof(get(*u1, "output_tets").c_str());
      g["uniform_ref_kind"] = "measured";
    } else if (u2) {
      ut = 8 * std::atof(get(*u2, "output_tets").c_str());
      g["uniform_ref_kind"] = "estimated";
    }
    if (ut > 0 && gt > 0) {
      g["uniform_ref_tets"] = fmt(ut, 0);
      g["tet_ratio"] = fmt(ut / gt, 4);
    }
    if (u1) {
      const auto vg = parse_volumes(get(g, "label_volumes")), vu = parse_volumes(get(*u1, "label_volumes"));
      double worst = 0;
      std::string worst_label = "-";
      for (const auto& [l, cv] : vu) {
        if (cv.first < double(min_voxels_for_volume_error) || !(cv.second > 0)) continue;
        const auto it = vg.find(l);
        const double d = std::abs((it == vg.end() ? 0.0 : it->second.second) - cv.second) / cv.second;
        if (d >= worst) {
          worst = d;
          worst_label = l;
        }
      }
      g["volume_diff_vs_uniform"] = fmt_g(worst, 4);
      g["volume_diff_label"] = worst_label;
    }
  }
}

void write_markdown(const std::string& path, const std::string& section) {
  const std::string begin = "<!-- BEGIN GENERATED: benchmark_cleaving -->";
  const std::string end = "<!-- END GENERATED: benchmark_cleaving -->";
  std::string text;
  {
    std::ifstream in(path);
    if (in) {
      std::ostringstream s;
      s << in.rdbuf();
      text = s.str();
    }
  }
  const auto b = text.find(begin);
  const auto e = b == std::string::npos ? std::string::npos : text.find(end, b);
  std::string out;
  if (b != std::string::npos && e != std::string::npos)
    out = text.substr(0, b + begin.size()) + "\n" + section + text.substr(e);
  else
    out = begin + "\n" + section + end + "\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << out;
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

std::string now_string() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&t));
  return buf;
}

int run_parent(int argc, char** argv, const Options& o) {
  std::string command = "benchmark_cleaving";
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--note") {
      ++i;
      continue;
    }
    command += std::string(" ") + argv[i];
  }
  const std::string started = now_string(), load_start = load_average();

  // The cases: every .nrrd label volume of the folder, sorted by name.
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.data))
    if (e.is_regular_file() && e.path().extension() == ".nrrd") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Case> cases;
  for (const auto& f : files) {
    Case c;
    c.name = f.stem().string();
    c.path = f.string();
    if (!o.only.empty() && !o.only.count(c.name)) continue;
    LC::Label_image img;
    try {
      img = LC::read_label_image(c.path);
    } catch (const std::exception& e) {
      std::cerr << "benchmark_cleaving: skipping " << c.name << " (not a label image: " << e.what() << ")\n";
      continue;
    }
    if (img.voxel_type == "float" || img.voxel_type == "double") {
      std::cerr << "benchmark_cleaving: skipping " << c.name << " (float voxels: an indicator field)\n";
      continue;
    }
    const double step = std::min(img.spacing[0], std::min(img.spacing[1], img.spacing[2]));
    auto sized = [&](int factor) {
      Case k = c;
      const double h = factor * step;
      double cells = 1;
      for (int a = 0; a < 3; ++a)
        cells *= std::ceil(double(img.dims[std::size_t(a)]) * img.spacing[std::size_t(a)] / h * (1 - 1e-12));
      k.factor = factor;
      k.cell_size = h;
      k.estimated_tets = tets_per_cell * cells;
      k.repeats = o.repeat;
      return k;
    };
    if (o.modes.count("uniform")) {
      Case u = sized(1);
      for (int factor = 2; factor <= 3 && u.estimated_tets > o.max_tets; ++factor) u = sized(factor);
      if (u.factor == 3) cases.push_back(sized(2));  // the reference for the graded row's tet ratio
      cases.push_back(u);
    }
    if (o.modes.count("graded")) {
      Case g = sized(1);
      g.mode = "graded";
      cases.push_back(g);
    }
  }
  if (cases.empty()) {
    std::cerr << "benchmark_cleaving: no label volume to mesh in " << o.data << "\n";
    return 2;
  }
  if (!o.histograms.empty()) fs::create_directories(o.histograms);

  const std::string tmp_result =
      (fs::temp_directory_path() / ("benchmark_cleaving." + std::to_string(getpid()) + ".result")).string();
  std::vector<std::map<std::string, std::string>> rows;
  bool all_ok = true;
  for (const Case& c : cases) {
    std::cerr << "benchmark_cleaving: " << c.name << " " << c.mode << ": cell size " << c.cell_size << " (x"
              << c.factor << "), " << fmt(c.estimated_tets / 1e6, 1) << "M uniform lattice tets, " << c.repeats
              << " run(s)\n";
    auto r = run_case(argv[0], c, o, tmp_result);
    r["input"] = c.name;
    r["mode"] = c.mode;
    r["id"] = c.id();
    r["cell_factor"] = std::to_string(c.factor);
    if (r["cell_size"].empty()) r["cell_size"] = fmt_g(c.cell_size, 6);
    if (r["status"] != "ok") {
      all_ok = false;
      std::cerr << "benchmark_cleaving: " << c.name << ": " << r["status"] << "\n";
    } else {
      std::cerr << "benchmark_cleaving: " << c.id() << ": " << r["output_tets"] << " tets, median "
                << r["seconds_median"] << " s, peak RSS " << mb(r["peak_rss_bytes"]) << " MB, dihedral "
                << r["dihedral_min"] << " / " << r["dihedral_max"] << ", valid " << r["valid"] << "\n";
      if (r["valid"] != "yes") std::cerr << "benchmark_cleaving: " << c.name << ": checker: " << r["message"] << "\n";
      if (!o.histograms.empty()) {
        std::ofstream h(fs::path(o.histograms) / (c.id() + ".csv"));
        h.imbue(std::locale::classic());
        h << "bin_lo_degrees,bin_hi_degrees,count\n";
        std::stringstream s(r["histogram"]);
        for (int b = 0; b < 180; ++b) {
          std::uint64_t n = 0;
          s >> n;
          h << b << "," << (b + 1) << "," << n << "\n";
        }
      }
    }
    rows.push_back(std::move(r));
  }

  compare_graded_with_uniform(rows);
  {
    std::ofstream csv(o.out_csv);
    csv.imbue(std::locale::classic());
    bool first = true;
    for (const auto& col : csv_columns()) {
      csv << (first ? "" : ",") << col.second;
      first = false;
    }
    csv << "\n";
    for (const auto& r : rows) {
      first = true;
      for (const auto& col : csv_columns()) {
        csv << (first ? "" : ",") << csv_field(get(r, col.first));
        first = false;
      }
      csv << "\n";
    }
    if (!csv) {
      std::cerr << "benchmark_cleaving: cannot write " << o.out_csv << "\n";
      return 3;
    }
  }
  write_markdown(o.out_md, generated_markdown(rows, o, command, started, now_string(), load_start, load_average()));
  std::cerr << "benchmark_cleaving: wrote " << o.out_csv << " and " << o.out_md << "\n";
  return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  if (o.child) return run_child(o);
  try {
    return run_parent(argc, argv, o);
  } catch (const std::exception& e) {
    std::cerr << "benchmark_cleaving: " << e.what() << "\n";
    return 3;
  }
}
