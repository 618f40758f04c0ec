// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// TetGen .node / .ele output of CGAL::Cleaved_mesh_3 (region attribute =
// material label). See doc/io_formats.md.

#ifndef CGAL_IO_WRITE_TETGEN_H
#define CGAL_IO_WRITE_TETGEN_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/number_utils.h>

#include <ostream>

namespace CGAL {
namespace IO {

/// Writes the vertices as a TetGen `.node` file: the header
/// `<#points> 3 0 0`, then `index x y z` per vertex, indices from 0.
template <class K>
bool write_TETGEN_node(std::ostream& os, const Cleaved_mesh_3<K>& mesh) {
  {
    Lattice_cleaving_3::internal::Medit_writer w(os);
    w.integer(mesh.points.size());
    w.text(" 3 0 0\n");
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
      const auto& p = mesh.points[i];
      w.integer(i);
      w.put(' ');
      w.point(p);
      w.put('\n');
    }
    w.text("# Written by Lattice Cleaving 3\n");
  }
  return static_cast<bool>(os);
}

/// Writes the tetrahedra as a TetGen `.ele` file: the header
/// `<#tetrahedra> 4 1`, then `index v0 v1 v2 v3 material` per tetrahedron
/// (indices from 0, as in the .node file; the one attribute is TetGen's
/// region attribute, here the material label). Vertex order: the mesh's,
/// positively oriented in CGAL's sense (v3 on the positive side of v0 v1 v2).
/// Returns false if materials and tetrahedra differ in number.
template <class K>
bool write_TETGEN_ele(std::ostream& os, const Cleaved_mesh_3<K>& mesh) {
  if (mesh.materials.size() != mesh.tetrahedra.size()) return false;
  {
    Lattice_cleaving_3::internal::Medit_writer w(os);
    w.integer(mesh.tetrahedra.size());
    w.text(" 4 1\n");
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      w.integer(t);
      for (auto v : mesh.tetrahedra[t]) {
        w.put(' ');
        w.integer(v);
      }
      w.put(' ');
      w.integer(mesh.materials[t]);
      w.put('\n');
    }
    w.text("# Written by Lattice Cleaving 3. Region attribute = material label.\n");
  }
  return static_cast<bool>(os);
}

/// Both files at once.
template <class K>
bool write_TETGEN(std::ostream& node, std::ostream& ele, const Cleaved_mesh_3<K>& mesh) {
  return mesh.materials.size() == mesh.tetrahedra.size() && write_TETGEN_node(node, mesh) &&
         write_TETGEN_ele(ele, mesh);
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_TETGEN_H
