// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_plot.h"

#include "cleave3_common.h"

#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <locale>
#include <memory>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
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

void write_histogram_csv(std::ostream& os, const CGAL::Lattice_cleaving_3::Dihedral_angle_histogram& h) {
  os.imbue(std::locale::classic());
  os << "bin_start_degrees,bin_end_degrees,count\n";
  for (std::size_t b = 0; b < CGAL::Lattice_cleaving_3::Dihedral_angle_histogram::number_of_bins; ++b)
    os << b << "," << b + 1 << "," << h[b] << "\n";
}

namespace {

std::string python_executable() {
  const char* env = std::getenv("CLEAVE3_PYTHON");
  return env && *env ? std::string(env) : std::string(LC3_PYTHON_EXECUTABLE);
}

/// The plotting script: next to an installed cleave3
/// (`<prefix>/share/LatticeCleaving3/`), else in the source tree.
std::string plot_script() {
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
int run_python(const std::vector<std::string>& args, std::string* last_line) {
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

}  // namespace

void check_plotting_works(const std::string& plot) {
  std::string line;
  const std::string script = plot_script();
  const int rc = run_python({"-c", "import matplotlib"}, &line);
  if (rc == 127 || rc == 128) throw Error("--plot " + plot + ": " + line);
  if (rc != 0)
    throw Error("--plot " + plot + ": matplotlib is not available for " + python_executable() +
                " (Debian: apt-get install python3-matplotlib): " + line);
  (void)script;
}

std::unique_ptr<CGAL::Lattice_cleaving_3::IO::Temporary_file> render_plot(
    const std::string& plot, const CGAL::Lattice_cleaving_3::Dihedral_angle_histogram& h,
    const std::string& title) {
  using CGAL::Lattice_cleaving_3::IO::Temporary_file;
  const Temporary_file csv(plot + ".csv");
  auto png = std::make_unique<Temporary_file>(plot);
  {
    std::ofstream out(csv.path());
    write_histogram_csv(out, h);
    if (!out) throw Error("--plot: cannot write the temporary file '" + csv.path() + "'");
  }
  std::string line;
  const int rc = run_python({plot_script(), csv.path(), png->path(), title}, &line);
  if (rc != 0) throw Error("--plot " + plot + ": the plotting script failed: " + line);
  return png;
}

}  // namespace cleave3
