// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_info.h"

#include "cleave3_common.h"

#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <locale>
#include <stdexcept>
#include <string>
#include <vector>

int run_info(const std::vector<std::string>& files, bool indicators) {
  namespace LC = CGAL::Lattice_cleaving_3;
  std::cout.imbue(std::locale::classic());
  std::cout.precision(10);
  try {
    std::vector<LC::Scalar_image> fields;
    for (const std::string& f : files) {
      LC::Scalar_image s = LC::read_scalar_image(f);
      const std::size_t n = s.number_of_voxels();
      std::cout << f << ":\n";
      std::cout << "  dims: " << s.dims[0] << " x " << s.dims[1] << " x " << s.dims[2] << " (" << n
                << " voxels)\n";
      std::cout << "  spacing: " << s.spacing[0] << " " << s.spacing[1] << " " << s.spacing[2] << "\n";
      std::cout << "  origin (centre of voxel 0,0,0): " << s.origin[0] << " " << s.origin[1] << " "
                << s.origin[2] << "\n";
      std::cout << "  voxel type: " << s.voxel_type << "\n";
      if (!s.warning.empty()) std::cout << "  warning: " << s.warning << "\n";
      bool integral = true;
      std::size_t non_finite = 0;
      double lo = INFINITY, hi = -INFINITY, sum = 0;
      for (float v : s.values) {
        if (!std::isfinite(v)) {
          ++non_finite;
          integral = false;
          continue;
        }
        if (v != std::floor(v)) integral = false;
        lo = std::min(lo, double(v));
        hi = std::max(hi, double(v));
        sum += v;
      }
      if (non_finite) std::cout << "  non-finite values (NaN/Inf): " << non_finite << "\n";
      if (n > non_finite)
        std::cout << std::setprecision(7) << "  values: min " << lo << ", max " << hi << ", mean "
                  << sum / double(n - non_finite) << std::setprecision(10) << "\n";
      if (integral && !indicators) {
        const LC::Label_image image = LC::read_label_image(f);
        const auto counts = cleave3::label_counts(image.labels);
        std::cout << "  labels: " << counts.size() << " (label: voxels)\n";
        for (const auto& c : counts) std::cout << "    " << c.first << ": " << c.second << "\n";
      } else if (!indicators) {
        std::cout << "  not a label image (non-integer values): use it as an indicator volume with -I\n";
      }
      if (indicators) fields.push_back(std::move(s));
    }
    if (indicators && fields.size() > 1) {
      for (std::size_t m = 1; m < fields.size(); ++m)
        if (fields[m].dims != fields[0].dims)
          throw std::runtime_error("indicator volumes '" + files[0] + "' and '" + files[m] +
                                   "' differ in size: all volumes must have the same dims");
      std::vector<std::size_t> wins(fields.size(), 0);
      for (std::size_t v = 0; v < fields[0].values.size(); ++v) {
        std::size_t best = 0;
        for (std::size_t m = 1; m < fields.size(); ++m)
          if (fields[m].values[v] > fields[best].values[v]) best = m;
        ++wins[best];
      }
      std::cout << "materials (argmax at the voxel centres, ties to the first): material: voxels (file)\n";
      for (std::size_t m = 0; m < fields.size(); ++m)
        std::cout << "  " << m + 1 << ": " << wins[m] << " (" << files[m] << ")\n";
    }
    return cleave3::exit_valid;
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "cleave3: " << cleave3::one_line(e.what()) << "\n";
    return cleave3::exit_usage;
  }
}
