// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The named-parameter keywords of Lattice Cleaving 3 (Boost.Parameter, the
// mechanism of CGAL 5.5's Mesh_criteria_3): `CGAL::parameters::name = value`.
//
// Keywords whose meaning is the same as in Mesh_3 are Mesh_3's own: `cell_size`
// and `sizing_field` are declared by <CGAL/Mesh_criteria_3.h>, which is
// included here, so one translation unit can use both packages and
// `CGAL::parameters::cell_size = h` builds either kind of criteria. Declaring
// them again here would be a redefinition as soon as both headers meet.

#ifndef CGAL_LATTICE_CLEAVING_3_PARAMETERS_H
#define CGAL_LATTICE_CLEAVING_3_PARAMETERS_H

#include <CGAL/Mesh_criteria_3.h>  // keywords cell_size, sizing_field
#include <CGAL/boost/parameter.h>

#include <boost/parameter/compose.hpp>
#include <boost/parameter/name.hpp>

namespace CGAL {
namespace parameters {

// (clang-format would glue the macro arguments)
// clang-format off
// see <CGAL/config.h> and <CGAL/boost/parameter.h>
CGAL_PRAGMA_DIAG_PUSH
CGAL_IGNORE_BOOST_PARAMETER_NAME_WARNINGS

// Criteria (Cleaving_criteria_3). Shared with Mesh_3: cell_size (= our
// min_cell_size, the finest lattice cell) and sizing_field.
BOOST_PARAMETER_NAME((min_cell_size, tag) min_cell_size_)
BOOST_PARAMETER_NAME((max_cell_size, tag) max_cell_size_)
BOOST_PARAMETER_NAME((feature_scale, tag) feature_scale_)
BOOST_PARAMETER_NAME((grading_rate, tag) grading_rate_)
BOOST_PARAMETER_NAME((grading, tag) grading_)
BOOST_PARAMETER_NAME((alpha_short, tag) alpha_short_)
BOOST_PARAMETER_NAME((alpha_long, tag) alpha_long_)
BOOST_PARAMETER_NAME((warp_guard_angle, tag) warp_guard_angle_)
BOOST_PARAMETER_NAME((max_lattice_vertices, tag) max_lattice_vertices_)
BOOST_PARAMETER_NAME((max_tetrahedra, tag) max_tetrahedra_)
BOOST_PARAMETER_NAME((thin_label_floors, tag) thin_label_floors_)

// Execution options of make_cleaved_mesh_3 (never part of the criteria: they
// change how the mesh is computed, not which mesh).
BOOST_PARAMETER_NAME((threads, tag) threads_)
BOOST_PARAMETER_NAME((progress, tag) progress_)
BOOST_PARAMETER_NAME((statistics, tag) statistics_)
BOOST_PARAMETER_NAME((memory_limit, tag) memory_limit_)

// The domain of a label image (Labeled_image_cleaving_domain_3):
// indicators = a Lattice_cleaving_3::Label_indicators, indicator_sharpness.
BOOST_PARAMETER_NAME((indicators, tag) indicators_)
BOOST_PARAMETER_NAME((indicator_sharpness, tag) indicator_sharpness_)

// The optional quality pass after cleaving (Lattice_cleaving_3/improve_quality.h):
// improve_quality = true, or = a Lattice_cleaving_3::Quality_options.
BOOST_PARAMETER_NAME((improve_quality, tag) improve_quality_)

CGAL_PRAGMA_DIAG_POP
// clang-format on

}  // namespace parameters
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_PARAMETERS_H
