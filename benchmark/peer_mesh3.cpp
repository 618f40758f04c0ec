// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// peer_mesh3: CGAL Mesh_3 (5.5) on the same label image (issue #6).
//
//   peer_mesh3 --input IMAGE.nrrd --mode calibrate --target-tets N --result FILE
//   peer_mesh3 --input IMAGE.nrrd --mode default|seeded|odt --size S --out MESH.mesh --result FILE
//
// The image is read with our reader and converted in memory to a
// CGAL::Image_3 (_createImage), padded by one voxel of value 0 on every
// side, with label 0 mapped to an unused value: so Mesh_3 meshes the whole
// image box, background included, like our mesher (Labeled_mesh_domain_3
// does not mesh value 0). The output is translated back to the image's
// coordinates and label 0 restored; the medit file has the tetrahedra only.
//
// Criteria from one size parameter S (mm): facet_angle 30, facet_size S,
// facet_distance S/3, cell_radius_edge_ratio 3, cell_size S.
// Modes:
//   calibrate  refinement only (no optimizers) with S chosen by a few
//              log-log secant ("bisection") steps so that the tet count is
//              within 2x of --target-tets (3 steps at most); prints S.
//   default    make_mesh_3 (perturb + exude, CGAL's default; their time
//              limits = the refinement time, so counts vary run to run).
//   seeded     initialize_triangulation_from_labeled_image (one seed per
//              connected component of every label) + refine_mesh_3
//              (perturb + exude).
//   odt        make_mesh_3 + ODT smoothing (max 10 iterations) + perturb +
//              exude (default initialisation: on Colin27 the seeded
//              initialisation gave 3x the tets of the default one at the
//              same size, and ODT on top of it did not fit the time budget).

#include "peer_common.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/initialize_triangulation_from_labeled_image.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
namespace LC = CGAL::Lattice_cleaving_3;
namespace P = CGAL::parameters;

struct Converted {
  CGAL::Image_3 image;
  int background_value = 0;  // the value label 0 became
};

Converted convert(const LC::Label_image& in) {
  std::set<std::int32_t> used(in.labels.begin(), in.labels.end());
  if (*used.begin() < 0 || *used.rbegin() > 255) throw std::runtime_error("labels must be in 0..255 for Mesh_3");
  int bg = 255;
  while (bg > 0 && used.count(bg)) --bg;
  if (bg == 0) throw std::runtime_error("no free label value for the background");
  const std::size_t nx = in.dims[0] + 2, ny = in.dims[1] + 2, nz = in.dims[2] + 2;
  _image* im = _createImage(nx, ny, nz, 1, in.spacing[0], in.spacing[1], in.spacing[2], 1, WK_FIXED, SGN_UNSIGNED);
  auto* data = static_cast<unsigned char*>(im->data);
  std::fill(data, data + nx * ny * nz, 0);
  for (std::size_t k = 0; k < in.dims[2]; ++k)
    for (std::size_t j = 0; j < in.dims[1]; ++j)
      for (std::size_t i = 0; i < in.dims[0]; ++i) {
        const int l = in(i, j, k);
        data[(i + 1) + nx * ((j + 1) + ny * (k + 1))] = static_cast<unsigned char>(l == 0 ? bg : l);
      }
  Converted c;
  c.image = CGAL::Image_3(im);
  c.background_value = bg;
  return c;
}

Criteria criteria_for(double s) {
  return Criteria(P::facet_angle = 30, P::facet_size = s, P::facet_distance = s / 3,
                  P::cell_radius_edge_ratio = 3, P::cell_size = s);
}

/// Writes the tetrahedra of the complex (medit, tets only), translated to the image's coordinates
/// (padded voxel (0,0,0) sits at origin - spacing) and with the background label restored.
std::size_t write_medit(const std::string& path, const C3t3& c3t3, const LC::Label_image& in, int bg) {
  const Tr& tr = c3t3.triangulation();
  std::unordered_map<Tr::Vertex_handle, std::size_t> index;
  std::vector<Tr::Vertex_handle> order;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    for (int i = 0; i < 4; ++i)
      if (index.emplace(c->vertex(i), order.size() + 1).second) order.push_back(c->vertex(i));
  std::ofstream out(path);
  out.imbue(std::locale::classic());
  out << std::setprecision(17);
  out << "MeshVersionFormatted 1\nDimension 3\nVertices\n" << order.size() << "\n";
  for (auto v : order) {
    const auto p = tr.point(v);
    out << CGAL::to_double(p.x()) + in.origin[0] - in.spacing[0] << " "
        << CGAL::to_double(p.y()) + in.origin[1] - in.spacing[1] << " "
        << CGAL::to_double(p.z()) + in.origin[2] - in.spacing[2] << " 0\n";
  }
  out << "Tetrahedra\n" << c3t3.number_of_cells_in_complex() << "\n";
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    // Triangulation_3 cells are positively oriented.
    for (int i = 0; i < 4; ++i) out << index[c->vertex(i)] << " ";
    const int l = int(c3t3.subdomain_index(c));
    out << (l == bg ? 0 : l) << "\n";
  }
  out << "Triangles\n0\nEnd\n";
  if (!out) throw std::runtime_error("cannot write " + path);
  return c3t3.number_of_cells_in_complex();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace lc3_bench;
  const Args a(argc, argv);
  try {
    const LC::Label_image in = LC::read_label_image(a.need("input"));
    const Converted conv = convert(in);
    const Domain domain = Domain::create_labeled_image_mesh_domain(conv.image);
    const std::string mode = a.need("mode");
    const std::string result = a.need("result");

    if (mode == "calibrate") {
      const double target = a.real("target-tets", 0);
      if (!(target > 0)) throw std::runtime_error("--target-tets needed");
      double box = 1;
      for (int d = 0; d < 3; ++d) box *= double(in.dims[std::size_t(d)]) * in.spacing[std::size_t(d)];
      // A regular tet of edge e has volume e^3/8.49; cell_size bounds the circumradius (0.61 e).
      double s = a.real("size", 0.61 * std::cbrt(8.49 * box / target));
      std::vector<std::pair<double, double>> tries;  // (s, tets)
      for (int step = 0; step < 4; ++step) {
        C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria_for(s), P::no_perturb(), P::no_exude());
        const double n = double(c3t3.number_of_cells_in_complex());
        std::cerr << "peer_mesh3: calibrate step " << step << ": size " << s << " -> " << n << " tets (target "
                  << target << ")\n";
        tries.emplace_back(s, n);
        if (n > target / 1.25 && n < target * 1.25) break;  // close enough: the final runs add/remove ~5-10%
        double slope = -3;                                   // tets ~ s^-3 (volume) ... s^-2 (surface)
        if (tries.size() >= 2) {
          const auto& [s0, n0] = tries[tries.size() - 2];
          const double sl = std::log(n / n0) / std::log(s / s0);
          if (std::isfinite(sl) && sl < -1 && sl > -4) slope = sl;
        }
        s *= std::pow(target / n, 1.0 / slope);
      }
      // The closest try.
      auto best = *std::min_element(tries.begin(), tries.end(), [&](const auto& x, const auto& y) {
        return std::abs(std::log(x.second / target)) < std::abs(std::log(y.second / target));
      });
      append_result(result, {{"size", num(best.first, 8)},
                             {"calibration_steps", std::to_string(tries.size())},
                             {"calibration_tets", num(best.second, 10)}});
      return 0;
    }

    const double s = a.real("size", 0);
    if (!(s > 0)) throw std::runtime_error("--size needed");
    const Criteria criteria = criteria_for(s);
    const double t0 = now_seconds();
    C3t3 c3t3;
    std::string settings;
    if (mode == "default") {
      c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria);
      settings = "make_mesh_3 default (perturb+exude)";
    } else if (mode == "seeded") {
      ::initialize_triangulation_from_labeled_image(c3t3, domain, conv.image, criteria, (unsigned char)0);
      CGAL::refine_mesh_3(c3t3, domain, criteria);
      settings = "seeded from the image + refine_mesh_3 (perturb+exude)";
    } else if (mode == "odt") {
      c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, P::odt(P::max_iteration_number = 10));
      settings = "make_mesh_3 + ODT (10 it.) + perturb + exude";
    } else {
      throw std::runtime_error("unknown --mode " + mode);
    }
    const double seconds = now_seconds() - t0;
    const std::size_t rss = peak_rss_bytes();
    const std::size_t tets = write_medit(a.need("out"), c3t3, in, conv.background_value);
    append_result(result, {{"mesher", "mesh3_" + mode},
                           {"settings", settings + ", size " + num(s, 4) + " mm (fs=cs=size, fd=size/3)"},
                           {"seconds", num(seconds)},
                           {"peak_rss_bytes", std::to_string(rss)},
                           {"tets", std::to_string(tets)}});
  } catch (const std::exception& e) {
    std::cerr << "peer_mesh3: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
