// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// cleave3: command-line front end of Lattice Cleaving 3.
//
//   cleave3 INPUT -o OUTPUT.mesh [--cell-size H] [--alpha-short A]
//           [--alpha-long B] [--report REPORT.json]
//   cleave3 --check MESH.mesh [--json]
//
// Exit codes: 0 success / valid mesh, 1 invalid mesh (--check), 2 usage,
// input or output error.

#include "cleave3_meshing.h"
#include "cleave3_options.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/version.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <locale>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr int exit_valid = 0;
constexpr int exit_invalid = 1;
constexpr int exit_usage = 2;

const char* const usage_text =
    "Usage:\n"
    "  cleave3 INPUT -o OUTPUT.mesh [--cell-size H] [--alpha-short A] [--alpha-long B]\n"
    "          [--report REPORT.json]\n"
    "  cleave3 --check MESH.mesh [--json]\n"
    "  cleave3 --help | --version\n"
    "\n"
    "Meshing mode: INPUT is a label volume (NRRD .nrrd/.nhdr, raw or gzip). Writes a medit\n"
    "mesh whose tetrahedron references are the input labels.\n"
    "  -o, --output FILE   medit .mesh file to write (required)\n"
    "  --cell-size H       lattice cell size in the input's physical units (e.g. mm);\n"
    "                      default: the smallest voxel spacing\n"
    "  --alpha-short A     violation threshold on the short (diagonal) lattice edges, in (0, 0.5)\n"
    "  --alpha-long B      violation threshold on the long (axis) lattice edges, in (0, 0.5)\n"
    "  --report FILE       write a JSON report (sizes, dihedral angles, time, memory, materials)\n"
    "\n"
    "Check mode: reads a medit mesh (ours or CGAL Mesh_3's) and checks it: orientation with\n"
    "exact predicates, conformity, cracks, volumes, dihedral angles, interface triangles.\n"
    "  --check FILE        the mesh to check\n"
    "  --json              print the report as JSON instead of text\n"
    "  Exit code 0: valid; 1: invalid; 2: usage or read error.\n";

int usage_error(const std::string& message) {
  std::cerr << "cleave3: " << message << "\n\n" << usage_text;
  return exit_usage;
}

// Locale-independent, whole-token number parsing ("1e-3" yes, "1mm" no).
std::optional<double> parse_number(const std::string& s) {
  double v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto res = std::from_chars(b, e, v);
  if (s.empty() || res.ec != std::errc() || res.ptr != e || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool readable(const std::string& path, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *why = std::strerror(errno);
    return false;
  }
  return true;
}

int run_check(const std::string& path, bool json) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "cleave3: cannot open '" << path << "': " << std::strerror(errno) << "\n";
    return exit_usage;
  }
  CGAL::Cleaved_mesh_3<K> mesh;
  std::string error;
  if (!CGAL::IO::read_MEDIT(in, mesh, &error)) {
    std::cerr << "cleave3: cannot read '" << path << "': " << error << "\n";
    return exit_usage;
  }
  const auto report = CGAL::Lattice_cleaving_3::check_mesh(mesh);
  std::cout.imbue(std::locale::classic());
  if (json) {
    CGAL::Lattice_cleaving_3::write_report_json(std::cout, report);
  } else {
    std::cout << "File: " << path << "\n";
    CGAL::Lattice_cleaving_3::write_report_text(std::cout, report);
  }
  // A file without triangles is a plain volume mesh; if it lists triangles,
  // they must be right.
  const bool ok = report.valid() && (mesh.triangles.empty() || report.triangles_valid());
  return ok ? exit_valid : exit_invalid;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return usage_error("no arguments");

  Cleave3_options options;
  std::optional<std::string> check_path;
  bool json = false;
  std::vector<std::string> positional;
  bool meshing_flags = false;

  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size() ||
          (args[i + 1].size() > 1 && args[i + 1][0] == '-' && !parse_number(args[i + 1]))) {
        usage_error("option " + a + " needs a value");
        return false;
      }
      *out = args[++i];
      return true;
    };
    auto number = [&](std::optional<double>* out, bool alpha) {
      std::string text;
      if (!value(&text)) return false;
      const auto v = parse_number(text);
      if (!v) {
        usage_error("option " + a + ": '" + text + "' is not a number");
        return false;
      }
      if (alpha ? !(*v > 0 && *v < 0.5) : !(*v > 0)) {
        usage_error("option " + a + ": " + text + (alpha ? " is not in (0, 0.5)" : " must be positive"));
        return false;
      }
      *out = *v;
      meshing_flags = true;
      return true;
    };
    if (a == "--help" || a == "-h") {
      std::cout << usage_text;
      return exit_valid;
    } else if (a == "--version") {
      std::cout << "cleave3 (Lattice Cleaving 3) " << LC3_VERSION_STRING << "\n";
      return exit_valid;
    } else if (a == "--check") {
      std::string p;
      if (!value(&p)) return exit_usage;
      if (check_path) return usage_error("--check given twice");
      check_path = p;
    } else if (a == "--json") {
      json = true;
    } else if (a == "-o" || a == "--output") {
      if (!options.output.empty()) return usage_error(a + " given twice");
      if (!value(&options.output)) return exit_usage;
      meshing_flags = true;
    } else if (a == "--report") {
      if (!value(&options.report)) return exit_usage;
      meshing_flags = true;
    } else if (a == "--cell-size") {
      if (!number(&options.cell_size, false)) return exit_usage;
    } else if (a == "--alpha-short") {
      if (!number(&options.alpha_short, true)) return exit_usage;
    } else if (a == "--alpha-long") {
      if (!number(&options.alpha_long, true)) return exit_usage;
    } else if (a.size() > 1 && a[0] == '-') {
      return usage_error("unknown option '" + a + "'");
    } else {
      positional.push_back(a);
    }
  }

  if (check_path) {
    if (meshing_flags || !positional.empty())
      return usage_error("--check takes one mesh file and only --json");
    return run_check(*check_path, json);
  }
  if (json) return usage_error("--json only goes with --check");
  if (positional.empty()) return usage_error("no input file");
  if (positional.size() > 1) return usage_error("more than one input file ('" + positional[1] + "')");
  if (options.output.empty()) return usage_error("no output file (-o OUTPUT.mesh)");
  options.input = positional[0];
  std::string why;
  if (!readable(options.input, &why)) {
    std::cerr << "cleave3: cannot open input '" << options.input << "': " << why << "\n";
    return exit_usage;
  }
  return run_meshing(options);
}
