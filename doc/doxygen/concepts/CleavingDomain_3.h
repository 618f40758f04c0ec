// Doxygen concept stub (documentation only, never compiled).

/*!
\ingroup PkgLatticeCleaving3Concepts

\brief A multi-material domain as `CGAL::make_cleaved_mesh_3()` sees it: a box, `K` materials
and one indicator function per material; material `m` occupies the points where its indicator is
the largest (paper, section 3.1).

The mesher labels every lattice vertex with `material_at()` (many millions of calls, from
several threads at once), places interface points by root finding on `f_a - f_b` along lattice
edges and the triple and quadruple points with `indicators()`, and writes `material_label()` as
the material of each output tetrahedron.

All members are `const` and must be safe to call concurrently from several threads.

<b>Consistency requirement.</b> `material_at(p)` is the argmax of the values `indicator(m, p)`
returns, computed with the same floating-point arithmetic, ties to the smallest material index:
`material_at(p) == min { m : indicator(m, p) == max_k indicator(k, p) }`. The interface
placement relies on it for sign consistency along every cut edge.

<b>Recommended (not required).</b> A partition of unity with values in `[0, 1]`; Lipschitz
continuity with a constant of order `1 / sampling_step()`.

The full discussion is in `doc/concepts/CleavingDomain_3.md`.

\par Has models
`CGAL::Implicit_functions_cleaving_domain_3`, `CGAL::Labeled_image_cleaving_domain_3`,
`CGAL::Indicator_volumes_cleaving_domain_3`.
*/
class CleavingDomain_3 {
 public:
  /// \name Types
  /// @{

  /// The CGAL kernel, e.g. `CGAL::Exact_predicates_inexact_constructions_kernel`.
  typedef unspecified_type Geom_traits;
  /// `Geom_traits::Point_3`.
  typedef unspecified_type Point_3;
  /// `Geom_traits::Iso_cuboid_3`.
  typedef unspecified_type Iso_cuboid_3;

  /// @}

  /// \name Operations
  /// @{

  /// The number of materials `K >= 1`; materials are the indices `0 .. K-1`.
  int number_of_materials() const;
  /// The user-visible label of material `m` (e.g. a voxel value); distinct, increasing in `m`.
  int material_label(int m) const;
  /// The box to mesh, non-empty on every axis; the indicators are finite on it and a cell beyond.
  const Iso_cuboid_3& bbox() const;
  /// The natural cell size of the data (smallest voxel spacing of an image), or 0 if none;
  /// used when the criteria give no cell size.
  double sampling_step() const;
  /// `f_m(p)`: finite and continuous in `p`.
  double indicator(int m, const Point_3& p) const;
  /// `out[i] = indicator(materials[i], p)` for `i < n` in one pass, bit-identical to `indicator()`.
  void indicators(const Point_3& p, const int* materials, int n, double* out) const;
  /// The material at `p`: the argmax of the indicators, ties to the smallest index.
  int material_at(const Point_3& p) const;

  /// @}
};
