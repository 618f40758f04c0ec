// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_criteria.h"

#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>

namespace cleave3 {

Criteria make_criteria(const Cleave3_options& o, Progress_printer& progress) {
  namespace LC = CGAL::Lattice_cleaving_3;
  LC::Cleaving_parameters p;
  if (o.cell_size) p = p.cell_size(*o.cell_size);
  if (o.alpha_short) p = p.alpha_short(*o.alpha_short);
  if (o.alpha_long) p = p.alpha_long(*o.alpha_long);
  if (o.threads) p = p.threads(o.threads);
  p = p.grading(!o.uniform);
  if (o.max_cell_size) p = p.max_cell_size(*o.max_cell_size);
  if (o.grading_rate) p = p.grading_rate(*o.grading_rate);
  if (!o.sizing_field.empty()) {
    progress.message("reading " + o.sizing_field);
    p = p.sizing_field(LC::sizing_field_from_image(LC::read_scalar_image(o.sizing_field), o.sizing_field));
  }
  if (!o.quiet) p = p.progress([&progress](const char* stage, double f) { progress(stage, f); });
  return Criteria(p);
}

}  // namespace cleave3
