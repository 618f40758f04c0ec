// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// mesh_report: the same measurements on every mesh of the peer suite
// (issue #6): reads a medit file, runs CGAL::Lattice_cleaving_3::check_mesh
// (one dihedral formula for all meshers: quality.h), compares each
// material's volume with the label image, writes the 1-degree histogram.
//
//   mesh_report --mesh M.mesh --image IMAGE.nrrd --result FILE --histogram H.csv

#include "peer_common.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>

int main(int argc, char** argv) {
  using namespace lc3_bench;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  namespace LC = CGAL::Lattice_cleaving_3;
  const Args a(argc, argv);
  try {
    const LC::Label_image image = LC::read_label_image(a.need("image"));
    CGAL::Cleaved_mesh_3<K> mesh;
    {
      std::ifstream in(a.need("mesh"));
      std::string err;
      if (!CGAL::IO::read_MEDIT(in, mesh, &err)) throw std::runtime_error(a.need("mesh") + ": " + err);
    }
    LC::Mesh_check_options opt;
    opt.check_triangles = false;  // the peers' files carry no interface triangles
    double box[6];
    for (int d = 0; d < 3; ++d) {
      box[d] = image.origin[std::size_t(d)] - 0.5 * image.spacing[std::size_t(d)];
      box[d + 3] = box[d] + double(image.dims[std::size_t(d)]) * image.spacing[std::size_t(d)];
    }
    opt.box = CGAL::Bbox_3(box[0], box[1], box[2], box[3], box[4], box[5]);
    // Mesh_3 puts its boundary vertices on the box only approximately: a
    // boundary face counts as on the box within 1/4 voxel.
    const double voxel = std::min(image.spacing[0], std::min(image.spacing[1], image.spacing[2]));
    opt.box_tolerance = 0.25 * voxel;
    const LC::Mesh_check_report r = LC::check_mesh(mesh, opt);

    std::map<std::int32_t, std::size_t> voxels;
    for (auto l : image.labels) ++voxels[l];
    const double vv = image.spacing[0] * image.spacing[1] * image.spacing[2];
    double worst = 0, worst_nonzero = 0;
    std::int32_t worst_label = 0;
    std::size_t lost = 0, checked = 0;
    std::string per_label;
    for (const auto& [l, n] : voxels) {
      const auto it = r.materials.find(l);
      const double v = it == r.materials.end() ? 0.0 : it->second.volume;
      if (it == r.materials.end() || it->second.tetrahedra == 0) ++lost;
      per_label += (per_label.empty() ? "" : ";") + std::to_string(l) + ":" + num((v - n * vv) / (n * vv), 4);
      if (n < 1000) continue;
      ++checked;
      const double e = std::abs(v - double(n) * vv) / (double(n) * vv);
      if (e > worst) worst = e, worst_label = l;
      if (l != 0) worst_nonzero = std::max(worst_nonzero, e);
    }
    {
      std::ofstream h(a.need("histogram"));
      h << "bin_lo_degrees,bin_hi_degrees,count\n";
      for (std::size_t b = 0; b < LC::Dihedral_angle_histogram::number_of_bins; ++b)
        h << b << "," << b + 1 << "," << r.histogram[b] << "\n";
    }
    const double tets = double(r.tetrahedra);
    append_result(a.need("result"),
                  {{"vertices", std::to_string(r.vertices)},
                   {"checked_tets", std::to_string(r.tetrahedra)},
                   {"dihedral_min", num(r.dihedral_min, 5)},
                   {"dihedral_max", num(r.dihedral_max, 5)},
                   {"pct_lt10", num(tets > 0 ? 100.0 * double(r.small_angle_tetrahedra) / tets : 0, 4)},
                   {"inverted", std::to_string(r.inverted_tetrahedra)},
                   {"flat", std::to_string(r.flat_tetrahedra)},
                   {"open_faces", std::to_string(r.open_faces)},
                   {"nonmanifold_faces", std::to_string(r.nonmanifold_faces)},
                   {"valid", r.valid() ? "yes" : "no"},
                   {"total_volume_error", num(r.volume_relative_error, 4)},
                   {"max_volume_error", num(worst, 4)},
                   {"max_volume_error_label", std::to_string(worst_label)},
                   {"max_volume_error_nonzero_labels", num(worst_nonzero, 4)},
                   {"labels_checked", std::to_string(checked)},
                   {"labels_without_tets", std::to_string(lost)},
                   {"volume_errors", per_label}});
  } catch (const std::exception& e) {
    std::cerr << "mesh_report: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
