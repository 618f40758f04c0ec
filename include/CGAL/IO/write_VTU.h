// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// VTK XML unstructured grid (.vtu, ASCII) output of CGAL::Cleaved_mesh_3,
// readable by ParaView, VTK and meshio. See doc/io_formats.md.

#ifndef CGAL_IO_WRITE_VTU_H
#define CGAL_IO_WRITE_VTU_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/number_utils.h>

#include <cstdint>
#include <ostream>

namespace CGAL {
namespace IO {

/// Writes `mesh` as a VTK XML UnstructuredGrid with `format="ascii"` data
/// arrays: `Points` (Float64, 17 significant digits), the tetrahedra
/// (VTK_TETRA = 10, Int64 connectivity and offsets, in the mesh's positive
/// vertex order, which is also VTK's), and the cell data array
/// `material` (Int32, the material label of each tetrahedron). Interface
/// triangles are not written (see write_interface_surfaces()).
/// Locale-independent. Returns false, writing nothing, if the mesh arrays
/// have inconsistent sizes, and false if the stream fails.
template <class K>
bool write_VTU(std::ostream& os, const Cleaved_mesh_3<K>& mesh) {
  if (mesh.materials.size() != mesh.tetrahedra.size()) return false;
  {
    Lattice_cleaving_3::internal::Medit_writer w(os);
    w.text("<?xml version=\"1.0\"?>\n");
    w.text("<!-- Written by Lattice Cleaving 3. CellData \"material\" = material label. -->\n");
    w.text(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n");
    w.text("  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"");
    w.integer(mesh.points.size());
    w.text("\" NumberOfCells=\"");
    w.integer(mesh.tetrahedra.size());
    w.text("\">\n      <Points>\n");
    w.text(
        "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (const auto& p : mesh.points) {
      w.point(p);
      w.put('\n');
    }
    w.text("        </DataArray>\n      </Points>\n      <Cells>\n");
    w.text("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (const auto& t : mesh.tetrahedra) {
      w.integer(t[0]);
      w.put(' ');
      w.integer(t[1]);
      w.put(' ');
      w.integer(t[2]);
      w.put(' ');
      w.integer(t[3]);
      w.put('\n');
    }
    w.text("        </DataArray>\n");
    w.text("        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      w.integer(std::uint64_t(4) * (t + 1));
      w.put((t % 16 == 15 || t + 1 == mesh.tetrahedra.size()) ? '\n' : ' ');
    }
    w.text("        </DataArray>\n");
    w.text("        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t)
      w.text((t % 32 == 31 || t + 1 == mesh.tetrahedra.size()) ? "10\n" : "10 ");
    w.text("        </DataArray>\n      </Cells>\n");
    w.text("      <CellData Scalars=\"material\">\n");
    w.text("        <DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n");
    for (std::size_t t = 0; t < mesh.materials.size(); ++t) {
      w.integer(mesh.materials[t]);
      w.put((t % 16 == 15 || t + 1 == mesh.materials.size()) ? '\n' : ' ');
    }
    w.text("        </DataArray>\n      </CellData>\n");
    w.text("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  }
  return static_cast<bool>(os);
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_VTU_H
