// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// What every part of cleave3 shares: the mesh type, the user-facing error
// type, one-line messages, progress on stderr, exit codes.

#ifndef LC3_TOOLS_CLEAVE3_COMMON_H
#define LC3_TOOLS_CLEAVE3_COMMON_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cleave3 {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<Kernel>;

constexpr int exit_valid = 0;    ///< success / valid mesh
constexpr int exit_invalid = 1;  ///< the mesh fails the checker
constexpr int exit_usage = 2;    ///< usage, input or output error

/// Error raised by cleave3 itself, already worded for the user.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One line: newlines and tabs of nested messages become spaces.
std::string one_line(std::string s);

/// Peak resident set size of this process.
std::size_t peak_rss_bytes();

/// Labels of a label image, with voxel counts.
std::map<std::int32_t, std::size_t> label_counts(const std::vector<std::int32_t>& labels);

/// Progress on stderr: a rewritten line on a terminal, one line per stage
/// otherwise (logs stay short). Silent with --quiet.
class Progress_printer {
 public:
  explicit Progress_printer(bool quiet);
  void operator()(const char* stage, double fraction);
  void message(const std::string& s);
  void finish();

 private:
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::string stage_;
  int last_ = -1;
};

}  // namespace cleave3

#endif  // LC3_TOOLS_CLEAVE3_COMMON_H
