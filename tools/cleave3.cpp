// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// cleave3: command-line front end of Lattice Cleaving 3.
//
//   cleave3 INPUT -o OUTPUT [options]            label volume
//   cleave3 -I F1 F2 ... -o OUTPUT [options]     one indicator volume per material
//   cleave3 --info INPUT... | --info -I F1 F2 ...
//   cleave3 --check MESH.mesh [--json]
//
// Exit codes: 0 success / valid mesh, 1 invalid mesh (or a warning with
// --strict), 2 usage, input or output error (one line on stderr, prefixed
// "cleave3: ").

#include "cleave3_check.h"
#include "cleave3_common.h"
#include "cleave3_info.h"
#include "cleave3_meshing.h"
#include "cleave3_options.h"
#include "cleave3_outputs.h"

#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/version.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

using cleave3::exit_usage;
using cleave3::exit_valid;

const char* const usage_text =
    "Usage:\n"
    "  cleave3 INPUT -o OUTPUT [-o OUTPUT2 ...] [options]\n"
    "  cleave3 -I F1 F2 [F3 ...] -o OUTPUT [options]\n"
    "  cleave3 --info INPUT [INPUT2 ...]      cleave3 --info -I F1 F2 ...\n"
    "  cleave3 --check MESH.mesh [--json] [--open-boundary] [--threads N]\n"
    "  cleave3 --help | --version\n"
    "\n"
    "Meshing mode: INPUT is a label volume (NRRD .nrrd/.nhdr, NIfTI-1 .nii/.nii.gz, INRIMAGE\n"
    ".inr/.inr.gz, MetaImage .mha/.mhd, VTK legacy structured points .vtk; 8/16/32-bit integer\n"
    "labels); every distinct label is a material. With -I, each file is the indicator function\n"
    "of one material (same voxel grid; any voxel type); material i (1..n, in the order given)\n"
    "is where volume i is largest (trilinear interpolation between voxel centres).\n"
    "  -o, --output FILE   mesh file to write, format by extension (can be repeated):\n"
    "                        .mesh  medit ASCII (tetrahedron ref = material label)\n"
    "                        .meshb medit binary (libMeshb version 3), same content\n"
    "                        .vtu   VTK XML, cell data \"material\" (binary)\n"
    "                        .vtm   VTK multiblock: STEM_tetrahedra.vtu and STEM_interfaces.vtu\n"
    "                               (interface triangles, cell data \"materials\" a b)\n"
    "                        .msh   Gmsh 4.1 (binary), a physical group per material and per\n"
    "                               interface\n"
    "                        .node/.ele  TetGen (both files written; region attribute = material)\n"
    "  --ascii             write .vtu, .vtm and .msh as text (default: binary; .mesh is always\n"
    "                      text and .meshb always binary)\n"
    "  --vtu-compression C binary VTU data: none (default: raw), zlib (compressed, several\n"
    "                      times smaller, slower to write) or zlib-fast (zlib container, only\n"
    "                      points and materials compressed: half the ASCII size, nearly as\n"
    "                      fast as none)\n"
    "  -I F1 F2 ...        indicator volumes (instead of INPUT), at least two\n"
    "  --surfaces DIR      write the interface surfaces into DIR, one OFF file per material pair:\n"
    "                      surface_A_B.off (A < B), surface_A_outside.off on the domain boundary\n"
    "  --cell-size H       the finest lattice cell in the input's physical units (e.g. mm);\n"
    "  --min-cell-size H   same as --cell-size\n"
    "                      default: the smallest voxel spacing\n"
    "  --uniform           no grading: the whole box at the finest cell size\n"
    "  --label-indicators K  label volumes: how labels become indicator functions:\n"
    "                      faithful (default: the mesh keeps the voxels' volume and place,\n"
    "                      one-voxel sheets included), bspline1, bspline2 (the former\n"
    "                      default: smoother interfaces, thin structures shrink), bspline3\n"
    "  --max-cell-size S   graded meshes: the coarsest cell (physical units); default: no cap\n"
    "  --grading-rate R    graded meshes: cells may grow as cell_size + R x distance to the\n"
    "                      nearest interface cell (default 1)\n"
    "  --feature-scale F   graded meshes: interface cells of local feature size / F (default 1)\n"
    "  --max-tetrahedra N  graded meshes: the finest cell grows until the mesh is predicted to\n"
    "                      have at most about N tetrahedra; 0: no budget. Default 2000000,\n"
    "                      unless --cell-size is given (then no budget)\n"
    "  --no-thin-label-floors  under the budget, one interface floor for every label; by\n"
    "                      default thin labels keep finer interface cells, chosen from their\n"
    "                      mean thickness to lift the worst label's accuracy (doc/grading.md)\n"
    "  --sizing-field F    graded meshes: a scalar volume of maximum cell sizes (physical units)\n"
    "  --alpha-short A     violation threshold on the short (diagonal) lattice edges, in (0, 0.5)\n"
    "  --alpha-long B      violation threshold on the long (axis) lattice edges, in (0, 0.5)\n"
    "  --strip LABELS      remove these materials after meshing (comma list, e.g. 0 or 0,5);\n"
    "                      their interfaces with the kept materials become boundary triangles\n"
    "  --improve           quality pass after cleaving: raises the worst dihedral angles by\n"
    "                      vertex smoothing that keeps labels and interface triangles\n"
    "                      (interface vertices slide on their interface, volumes kept to 0.3%)\n"
    "  --no-sliver-pass    graded meshes: skip the default sliver pass (vertex moves on the\n"
    "                      tetrahedra with an angle below 8 or above 168 degrees)\n"
    "  --threads N         number of threads for every stage, the checker and the writers\n"
    "                      included (default: all hardware threads); the mesh, the report\n"
    "                      and the files do not depend on it (also with --check)\n"
    "  --report FILE       write a JSON report (sizes, dihedral angles, time, memory, materials)\n"
    "  --histogram FILE    write the dihedral-angle histogram (180 one-degree bins) as CSV\n"
    "  --plot FILE         plot that histogram as PNG (needs python3 with matplotlib)\n"
    "  -q, --quiet         no progress and no summary; errors and warnings only\n"
    "  --strict            exit code 1 after any warning: a label lost by the mesh or whose mesh\n"
    "                      volume is off its voxel volume by more than 10%, or a reader's warning\n"
    "                      (ignored axis flips, ...); the files are still written\n"
    "\n"
    "Info mode: prints dims, spacing, origin, voxel type, and the labels with their voxel\n"
    "counts (label volumes) or the value range (scalar volumes; with -I also the argmax counts).\n"
    "\n"
    "Check mode: reads a medit mesh (.mesh or binary .meshb; ours or CGAL Mesh_3's) and checks it:\n"
    "orientation with exact predicates, conformity, cracks, volumes, dihedral angles, interface\n"
    "triangles.\n"
    "  --check FILE        the mesh to check\n"
    "  --json              print the report as JSON instead of text\n"
    "  --open-boundary     accept a boundary off the box where boundary triangles close it\n"
    "                      (meshes written with --strip)\n"
    "\n"
    "Exit codes: 0 success / valid mesh; 1 invalid mesh (or a warning with --strict); 2 usage,\n"
    "input or output error.\n"
    "\n"
    "Examples:\n"
    "  cleave3 labels.nii.gz -o labels.mesh\n"
    "  cleave3 labels.nrrd -o head.vtu -o head.msh --cell-size 2 --report head.json\n"
    "  cleave3 labels.nrrd -o head.meshb -o head.vtm --ascii\n"
    "  cleave3 labels.nrrd -o organs.mesh --strip 0 --surfaces organs_surfaces/\n"
    "  cleave3 -I c1.nii.gz c2.nii.gz c3.nii.gz -o tissues.node --threads 2 --quiet\n"
    "  cleave3 labels.mha -o labels.mesh --histogram angles.csv --plot angles.png\n"
    "  cleave3 --info labels.vtk\n"
    "  cleave3 --check labels.mesh\n";

int usage_error(const std::string& message) {
  std::cerr << "cleave3: " << message << " (see cleave3 --help)\n";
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

// "0,5,17" -> {0, 5, 17}; false on anything else.
bool parse_labels(const std::string& text, std::vector<std::int32_t>* out) {
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    std::int32_t v = 0;
    const char* b = item.data();
    const char* e = item.data() + item.size();
    const auto res = std::from_chars(b, e, v);
    if (item.empty() || res.ec != std::errc() || res.ptr != e) return false;
    out->push_back(v);
    pos = comma + 1;
  }
  return !out->empty();
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << "cleave3: no arguments\n\n" << usage_text;
    return exit_usage;
  }

  Cleave3_options options;
  std::optional<std::string> check_path;
  bool json = false, info = false, have_indicators = false, open_boundary = false;
  std::vector<std::string> positional;
  bool meshing_flags = false;  // flags of a meshing run (--threads aside: check mode takes it too)
  bool threads_given = false;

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
    auto path_option = [&](std::string* out) {
      if (!out->empty()) {
        usage_error(a + " given twice");
        return false;
      }
      if (!value(out)) return false;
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
    } else if (a == "--open-boundary") {
      open_boundary = true;
    } else if (a == "--info") {
      info = true;
    } else if (a == "-I" || a == "--indicators") {
      if (have_indicators) return usage_error(a + " given twice");
      have_indicators = true;
      while (i + 1 < args.size() && !(args[i + 1].size() > 1 && args[i + 1][0] == '-'))
        options.indicators.push_back(args[++i]);
      if (options.indicators.empty()) return usage_error("option " + a + " needs one file per material");
    } else if (a == "-o" || a == "--output") {
      std::string o;
      if (!value(&o)) return exit_usage;
      if (cleave3::output_format(o) == Cleave3_format::unknown)
        return usage_error("unknown output format '" + o +
                           "' (use .mesh, .meshb, .vtu, .vtm, .msh, .node or .ele; --surfaces DIR for OFF "
                           "surfaces)");
      options.outputs.push_back(o);
      meshing_flags = true;
    } else if (a == "--ascii") {
      options.output_options.ascii = true;
      meshing_flags = true;
    } else if (a == "--vtu-compression") {
      std::string c;
      if (!value(&c)) return exit_usage;
      if (c == "zlib")
        options.output_options.vtu_binary = CGAL::IO::VTU_encoding::zlib;
      else if (c == "zlib-fast")
        options.output_options.vtu_binary = CGAL::IO::VTU_encoding::zlib_fast;
      else if (c == "none")
        options.output_options.vtu_binary = CGAL::IO::VTU_encoding::raw;
      else
        return usage_error("option --vtu-compression: '" + c + "' is not none, zlib or zlib-fast");
      meshing_flags = true;
    } else if (a == "--surfaces") {
      if (!path_option(&options.surfaces)) return exit_usage;
    } else if (a == "--report") {
      if (!path_option(&options.report)) return exit_usage;
    } else if (a == "--histogram") {
      if (!path_option(&options.histogram)) return exit_usage;
    } else if (a == "--plot") {
      if (!path_option(&options.plot)) return exit_usage;
    } else if (a == "--strip") {
      std::string text;
      if (!value(&text)) return exit_usage;
      if (!parse_labels(text, &options.strip) ||
          std::find(options.strip.begin(), options.strip.end(), -1) != options.strip.end())
        return usage_error("option --strip: '" + text + "' is not a comma-separated list of material labels");
      meshing_flags = true;
    } else if (a == "--threads") {
      std::string text;
      if (!value(&text)) return exit_usage;
      unsigned n = 0;
      const auto res = std::from_chars(text.data(), text.data() + text.size(), n);
      if (res.ec != std::errc() || res.ptr != text.data() + text.size() || n < 1 || n > 1024)
        return usage_error("option --threads: '" + text + "' is not a number of threads in [1, 1024]");
      options.threads = n;
      threads_given = true;
    } else if (a == "-q" || a == "--quiet") {
      options.quiet = true;
    } else if (a == "--strict") {
      options.strict = true;
      meshing_flags = true;
    } else if (a == "--improve") {
      options.improve = true;
      meshing_flags = true;
    } else if (a == "--no-sliver-pass") {
      options.sliver_pass = false;
      meshing_flags = true;
    } else if (a == "--cell-size" || a == "--min-cell-size") {
      if (!number(&options.cell_size, false)) return exit_usage;
    } else if (a == "--alpha-short") {
      if (!number(&options.alpha_short, true)) return exit_usage;
    } else if (a == "--alpha-long") {
      if (!number(&options.alpha_long, true)) return exit_usage;
    } else if (a == "--uniform") {
      options.uniform = true;
    } else if (a == "--thin-label-floors" || a == "--no-thin-label-floors") {
      // --thin-label-floors, the default, is still accepted.
      options.thin_label_floors = a == "--thin-label-floors";
      meshing_flags = true;
    } else if (a == "--label-indicators") {
      if (!value(&options.label_indicators)) return exit_usage;
      try {
        CGAL::Lattice_cleaving_3::label_indicators_from_string(options.label_indicators);
      } catch (const std::invalid_argument& e) {
        return usage_error(std::string("option --label-indicators: ") + e.what());
      }
      meshing_flags = true;
    } else if (a == "--max-cell-size") {
      if (!number(&options.max_cell_size, false)) return exit_usage;
    } else if (a == "--grading-rate") {
      if (!number(&options.grading_rate, false)) return exit_usage;
    } else if (a == "--feature-scale") {
      if (!number(&options.feature_scale, false)) return exit_usage;
    } else if (a == "--max-tetrahedra") {
      std::string text;
      if (!value(&text)) return exit_usage;
      long long n = -1;
      const auto res = std::from_chars(text.data(), text.data() + text.size(), n);
      if (res.ec != std::errc() || res.ptr != text.data() + text.size() || n < 0)
        return usage_error("option --max-tetrahedra: '" + text + "' is not a number of tetrahedra >= 0");
      options.max_tetrahedra = n;
      meshing_flags = true;
    } else if (a == "--sizing-field") {
      if (!value(&options.sizing_field)) return exit_usage;
      meshing_flags = true;
    } else if (a.size() > 1 && a[0] == '-') {
      return usage_error("unknown option '" + a + "'");
    } else {
      positional.push_back(a);
    }
  }

  if (check_path) {
    if (meshing_flags || info || have_indicators || !positional.empty())
      return usage_error("--check takes one mesh file and only --json, --open-boundary and --threads");
    return run_check(*check_path, json, open_boundary, options.threads);
  }
  if (json) return usage_error("--json only goes with --check");
  if (open_boundary) return usage_error("--open-boundary only goes with --check");
  if (info) {
    if (meshing_flags || threads_given)
      return usage_error("--info takes input files only (INPUT... or -I F1 F2 ...)");
    if (have_indicators && !positional.empty())
      return usage_error("--info: give either INPUT files or -I, not both");
    if (!have_indicators && positional.empty()) return usage_error("--info needs an input file");
    return run_info(have_indicators ? options.indicators : positional, have_indicators);
  }
  if (have_indicators && !options.label_indicators.empty())
    return usage_error("--label-indicators applies to label volumes, not to indicator volumes given with -I");
  if (have_indicators && !positional.empty())
    return usage_error("give either a label volume INPUT or indicator volumes with -I, not both ('" +
                       positional[0] + "')");
  if (!have_indicators && positional.empty()) return usage_error("no input file");
  if (positional.size() > 1) return usage_error("more than one input file ('" + positional[1] + "')");
  if (options.outputs.empty() && options.surfaces.empty())
    return usage_error("no output file (-o OUTPUT.mesh|.meshb|.vtu|.vtm|.msh|.node, or --surfaces DIR)");
  std::set<std::string> seen;
  for (const auto& o : options.outputs)
    for (const auto& f : cleave3::output_files(o))
      if (!seen.insert(f).second) return usage_error("output file '" + f + "' given twice");
  if (!positional.empty()) options.input = positional[0];
  for (const std::string& in : have_indicators ? options.indicators : positional) {
    std::string why;
    if (!readable(in, &why)) {
      std::cerr << "cleave3: cannot open input '" << in << "': " << why << "\n";
      return exit_usage;
    }
  }
  return run_meshing(options);
}
