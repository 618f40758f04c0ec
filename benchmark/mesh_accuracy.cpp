// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// mesh_accuracy: how well a tetrahedral mesh (ours, Mesh_3's, any medit
// file) reproduces a label image (issues #9 and #10). Prints one JSON
// object: size, dihedral range, inverted/flat counts and the octant-sampled
// per-label accuracy of CGAL::Lattice_cleaving_3::label_accuracy().
//
//   mesh_accuracy --mesh M.mesh --image IMAGE.nrrd [--min-voxels 1000] [--out FILE.json]

#include "peer_common.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/label_accuracy.h>
#include <CGAL/Lattice_cleaving_3/quality.h>

#include <algorithm>
#include <limits>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
namespace LC = CGAL::Lattice_cleaving_3;

struct Shape {
  double dihedral_min = std::numeric_limits<double>::infinity();
  double dihedral_max = -std::numeric_limits<double>::infinity();
  std::size_t inverted = 0, flat = 0;
};

Shape shape_of(const CGAL::Cleaved_mesh_3<K>& mesh) {
  Shape s;
  for (const auto& t : mesh.tetrahedra) {
    const auto& p = mesh.points;
    const CGAL::Orientation o = CGAL::orientation(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
    if (o == CGAL::NEGATIVE) ++s.inverted;
    if (o == CGAL::COPLANAR) ++s.flat;
    const auto r = LC::min_max_dihedral_angles(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
    s.dihedral_min = std::min(s.dihedral_min, r.min);
    s.dihedral_max = std::max(s.dihedral_max, r.max);
  }
  return s;
}

std::string json_number(double x) { return std::isfinite(x) ? lc3_bench::num(x, 10) : "null"; }

}  // namespace

int main(int argc, char** argv) {
  using namespace lc3_bench;
  const Args a(argc, argv);
  try {
    const double t0 = now_seconds();
    const LC::Label_image image = LC::read_label_image(a.need("image"));
    CGAL::Cleaved_mesh_3<K> mesh;
    {
      std::ifstream in(a.need("mesh"));
      if (!in) throw std::runtime_error("cannot open " + a.need("mesh"));
      std::string err;
      if (!CGAL::IO::read_MEDIT(in, mesh, &err)) throw std::runtime_error(a.need("mesh") + ": " + err);
    }
    const double t1 = now_seconds();
    const auto min_voxels = std::size_t(a.real("min-voxels", 1000));
    const Shape shape = shape_of(mesh);
    const LC::Label_accuracy_report r = LC::label_accuracy(mesh, image);
    const double t2 = now_seconds();

    std::ostringstream o;
    o.imbue(std::locale::classic());
    o << "{\n  \"mesh\": \"" << a.need("mesh") << "\",\n  \"image\": \"" << a.need("image") << "\",\n";
    o << "  \"vertices\": " << mesh.points.size() << ",\n  \"tetrahedra\": " << mesh.tetrahedra.size()
      << ",\n";
    o << "  \"dihedral_min\": " << json_number(shape.dihedral_min)
      << ",\n  \"dihedral_max\": " << json_number(shape.dihedral_max) << ",\n";
    o << "  \"inverted_tetrahedra\": " << shape.inverted << ",\n  \"flat_tetrahedra\": " << shape.flat
      << ",\n";
    o << "  \"samples\": " << r.samples << ",\n  \"outside_samples\": " << r.outside_samples
      << ",\n  \"extra_claims\": " << r.extra_claims << ",\n";
    o << "  \"min_voxels\": " << min_voxels << ",\n";
    const auto* w = r.worst_dice(min_voxels);
    o << "  \"min_dice\": " << json_number(r.min_dice(min_voxels))
      << ",\n  \"min_dice_label\": " << (w ? std::to_string(w->label) : "null") << ",\n";
    o << "  \"mean_dice\": " << json_number(r.mean_dice(min_voxels)) << ",\n";
    const auto* v = r.worst_volume_error(min_voxels);
    o << "  \"max_volume_error\": " << json_number(v ? std::abs(v->volume_error()) : 0.0)
      << ",\n  \"max_volume_error_label\": " << (v ? std::to_string(v->label) : "null") << ",\n";
    o << "  \"labels_lost\": [";
    const auto lost = r.lost_labels();
    for (std::size_t i = 0; i < lost.size(); ++i) o << (i ? ", " : "") << lost[i];
    o << "],\n  \"labels\": [\n";
    for (std::size_t i = 0; i < r.labels.size(); ++i) {
      const auto& e = r.labels[i];
      o << "    {\"label\": " << e.label << ", \"voxels\": " << e.voxels
        << ", \"tetrahedra\": " << e.tetrahedra << ", \"dice\": " << json_number(e.dice())
        << ", \"voxel_volume\": " << json_number(e.voxel_volume)
        << ", \"mesh_volume\": " << json_number(e.mesh_volume)
        << ", \"volume_error\": " << json_number(e.volume_error()) << "}"
        << (i + 1 < r.labels.size() ? "," : "") << "\n";
    }
    o << "  ],\n  \"read_seconds\": " << num(t1 - t0) << ",\n  \"measure_seconds\": " << num(t2 - t1)
      << "\n}\n";
    if (a.has("out")) {
      std::ofstream f(a.str("out"));
      f << o.str();
      if (!f) throw std::runtime_error("cannot write " + a.str("out"));
    } else {
      std::cout << o.str();
    }
  } catch (const std::exception& e) {
    std::cerr << "mesh_accuracy: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
