// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// indicator_accuracy: how faithfully meshes of label images reproduce the
// labels, per indicator construction of Labeled_image_cleaving_domain_3
// (issue 10). For every input, indicator choice and cell size (a multiple
// of the smallest voxel spacing) it meshes the image with the default
// criteria (graded, or uniform with --uniform) and measures, per label,
// volume error and Dice with label_accuracy() (8 octant samples per voxel).
//
//   indicator_accuracy [--indicators faithful,bspline2,...] [--cells 1,2]
//                      [--uniform | --feature-scale F] [--threads N] [--csv FILE] INPUT...
//
// --feature-scale F: graded, with the data's sizing field divided by F (a
// large F, e.g. 1e6, puts every interface in cells of the finest size, the
// cell given by --cells: the accuracy of the uniform lattice at that cell
// without its memory); the mode column then reads "graded-fsF".
//
// INPUT: a label volume (any format of read_label_image) or phantom:NAME
// (test/label_phantoms.h: axis_sheet, oblique_sheet, tube, speck, cube3,
// edge_contact). An indicator choice is a name of Label_indicators,
// optionally with a sharpness for faithful: "faithful:8".
//
// stdout: one summary line per run (labels of >= 1000 voxels: largest
// |volume error|, smallest Dice; lost labels of any size; labelling time).
// --csv: one line per label and run (appended; header written if new).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/label_accuracy.h>
#include <CGAL/Lattice_cleaving_3/quality.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include "../test/label_phantoms.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_image_cleaving_domain_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;

struct Indicator_choice {
  std::string name;  // as given
  LC::Label_indicators kind = LC::Label_indicators::faithful;
  double sharpness = Domain::default_sharpness;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

Indicator_choice parse_choice(const std::string& s) {
  Indicator_choice c;
  c.name = s;
  const std::size_t colon = s.find(':');
  c.kind = LC::label_indicators_from_string(s.substr(0, colon));
  if (colon != std::string::npos) c.sharpness = std::stod(s.substr(colon + 1));
  return c;
}

LC::Label_image load(const std::string& input) {
  if (input.rfind("phantom:", 0) == 0) return lc3_phantoms::phantom(input.substr(8));
  return LC::read_label_image(input);
}

std::string label_name(const std::string& input) {
  if (input.rfind("phantom:", 0) == 0) return input;
  std::string stem = std::filesystem::path(input).filename().string();
  for (const char* ext : {".nii.gz", ".nrrd", ".nii", ".mha", ".inr.gz", ".inr", ".vtk"}) {
    const std::string e(ext);
    if (stem.size() > e.size() && stem.compare(stem.size() - e.size(), e.size(), e) == 0) {
      stem.resize(stem.size() - e.size());
      break;
    }
  }
  return stem;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Indicator_choice> choices;
  std::vector<double> cells{1.0};
  std::vector<std::string> inputs;
  bool uniform = false;
  std::string feature_scale;  // as given; empty: the default
  unsigned threads = 0;
  std::string csv;
  try {
    for (int a = 1; a < argc; ++a) {
      const std::string arg = argv[a];
      auto value = [&]() -> std::string {
        if (a + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
        return argv[++a];
      };
      if (arg == "--indicators")
        for (const auto& s : split(value())) choices.push_back(parse_choice(s));
      else if (arg == "--cells") {
        cells.clear();
        for (const auto& s : split(value())) cells.push_back(std::stod(s));
      } else if (arg == "--uniform")
        uniform = true;
      else if (arg == "--feature-scale")
        feature_scale = value();
      else if (arg == "--threads")
        threads = unsigned(std::stoul(value()));
      else if (arg == "--csv")
        csv = value();
      else if (!arg.empty() && arg[0] == '-')
        throw std::invalid_argument("unknown option " + arg);
      else
        inputs.push_back(arg);
    }
    if (inputs.empty()) throw std::invalid_argument("no input (a label volume or phantom:NAME)");
    if (choices.empty()) choices = {parse_choice("faithful"), parse_choice("bspline2")};
    if (uniform && !feature_scale.empty()) throw std::invalid_argument("--feature-scale needs the graded mode");
  } catch (const std::exception& e) {
    std::cerr << "indicator_accuracy: " << e.what() << "\n";
    return 2;
  }

  std::ofstream csv_out;
  if (!csv.empty()) {
    const bool fresh = !std::filesystem::exists(csv);
    csv_out.open(csv, std::ios::app);
    if (fresh)
      csv_out << "input,indicators,cell_voxels,grading,label,voxels,voxel_volume,mesh_volume,volume_error,dice,"
                 "tetrahedra\n";
  }
  std::printf("%-28s %-12s %5s %8s %10s %22s %16s %6s %7s %8s %9s\n", "input", "indicators", "cell", "mode", "tets",
              "worst |dV| (>=1000 vx)", "min Dice (label)", "lost", "min_dih", "label_s", "total_s");
  for (const auto& input : inputs) {
    LC::Label_image image;
    try {
      image = load(input);
    } catch (const std::exception& e) {
      std::cerr << "indicator_accuracy: " << e.what() << "\n";
      return 1;
    }
    const double step = std::min(image.spacing[0], std::min(image.spacing[1], image.spacing[2]));
    const std::string mode = uniform ? "uniform" : feature_scale.empty() ? "graded" : "graded-fs" + feature_scale;
    for (const auto& c : choices) {
      const Domain domain(image, CGAL::parameters::indicators = c.kind,
                          CGAL::parameters::indicator_sharpness = c.sharpness);
      for (double f : cells) {
        const CGAL::Cleaving_criteria_3<K> criteria(
            CGAL::parameters::cell_size = f * step, CGAL::parameters::grading = !uniform,
            CGAL::parameters::feature_scale = feature_scale.empty() ? 1.0 : std::stod(feature_scale));
        LC::Cleaving_statistics stats;
        const auto mesh = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = threads,
                                                    CGAL::parameters::statistics = &stats);
        const LC::Label_accuracy_report r = LC::label_accuracy(mesh, image);
        const auto* wv = r.worst_volume_error(1000);
        const auto* wd = r.worst_dice(1000);
        char worst_v[64] = "-", worst_d[64] = "-";
        if (wv) std::snprintf(worst_v, sizeof worst_v, "%+.2f%% (%d)", 100 * wv->volume_error(), wv->label);
        if (wd) std::snprintf(worst_d, sizeof worst_d, "%.4f (%d)", wd->dice(), wd->label);
        double min_dihedral = 180;
        for (const auto& t : mesh.tetrahedra)
          min_dihedral = std::min(min_dihedral, LC::min_max_dihedral_angles(mesh.points[t[0]], mesh.points[t[1]],
                                                                            mesh.points[t[2]], mesh.points[t[3]])
                                                    .min);
        std::printf("%-28s %-12s %5.2f %12s %10zu %22s %16s %6zu %7.2f %8.3f %9.3f\n", label_name(input).c_str(),
                    c.name.c_str(), f, mode.c_str(), mesh.number_of_tetrahedra(), worst_v, worst_d,
                    r.lost_labels().size(), min_dihedral, stats.seconds_labels, stats.seconds_total);
        std::fflush(stdout);
        if (csv_out) {
          for (const auto& e : r.labels)
            csv_out << label_name(input) << "," << c.name << "," << f << "," << mode << "," << e.label << ","
                    << e.voxels << "," << e.voxel_volume << "," << e.mesh_volume << "," << e.volume_error() << ","
                    << e.dice() << "," << e.tetrahedra << "\n";
          csv_out.flush();  // every run on disk before the next one starts
        }
      }
    }
  }
  return 0;
}
