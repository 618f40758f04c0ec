// Doxygen concept stub (documentation only, never compiled).

/*!
\ingroup PkgLatticeCleaving3Concepts

\brief The tetrahedral mesh that lattice cleaving cuts: its vertices are labelled with the
domain's materials, its cut tetrahedra are cleaved, the others are output as they are.

Two kinds of background mesh are used by `CGAL::make_cleaved_mesh_3()`: the uniform body-centred
cubic (BCC) lattice (`grading = false`) and the graded octree lattice (the default), with BCC
tetrahedra inside each leaf and transition tetrahedra between levels. Both are internal types;
this page states what the cleaving stages (band, interface points, snap and warp, stencil,
output) require of them, so that the stages are written once for both.

<b>Requirements.</b>
- Vertices are numbered `0 .. n-1` and have a position (physical units).
- Tetrahedra are numbered, each is a 4-tuple of vertex numbers, positively oriented
  (`CGAL::orientation` is `CGAL::POSITIVE`), in a fixed order: the same input gives the same
  numbering, whatever the number of threads.
- The tetrahedra form a conforming mesh of the domain's box: two tetrahedra meet in a shared
  vertex, edge or face, or not at all.
- The tetrahedra incident to a vertex, and to an edge, can be enumerated (snap and warp moves a
  vertex only if every incident tetrahedron stays positively oriented with its angles above the
  warp guard).
- Every edge has a class (for the BCC lattice: a short edge, the primal-dual diagonal of length
  `sqrt(3)/2 h`, or a long, axis-parallel edge of length `h`), which selects the violation
  threshold (`alpha_short`, `alpha_long`, and the thresholds argued in `doc/algorithm.md` for the
  transition edges).

The exact member names are those of the models in `include/CGAL/Lattice_cleaving_3/internal/`;
they are not public interface and may change between releases.
*/
class CleavingBackgroundMesh_3 {};
