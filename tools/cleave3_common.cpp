// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_common.h"

#include <algorithm>
#include <iomanip>
#include <iostream>

#include <sys/resource.h>
#include <unistd.h>

namespace cleave3 {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::size_t(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

std::map<std::int32_t, std::size_t> label_counts(const std::vector<std::int32_t>& labels) {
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

Progress_printer::Progress_printer(bool quiet)
    : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

void Progress_printer::operator()(const char* stage, double fraction) {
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

void Progress_printer::message(const std::string& s) {
  if (quiet_) return;
  finish();
  std::cerr << "cleave3: " << s << "\n";
}

void Progress_printer::finish() {
  if (tty_ && !stage_.empty()) std::cerr << "\n";
  stage_.clear();
}

}  // namespace cleave3
