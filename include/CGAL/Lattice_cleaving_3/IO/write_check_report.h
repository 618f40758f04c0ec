// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Serialisation of the check report of check_mesh(): write_report_json()
// (the object `cleave3 --check --json` prints and the Python package's
// Mesh.check() parses) and write_report_text() (`cleave3 --check`), with
// the JSON helpers the cleave3 report shares. See doc/mesh_checker.md.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_WRITE_CHECK_REPORT_H
#define CGAL_LATTICE_CLEAVING_3_IO_WRITE_CHECK_REPORT_H

#include <CGAL/Lattice_cleaving_3/check_mesh.h>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <ostream>
#include <string>

namespace CGAL {
namespace Lattice_cleaving_3 {

namespace internal {

inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, res.ptr);
}

inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

/// `  "materials": {"label": {"tetrahedra": n, "volume": v}, ...},` as one
/// JSON member (with its trailing comma), shared by every JSON report.
inline void write_materials_json(std::ostream& os, const std::map<int, Material_statistics>& materials) {
  os << "  \"materials\": {";
  bool first = true;
  for (const auto& m : materials) {
    os << (first ? "\n" : ",\n") << "    " << json_string(std::to_string(m.first))
       << ": {\"tetrahedra\": " << m.second.tetrahedra << ", \"volume\": " << json_number(m.second.volume)
       << "}";
    first = false;
  }
  os << (first ? "},\n" : "\n  },\n");
}
}  // namespace internal

/// Writes the report as one JSON object (keys as in `Mesh_check_report`,
/// plus `valid` and `triangles_valid`; `materials` maps the label, as a
/// string, to `{"tetrahedra": n, "volume": v}`; `histogram` is the array of
/// the 180 bin counts).
inline void write_report_json(std::ostream& os, const Mesh_check_report& r) {
  using internal::json_number;
  using internal::json_string;
  os << "{\n";
  os << "  \"valid\": " << (r.valid() ? "true" : "false") << ",\n";
  os << "  \"triangles_valid\": " << (r.triangles_valid() ? "true" : "false") << ",\n";
  auto count = [&](const char* key, std::size_t v) { os << "  \"" << key << "\": " << v << ",\n"; };
  auto number = [&](const char* key, double v) { os << "  \"" << key << "\": " << json_number(v) << ",\n"; };
  auto flag = [&](const char* key, bool v) {
    os << "  \"" << key << "\": " << (v ? "true" : "false") << ",\n";
  };
  count("vertices", r.vertices);
  count("tetrahedra", r.tetrahedra);
  count("triangles", r.triangles);
  count("inverted_tetrahedra", r.inverted_tetrahedra);
  count("flat_tetrahedra", r.flat_tetrahedra);
  count("index_errors", r.index_errors);
  count("repeated_index_tetrahedra", r.repeated_index_tetrahedra);
  flag("material_count_mismatch", r.material_count_mismatch);
  count("non_finite_vertices", r.non_finite_vertices);
  count("duplicated_vertices", r.duplicated_vertices);
  count("nonmanifold_faces", r.nonmanifold_faces);
  count("open_faces", r.open_faces);
  count("unreferenced_vertices", r.unreferenced_vertices);
  count("boundary_faces", r.boundary_faces);
  count("interface_faces", r.interface_faces);
  flag("triangle_material_count_mismatch", r.triangle_material_count_mismatch);
  count("triangle_index_errors", r.triangle_index_errors);
  count("triangles_not_faces", r.triangles_not_faces);
  count("duplicated_triangles", r.duplicated_triangles);
  count("extra_triangles", r.extra_triangles);
  count("missing_interface_triangles", r.missing_interface_triangles);
  count("missing_boundary_triangles", r.missing_boundary_triangles);
  count("inconsistent_triangle_materials", r.inconsistent_triangle_materials);
  os << "  \"box\": [" << json_number(r.box.xmin()) << ", " << json_number(r.box.ymin()) << ", "
     << json_number(r.box.zmin()) << ", " << json_number(r.box.xmax()) << ", " << json_number(r.box.ymax())
     << ", " << json_number(r.box.zmax()) << "],\n";
  number("volume", r.volume);
  number("box_volume", r.box_volume);
  number("volume_relative_error", r.volume_relative_error);
  internal::write_materials_json(os, r.materials);
  number("dihedral_min", r.dihedral_min);
  number("dihedral_max", r.dihedral_max);
  number("min_dihedral_threshold", r.min_dihedral_threshold);
  number("max_dihedral_threshold", r.max_dihedral_threshold);
  count("small_angle_tetrahedra", r.small_angle_tetrahedra);
  count("large_angle_tetrahedra", r.large_angle_tetrahedra);
  os << "  \"histogram\": [";
  for (std::size_t b = 0; b < Dihedral_angle_histogram::number_of_bins; ++b)
    os << (b ? ", " : "") << r.histogram[b];
  os << "],\n";
  os << "  \"messages\": [";
  for (std::size_t i = 0; i < r.messages.size(); ++i) os << (i ? ", " : "") << json_string(r.messages[i]);
  os << "]\n}\n";
}

/// Writes the report as human-readable text.
inline void write_report_text(std::ostream& os, const Mesh_check_report& r) {
  using internal::json_number;
  auto line = [&](const char* what, std::size_t n, bool error) {
    os << "  " << what << ": " << n << (n > 0 && error ? "  <-- ERROR" : "") << "\n";
  };
  os << "Mesh: " << r.vertices << " vertices, " << r.tetrahedra << " tetrahedra, " << r.triangles
     << " triangles\n";
  os << "Validity: " << (r.valid() ? "VALID" : "INVALID") << "\n";
  line("inverted tetrahedra", r.inverted_tetrahedra, true);
  line("flat tetrahedra", r.flat_tetrahedra, true);
  line("tetrahedra with out-of-range indices", r.index_errors, true);
  line("tetrahedra with a repeated index", r.repeated_index_tetrahedra, true);
  if (r.material_count_mismatch) os << "  material count differs from tetrahedron count  <-- ERROR\n";
  line("non-finite vertices", r.non_finite_vertices, true);
  line("duplicated vertices", r.duplicated_vertices, true);
  line("faces shared by more than two tetrahedra", r.nonmanifold_faces, true);
  line("open faces inside the box (cracks, holes)", r.open_faces, true);
  line("unreferenced vertices", r.unreferenced_vertices, false);
  line("boundary faces", r.boundary_faces, false);
  line("interface faces", r.interface_faces, false);
  os << "Interface triangles: " << (r.triangles_valid() ? "consistent" : "INCONSISTENT") << "\n";
  if (r.triangle_material_count_mismatch)
    os << "  material pair count differs from triangle count  <-- ERROR\n";
  line("triangles with bad indices", r.triangle_index_errors, true);
  line("triangles that are no tetrahedron face", r.triangles_not_faces, true);
  line("duplicated triangles", r.duplicated_triangles, true);
  line("triangles inside one material", r.extra_triangles, true);
  line("interface faces missing from triangles", r.missing_interface_triangles, true);
  line("boundary faces missing from triangles", r.missing_boundary_triangles, true);
  line("triangles with wrong material pair", r.inconsistent_triangle_materials, true);
  os << "Box: [" << r.box.xmin() << ", " << r.box.xmax() << "] x [" << r.box.ymin() << ", " << r.box.ymax()
     << "] x [" << r.box.zmin() << ", " << r.box.zmax() << "]\n";
  os << "Volume: " << json_number(r.volume) << " (box " << json_number(r.box_volume) << ", relative error "
     << json_number(r.volume_relative_error) << ")\n";
  os << "Materials:\n";
  for (const auto& m : r.materials)
    os << "  " << m.first << ": " << m.second.tetrahedra << " tetrahedra, volume "
       << json_number(m.second.volume) << "\n";
  os << "Dihedral angles: min " << json_number(r.dihedral_min) << ", max " << json_number(r.dihedral_max)
     << " degrees\n";
  os << "  tetrahedra with min angle < " << r.min_dihedral_threshold << ": " << r.small_angle_tetrahedra
     << "\n";
  os << "  tetrahedra with max angle > " << r.max_dihedral_threshold << ": " << r.large_angle_tetrahedra
     << "\n";
  os << "  histogram (10-degree groups of the 1-degree bins):";
  for (std::size_t b = 0; b < 180; b += 10) {
    std::uint64_t c = 0;
    for (std::size_t k = b; k < b + 10; ++k) c += r.histogram[k];
    os << (b % 60 == 0 ? "\n   " : "") << " [" << b << "," << b + 10 << "): " << c;
  }
  os << "\n";
  if (!r.messages.empty()) {
    os << "First problems (element numbers 1-based, as in the medit file):\n";
    for (const auto& m : r.messages) os << "  " << m << "\n";
  }
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_WRITE_CHECK_REPORT_H
