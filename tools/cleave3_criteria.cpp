// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT

#include "cleave3_criteria.h"

#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>

namespace cleave3 {

Criteria make_criteria(const Cleave3_options& o, Progress_printer& progress) {
  namespace LC = CGAL::Lattice_cleaving_3;
  namespace np = CGAL::parameters;
  LC::Sizing_function sizing;
  if (!o.sizing_field.empty()) {
    progress.message("reading " + o.sizing_field);
    sizing = LC::sizing_field_from_image(LC::read_scalar_image(o.sizing_field), o.sizing_field);
  }
  // Flags not given keep the library's defaults.
  const Criteria defaults;
  const Criteria criteria(np::cell_size = o.cell_size.value_or(defaults.cell_size()),
                          np::alpha_short = o.alpha_short.value_or(defaults.alpha_short()),
                          np::alpha_long = o.alpha_long.value_or(defaults.alpha_long()),
                          np::grading = !o.uniform, np::thin_label_floors = o.thin_label_floors,
                          np::max_cell_size = o.max_cell_size.value_or(defaults.max_cell_size()),
                          np::grading_rate = o.grading_rate.value_or(defaults.grading_rate()),
                          np::feature_scale = o.feature_scale.value_or(defaults.feature_scale()),
                          np::sizing_field = sizing);
  if (!o.max_tetrahedra) return criteria;
  LC::Cleaving_parameters p = criteria.parameters();
  p.max_tetrahedra_ = std::size_t(*o.max_tetrahedra);
  p.max_tetrahedra_given_ = true;
  return Criteria::from_parameters(p);
}

}  // namespace cleave3
