// Doxygen concept stub (documentation only, never compiled).

/*!
\ingroup PkgLatticeCleaving3Concepts

\brief The largest lattice cell allowed at a point: the value of the criterion
`CGAL::parameters::sizing_field` of `CGAL::Cleaving_criteria_3`.

Any callable with this signature is a model (a lambda, a function object, a `std::function`).
Coordinates and the result are in the domain's physical units. The result must be a positive
finite number wherever it is evaluated (the domain's box and a cell beyond).

The mesher never makes a cell larger than the field allows; it may make it smaller, because
the cell size is also bounded below by `min_cell_size` (`cell_size`), above by
`max_cell_size`, by the data-driven size (local feature size divided by `feature_scale`, for
domains that provide one) and by the `grading_rate` Lipschitz limit. The sizes actually used
are powers of two times the finest cell (octree levels). How the field is sampled (at cell
corners, centres, or as a minimum over a cell) is the business of the adaptive background mesh
and documented with it (`doc/grading.md`, `doc/sizing_field.md`).

\par Has models
Any callable `double(double, double, double)`;
`CGAL::Lattice_cleaving_3::sizing_field_from_image()` returns one sampled from a scalar volume.
*/
class CleavingSizingField_3 {
 public:
  /// The largest cell size allowed at the point `(x, y, z)`.
  double operator()(double x, double y, double z) const;
};
