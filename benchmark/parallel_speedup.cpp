// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// parallel_speedup (issue #14): the whole make_cleaved_mesh_3 call and each
// of its stages at several thread counts, on label volumes at the default
// criteria, in one run. Every mesh is written as medit into memory and
// hashed: the run fails (exit 1) when the bytes depend on the thread count.
//
//   parallel_speedup --data DIR --volumes a,b,c [--threads 1,2] [--repeat 3]
//                    [--out-md FILE] [--out-csv FILE]
//
// Per stage it reports the median seconds at each thread count, the
// speed-up against the first count, and the serial fraction implied by
// Amdahl's law at the second count p: f = (p T_p / T_1 - 1) / (p - 1),
// clamped to [0, 1]. The whole call's serial fraction is the time-weighted
// sum of the stages' (doc/parallel.md explains the model and its limits).

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include "peer_common.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/resource.h>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
namespace LC = CGAL::Lattice_cleaving_3;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const std::vector<std::string> stage_names = {"sizing field", "budget search", "octree",    "labels",
                                              "band",         "interfaces",    "snap-warp", "output",
                                              "sliver pass",  "whole call"};

std::vector<double> stage_seconds(const LC::Cleaving_statistics& s) {
  return {s.seconds_sizing,    s.seconds_budget,  s.seconds_grading - s.seconds_budget,
          s.seconds_labels,    s.seconds_band,    s.seconds_interfaces,
          s.seconds_snap_warp, s.seconds_stencil, s.seconds_quality_pass,
          s.seconds_total};
}

struct Options {
  std::string data, out_md, out_csv;
  std::vector<std::string> volumes;
  std::vector<unsigned> threads{1, 2};
  int repeat = 3;
};

/// The command line (lc3_bench::Args: --key value); an unknown option or
/// a missing one is an error.
Options parse(int argc, char** argv) {
  const lc3_bench::Args args(argc, argv);
  for (const auto& kv : args.kv)
    if (kv.first != "data" && kv.first != "volumes" && kv.first != "threads" && kv.first != "repeat" &&
        kv.first != "out-md" && kv.first != "out-csv")
      throw std::invalid_argument("unknown option --" + kv.first);
  Options o;
  o.data = args.str("data");
  o.volumes = split(args.str("volumes"));
  if (args.has("repeat")) o.repeat = std::max(1, std::atoi(args.str("repeat").c_str()));
  o.out_md = args.str("out-md");
  o.out_csv = args.str("out-csv");
  if (args.has("threads")) {
    o.threads.clear();
    for (const auto& t : split(args.str("threads"))) o.threads.push_back(unsigned(std::stoul(t)));
  }
  if (o.data.empty() || o.volumes.empty() || o.threads.size() < 2)
    throw std::invalid_argument(
        "usage: parallel_speedup --data DIR --volumes a,b [--threads 1,2] [--repeat N] [--out-md F] "
        "[--out-csv F]");
  return o;
}

struct Volume_result {
  std::string name;
  std::size_t tets = 0;
  bool identical = true;
  // seconds[thread index][stage] = median
  std::vector<std::vector<double>> seconds;
};

Volume_result measure(const Options& o, const std::string& name) {
  const LC::Label_image image = LC::read_label_image(o.data + "/" + name + ".nrrd");
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  const CGAL::Cleaving_criteria_3<K> criteria;
  Volume_result r;
  r.name = name;
  std::uint64_t first_hash = 0;
  for (std::size_t ti = 0; ti < o.threads.size(); ++ti) {
    std::vector<std::vector<double>> runs(stage_names.size());
    for (int rep = 0; rep < o.repeat; ++rep) {
      LC::Cleaving_statistics stats;
      const CGAL::Cleaved_mesh_3<K> mesh = CGAL::make_cleaved_mesh_3(
          domain, criteria, CGAL::parameters::threads = o.threads[ti], CGAL::parameters::statistics = &stats);
      const std::vector<double> s = stage_seconds(stats);
      for (std::size_t k = 0; k < s.size(); ++k) runs[k].push_back(s[k]);
      std::ostringstream bytes;
      CGAL::IO::write_MEDIT(bytes, mesh);
      const std::uint64_t h = fnv1a(bytes.str());
      if (ti == 0 && rep == 0) first_hash = h, r.tets = mesh.tetrahedra.size();
      if (h != first_hash) r.identical = false;
      std::cerr << name << " threads " << o.threads[ti] << " run " << rep + 1 << ": " << stats.seconds_total
                << " s, " << mesh.tetrahedra.size() << " tets, hash " << std::hex << h << std::dec << "\n";
    }
    std::vector<double> med;
    for (const auto& v : runs) med.push_back(median(v));
    r.seconds.push_back(med);
  }
  return r;
}

/// Amdahl's serial fraction from T1 and Tp at p threads, clamped to [0, 1].
double serial_fraction(double t1, double tp, unsigned p) {
  if (!(t1 > 0) || p < 2) return 1;
  return std::clamp((p * tp / t1 - 1) / (p - 1), 0.0, 1.0);
}

void write_markdown(std::ostream& os, const Options& o, const std::vector<Volume_result>& results) {
  const unsigned p = o.threads[1];
  os << "Median of " << o.repeat
     << " runs per thread count; `make_cleaved_mesh_3` at the default criteria.\n\n";
  for (const auto& r : results) {
    os << "**" << r.name << "** (" << r.tets << " tets; bytes identical for threads "
       << (r.identical ? "" : "NOT ") << "{";
    for (std::size_t i = 0; i < o.threads.size(); ++i) os << (i ? ", " : "") << o.threads[i];
    os << "})\n\n| stage |";
    for (unsigned t : o.threads) os << " s at " << t << " |";
    os << " speed-up at " << p << " | share at " << o.threads[0] << " | serial fraction |\n|---|";
    for (std::size_t i = 0; i < o.threads.size(); ++i) os << "---|";
    os << "---|---|---|\n";
    const double total = r.seconds[0].back();
    double weighted_serial = 0;
    for (std::size_t k = 0; k < stage_names.size(); ++k) {
      const double t1 = r.seconds[0][k], tp = r.seconds[1][k];
      const bool whole = k + 1 == stage_names.size();
      const double f = whole ? weighted_serial / std::max(total, 1e-12) : serial_fraction(t1, tp, p);
      if (!whole) weighted_serial += f * t1;
      os << "| " << stage_names[k] << " |" << std::fixed << std::setprecision(3);
      for (const auto& s : r.seconds) os << " " << s[k] << " |";
      os << std::setprecision(2) << " " << (tp > 0 ? t1 / tp : 0) << "x | " << std::setprecision(1)
         << 100 * t1 / std::max(total, 1e-12) << "% | " << 100 * f << "% |\n";
      os.unsetf(std::ios::fixed);
    }
    os << "\n";
  }
  // The whole call per volume, the targets, and Amdahl's prediction.
  os << "| volume | tets | s at " << o.threads[0] << " | s at " << p << " | speed-up | serial fraction | "
     << "predicted at 16 / 32 / 64 cores | bytes identical |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    const double t1 = r.seconds[0].back(), tp = r.seconds[1].back();
    double weighted = 0;
    for (std::size_t k = 0; k + 1 < stage_names.size(); ++k)
      weighted += serial_fraction(r.seconds[0][k], r.seconds[1][k], p) * r.seconds[0][k];
    const double f = weighted / std::max(t1, 1e-12);
    auto amdahl = [f](double cores) { return 1 / (f + (1 - f) / cores); };
    os << "| " << r.name << " | " << r.tets << " | " << std::fixed << std::setprecision(2) << t1 << " | "
       << tp << " | " << (tp > 0 ? t1 / tp : 0) << "x | " << std::setprecision(1) << 100 * f << "% | "
       << amdahl(16) << " / " << amdahl(32) << " / " << amdahl(64) << " | "
       << (r.identical ? "yes" : "**no**") << " |\n";
    os.unsetf(std::ios::fixed);
  }
  os << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::vector<Volume_result> results;
    for (const auto& v : o.volumes) results.push_back(measure(o, v));
    std::ostringstream md;
    write_markdown(md, o, results);
    std::cout << md.str();
    if (!o.out_md.empty()) std::ofstream(o.out_md) << md.str();
    if (!o.out_csv.empty()) {
      std::ofstream csv(o.out_csv);
      csv << "volume,tets,identical,threads";
      for (const auto& s : stage_names) csv << "," << s;
      csv << "\n";
      for (const auto& r : results)
        for (std::size_t ti = 0; ti < o.threads.size(); ++ti) {
          csv << r.name << "," << r.tets << "," << r.identical << "," << o.threads[ti];
          for (double s : r.seconds[ti]) csv << "," << s;
          csv << "\n";
        }
    }
    for (const auto& r : results)
      if (!r.identical) {
        std::cerr << "parallel_speedup: the mesh of " << r.name << " depends on the thread count\n";
        return 1;
      }
  } catch (const std::exception& e) {
    std::cerr << "parallel_speedup: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
