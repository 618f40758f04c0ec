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

#include <cstddef>
#include <ostream>
#include <type_traits>

namespace CGAL {
namespace IO {

/// Writes the vertices as a TetGen `.node` file: the header
/// `<#points> 3 0 0`, then `index x y z` per vertex, indices from 0.
/// Named parameter `CGAL::parameters::threads = n` as for write_MEDIT()
/// (0, the default: all hardware threads; the bytes do not depend on it).
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_TETGEN_node(std::ostream& os, const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...), [&] {
    {
      LI::Medit_writer w(os);
      w.integer(mesh.points.size());
      w.text(" 3 0 0\n");
      w.chunks(mesh.points.size(), [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t i = b; i < e; ++i) {
          out.integer(i);
          out.put(' ');
          out.point(mesh.points[i]);
          out.put('\n');
        }
      });
      w.text("# Written by Lattice Cleaving 3\n");
    }
    return static_cast<bool>(os);
  });
}

/// Writes the tetrahedra as a TetGen `.ele` file: the header
/// `<#tetrahedra> 4 1`, then `index v0 v1 v2 v3 material` per tetrahedron
/// (indices from 0, as in the .node file; the one attribute is TetGen's
/// region attribute, here the material label). Vertex order: the mesh's,
/// positively oriented in CGAL's sense (v3 on the positive side of v0 v1 v2).
/// Returns false if materials and tetrahedra differ in number. Named
/// parameter `threads` as for write_TETGEN_node().
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_TETGEN_ele(std::ostream& os, const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  if (mesh.materials.size() != mesh.tetrahedra.size()) return false;
  namespace LI = Lattice_cleaving_3::internal;
  return LI::run_with_threads(LI::threads_parameter(np...), [&] {
    {
      LI::Medit_writer w(os);
      w.integer(mesh.tetrahedra.size());
      w.text(" 4 1\n");
      w.chunks(mesh.tetrahedra.size(), [&](std::size_t b, std::size_t e, LI::Text_buffer& out) {
        for (std::size_t t = b; t < e; ++t) {
          out.integer(t);
          for (auto v : mesh.tetrahedra[t]) {
            out.put(' ');
            out.integer(v);
          }
          out.put(' ');
          out.integer(mesh.materials[t]);
          out.put('\n');
        }
      });
      w.text("# Written by Lattice Cleaving 3. Region attribute = material label.\n");
    }
    return static_cast<bool>(os);
  });
}

/// Both files at once.
template <class K, class... NamedParameters,
          std::enable_if_t<Lattice_cleaving_3::internal::are_threads_parameters<NamedParameters...>, int> = 0>
bool write_TETGEN(std::ostream& node, std::ostream& ele, const Cleaved_mesh_3<K>& mesh,
                  const NamedParameters&... np) {
  return mesh.materials.size() == mesh.tetrahedra.size() && write_TETGEN_node(node, mesh, np...) &&
         write_TETGEN_ele(ele, mesh, np...);
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_TETGEN_H
