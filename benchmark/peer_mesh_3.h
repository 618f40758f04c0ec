// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The CGAL Mesh_3 (5.5) setup shared by the peer benchmark
// (benchmark/peers.cpp) and test/test_mesh_3_interop.cpp: the types, a
// label image as the CGAL::Image_3 of a Labeled_mesh_domain_3, the criteria
// from one size, and Mesh_3's complex back as a Cleaved_mesh_3 in the
// image's coordinates (through from_c3t3).
//
// Including this header compiles Mesh_3 (one heavy translation unit: ~45 s
// and 3.3 GB); it goes with our own headers in the same translation unit.

#ifndef LC3_BENCHMARK_PEER_MESH_3_H
#define LC3_BENCHMARK_PEER_MESH_3_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>
#include <CGAL/Lattice_cleaving_3/c3t3_conversion.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <set>
#include <stdexcept>

namespace lc3_mesh_3 {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Mesh = CGAL::Cleaved_mesh_3<K>;

/// The triangulation, complex and criteria for one concurrency tag
/// (CGAL::Sequential_tag, or CGAL::Parallel_tag: needs CGAL_LINKED_WITH_TBB
/// and TBB linked, CGAL::TBB_support).
template <class Concurrency_tag>
struct Types {
  using Tr = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Concurrency_tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
};
using Tr = Types<CGAL::Sequential_tag>::Tr;
using C3t3 = Types<CGAL::Sequential_tag>::C3t3;
using Criteria = Types<CGAL::Sequential_tag>::Criteria;

/// A label image as Mesh_3 sees it.
struct Image {
  CGAL::Image_3 image;
  int background_value = 0;        ///< the value label 0 became (0: unchanged, Mesh_3's outside)
  std::array<double, 3> offset{};  ///< image coordinates = Mesh_3 coordinates + offset
};

/// The CGAL::Image_3 (8-bit, labels 0..255) of `in`. With `whole_box`, padded
/// by one voxel of value 0 on every side and label 0 mapped to an unused
/// value, so Mesh_3 meshes the whole image box, background included, like our
/// mesher (Labeled_mesh_domain_3 does not mesh value 0); without it, the
/// voxels as they are (label 0 is outside the domain).
inline Image image_3(const CGAL::Lattice_cleaving_3::Label_image& in, bool whole_box) {
  const std::set<std::int32_t> used(in.labels.begin(), in.labels.end());
  if (used.empty() || *used.begin() < 0 || *used.rbegin() > 255)
    throw std::runtime_error("labels must be in 0..255 for Mesh_3");
  Image r;
  const std::size_t pad = whole_box ? 1 : 0;
  if (whole_box) {
    r.background_value = 255;
    while (r.background_value > 0 && used.count(r.background_value)) --r.background_value;
    if (r.background_value == 0) throw std::runtime_error("no free label value for the background");
  }
  const std::size_t nx = in.dims[0] + 2 * pad, ny = in.dims[1] + 2 * pad, nz = in.dims[2] + 2 * pad;
  _image* im =
      _createImage(nx, ny, nz, 1, in.spacing[0], in.spacing[1], in.spacing[2], 1, WK_FIXED, SGN_UNSIGNED);
  auto* data = static_cast<unsigned char*>(im->data);
  std::fill(data, data + nx * ny * nz, 0);
  for (std::size_t k = 0; k < in.dims[2]; ++k)
    for (std::size_t j = 0; j < in.dims[1]; ++j)
      for (std::size_t i = 0; i < in.dims[0]; ++i) {
        const int l = in(i, j, k);
        data[(i + pad) + nx * ((j + pad) + ny * (k + pad))] =
            static_cast<unsigned char>(l == 0 ? r.background_value : l);
      }
  r.image = CGAL::Image_3(im);
  // Padded voxel (0,0,0) sits at the origin of the Image_3 (0), i.e. at in.origin - spacing.
  for (std::size_t d = 0; d < 3; ++d) r.offset[d] = in.origin[d] - double(pad) * in.spacing[d];
  return r;
}

/// The criteria of the peer benchmark from one size S (mm): facet_angle 30,
/// facet_size S, facet_distance (S/3 in the benchmark), cell_radius_edge_ratio
/// 3, cell_size S. `Criteria_` is the Mesh_criteria_3 of the triangulation
/// (Types<Tag>::Criteria).
template <class Criteria_ = Criteria>
Criteria_ criteria(double size, double facet_distance) {
  namespace P = CGAL::parameters;
  return Criteria_(P::facet_angle = 30, P::facet_size = size, P::facet_distance = facet_distance,
                   P::cell_radius_edge_ratio = 3, P::cell_size = size);
}

/// The cells of the complex as a mesh in the coordinates of the label image
/// `image` was made from, with label 0 restored; tetrahedra only (the
/// triangles from_c3t3 computes are dropped, as the peers' medit files have
/// none).
template <class C3t3_>
Mesh to_image_mesh(const C3t3_& c3t3, const Image& image) {
  Mesh m = CGAL::Lattice_cleaving_3::from_c3t3<K>(c3t3);
  for (auto& p : m.points)
    p = K::Point_3(p.x() + image.offset[0], p.y() + image.offset[1], p.z() + image.offset[2]);
  if (image.background_value != 0)
    for (auto& l : m.materials)
      if (l == image.background_value) l = 0;
  m.triangles.clear();
  m.triangle_materials.clear();
  return m;
}

}  // namespace lc3_mesh_3

#endif  // LC3_BENCHMARK_PEER_MESH_3_H
