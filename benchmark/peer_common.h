// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Small helpers shared by the benchmark programs (benchmark/peers.cpp,
// mesh_report, fem_compare, mesh_accuracy): peak RSS, wall clock, "key
// value" result files, the benchmark's label image conventions. Standard
// library only, so it costs nothing to include; the Mesh_3 setup is in
// peer_mesh_3.h.

#ifndef LC3_BENCHMARK_PEER_COMMON_H
#define LC3_BENCHMARK_PEER_COMMON_H

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <locale>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>

namespace lc3_bench {

/// Peak resident set size of this process so far (VmHWM), bytes.
inline std::size_t peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::size_t(std::strtoull(line.c_str() + 6, nullptr, 10)) * 1024;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::size_t(u.ru_maxrss) * 1024;
}

/// User + system CPU seconds of this process so far (all its threads).
inline double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

inline double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline std::string num(double x, int precision = 6) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(precision) << x;
  return s.str();
}

/// Command line as --key value pairs (and bare --flags, value "1").
struct Args {
  std::map<std::string, std::string> kv;
  Args(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a.rfind("--", 0) != 0) {
        std::cerr << "unexpected argument " << a << "\n";
        std::exit(2);
      }
      a = a.substr(2);
      if (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
        kv[a] = argv[++i];
      else
        kv[a] = "1";
    }
  }
  bool has(const std::string& k) const { return kv.count(k) > 0; }
  std::string str(const std::string& k, const std::string& def = "") const {
    auto it = kv.find(k);
    return it == kv.end() ? def : it->second;
  }
  double real(const std::string& k, double def) const { return has(k) ? std::atof(str(k).c_str()) : def; }
  std::string need(const std::string& k) const {
    if (!has(k)) {
      std::cerr << "missing --" << k << "\n";
      std::exit(2);
    }
    return str(k);
  }
};

/// Writes "key value" lines (appends: several programs may add to one file).
inline void append_result(const std::string& path,
                          const std::vector<std::pair<std::string, std::string>>& r) {
  std::ofstream out(path, std::ios::app);
  out.imbue(std::locale::classic());
  for (const auto& [k, v] : r) out << k << " " << v << "\n";
  for (const auto& [k, v] : r) std::cerr << "  " << k << " = " << v << "\n";
}

/// Conductivity of a material in the FEM comparison: 1..10, deterministic.
inline double conductivity(int label) { return 1.0 + double((label * 7) % 10); }

}  // namespace lc3_bench

#endif  // LC3_BENCHMARK_PEER_COMMON_H
