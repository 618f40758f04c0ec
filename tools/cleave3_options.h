// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The validated command line of `cleave3 INPUT -o OUTPUT ...` (or
// `cleave3 -I F1 F2 ... -o OUTPUT ...`), handed to run_meshing()
// (tools/cleave3_meshing.cpp).

#ifndef LC3_TOOLS_CLEAVE3_OPTIONS_H
#define LC3_TOOLS_CLEAVE3_OPTIONS_H

#include <CGAL/Lattice_cleaving_3/IO/mesh_file_formats.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

/// Mesh file formats chosen by the -o extension.
using Cleave3_format = CGAL::Lattice_cleaving_3::IO::Mesh_file_format;

struct Cleave3_options {
  std::string input;                    ///< label volume; empty when indicator volumes are given
  std::vector<std::string> indicators;  ///< -I: one scalar volume per material (materials 1..n)
  std::vector<std::string> outputs;     ///< -o files (.mesh, .meshb, .vtu, .vtm, .msh, .node/.ele)
  /// --ascii (text .vtu/.vtm/.msh), --vtu-compression none|zlib|zlib-fast (binary VTU data)
  CGAL::Lattice_cleaving_3::IO::Mesh_output_options output_options;
  std::string surfaces;                     ///< --surfaces directory, empty if not asked
  std::optional<double> cell_size;          ///< --cell-size, > 0; unset: smallest voxel spacing
  std::optional<double> alpha_short;        ///< --alpha-short, in (0, 0.5); unset: library default
  std::optional<double> alpha_long;         ///< --alpha-long, in (0, 0.5); unset: library default
  std::string report;                       ///< --report JSON path, empty if not asked
  std::string histogram;                    ///< --histogram CSV path, empty if not asked
  std::string plot;                         ///< --plot PNG path, empty if not asked
  std::vector<std::int32_t> strip;          ///< --strip labels
  unsigned threads = 0;                     ///< --threads; 0: library default (all hardware threads)
  bool uniform = false;                     ///< --uniform: no octree grading
  bool thin_label_floors = true;            ///< --no-thin-label-floors turns it off
  std::string label_indicators;             ///< --label-indicators NAME (Label_indicators); empty: faithful
  std::optional<double> max_cell_size;      ///< --max-cell-size, > 0; unset: no cap
  std::optional<double> grading_rate;       ///< --grading-rate, > 0; unset: library default (1)
  std::optional<double> feature_scale;      ///< --feature-scale, > 0; unset: library default (1)
  std::optional<long long> max_tetrahedra;  ///< --max-tetrahedra, >= 0; unset: library default
  std::string sizing_field;  ///< --sizing-field VOLUME (max cell size per voxel), empty if none
  bool quiet = false;        ///< --quiet: no progress and no summary, errors and warnings only
  bool strict = false;       ///< --strict: any warning (lost label, volume off) makes exit code 1
  bool improve = false;      ///< --improve: quality pass after cleaving (improve_quality.h)
  bool sliver_pass = true;   ///< graded meshes: the default sliver pass (--no-sliver-pass: off)

  /// What the input is called in messages.
  std::string input_name() const {
    if (indicators.empty()) return input;
    return indicators.size() == 1 ? indicators[0]
                                  : indicators[0] + " ... " + indicators.back() + " (" +
                                        std::to_string(indicators.size()) + " indicator volumes)";
  }
};

#endif  // LC3_TOOLS_CLEAVE3_OPTIONS_H
