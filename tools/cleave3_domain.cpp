// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_domain.h"

#include <CGAL/Indicator_volumes_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <iostream>
#include <sstream>
#include <stdexcept>

namespace cleave3 {

namespace {

namespace LC = CGAL::Lattice_cleaving_3;

/// The execution options from the flags: --threads, progress unless --quiet.
template <class Domain>
Mesh run_mesher(const Domain& domain, const Criteria& criteria, const Cleave3_options& o,
                Progress_printer& progress, LC::Cleaving_statistics* stats) {
  namespace np = CGAL::parameters;
  LC::Progress_callback report;
  if (!o.quiet) report = [&progress](const char* stage, double f) { progress(stage, f); };
  if (!o.sliver_pass)
    return CGAL::make_cleaved_mesh_3(domain, criteria, np::threads = o.threads, np::progress = report,
                                     np::statistics = stats, np::improve_quality = false);
  return CGAL::make_cleaved_mesh_3(domain, criteria, np::threads = o.threads, np::progress = report,
                                   np::statistics = stats);
}

LC::Label_image read_labels(const std::string& path) {
  try {
    return LC::read_label_image(path);
  } catch (const std::runtime_error& e) {
    // The library suggests its own API; cleave3 users need the flag.
    std::string what = e.what();
    const std::string hint = "(read it with read_scalar_image)";
    const std::size_t at = what.find(hint);
    if (at != std::string::npos) what.replace(at, hint.size(), "(give indicator volumes with -I F1 F2 ...)");
    throw Error(what);
  }
}

Mesh mesh_label_volume(const Cleave3_options& o, const Criteria& criteria, Progress_printer& progress,
                       LC::Cleaving_statistics* stats, std::string* context, Input_summary* input) {
  progress.message("reading " + o.input);
  LC::Label_image image = read_labels(o.input);
  if (!image.warning.empty()) {
    // Said now (also with --quiet), and again in the report.
    input->warnings.push_back(o.input + ": " + image.warning);
    progress.finish();
    std::cerr << "cleave3: warning: " << input->warnings.back() << "\n";
  }
  const auto counts = label_counts(image.labels);
  const double voxel = image.spacing[0] * image.spacing[1] * image.spacing[2];
  for (const auto& c : counts) {
    input->voxel_counts[c.first] = c.second;
    input->voxel_volumes[c.first] = double(c.second) * voxel;
  }
  if (counts.size() < 2)
    throw Error(o.input + ": a single label (" + std::to_string(counts.begin()->first) + ") in all " +
                std::to_string(image.number_of_voxels()) +
                " voxels: nothing to mesh (at least two labels are needed)");
  {
    std::ostringstream s;
    s << image.dims[0] << "x" << image.dims[1] << "x" << image.dims[2] << " voxels of " << image.spacing[0]
      << " x " << image.spacing[1] << " x " << image.spacing[2] << ", " << counts.size() << " labels";
    progress.message(s.str());
  }
  *context = o.input;
  const LC::Label_indicators indicators = o.label_indicators.empty()
                                              ? LC::Label_indicators::faithful
                                              : LC::label_indicators_from_string(o.label_indicators);
  CGAL::Labeled_image_cleaving_domain_3<Kernel> domain(image, CGAL::parameters::indicators = indicators);
  image.labels.clear();
  image.labels.shrink_to_fit();
  return run_mesher(domain, criteria, o, progress, stats);
}

// Voxels where each material's indicator is the largest (ties to the first),
// the same argmax as `cleave3 --info -I`.
template <class Domain>
void argmax_volumes(const Domain& domain, Input_summary* input) {
  const auto& d = domain.dims();
  const int n = domain.number_of_materials();
  std::vector<std::size_t> wins(std::size_t(n), 0);
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) {
        int best = 0;
        for (int m = 1; m < n; ++m)
          if (domain.value(m, i, j, k) > domain.value(best, i, j, k)) best = m;
        ++wins[std::size_t(best)];
      }
  const auto& sp = domain.spacing();
  for (int m = 0; m < n; ++m) {
    input->voxel_counts[domain.material_label(m)] = wins[std::size_t(m)];
    input->voxel_volumes[domain.material_label(m)] = double(wins[std::size_t(m)]) * sp[0] * sp[1] * sp[2];
  }
}

Mesh mesh_indicator_volumes(const Cleave3_options& o, const Criteria& criteria, Progress_printer& progress,
                            LC::Cleaving_statistics* stats, std::string* context, Input_summary* input) {
  if (o.indicators.size() < 2)
    throw Error(o.indicators[0] +
                ": a single indicator volume is a single material: nothing to mesh (give one volume "
                "per material, at least two)");
  {
    std::string list;
    for (const auto& f : o.indicators) list += " " + f;
    progress.message("reading " + std::to_string(o.indicators.size()) + " indicator volumes:" + list);
  }
  CGAL::Indicator_volumes_cleaving_domain_3<Kernel> domain(o.indicators);
  {
    std::ostringstream s;
    const auto& d = domain.dims();
    const auto& sp = domain.spacing();
    s << d[0] << "x" << d[1] << "x" << d[2] << " voxels of " << sp[0] << " x " << sp[1] << " x " << sp[2]
      << ", " << domain.number_of_materials() << " indicator volumes (materials 1.."
      << domain.number_of_materials() << ")";
    progress.message(s.str());
  }
  argmax_volumes(domain, input);
  *context = o.input_name();
  return run_mesher(domain, criteria, o, progress, stats);
}

}  // namespace

Mesh mesh_input(const Cleave3_options& o, const Criteria& criteria, Progress_printer& progress,
                LC::Cleaving_statistics* stats, std::string* context, Input_summary* input) {
  return o.indicators.empty() ? mesh_label_volume(o, criteria, progress, stats, context, input)
                              : mesh_indicator_volumes(o, criteria, progress, stats, context, input);
}

}  // namespace cleave3
