// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::Lattice_cleaving_3::check_mesh(): validity and quality report of a
// Cleaved_mesh_3 (see doc/mesh_checker.md). Its JSON and text forms are
// written by <CGAL/Lattice_cleaving_3/IO/write_check_report.h>.

#ifndef CGAL_LATTICE_CLEAVING_3_CHECK_MESH_H
#define CGAL_LATTICE_CLEAVING_3_CHECK_MESH_H

#include <CGAL/Bbox_3.h>
#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Lattice_cleaving_3/mesh_faces.h>
#include <CGAL/Lattice_cleaving_3/quality.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {

/// Options of `check_mesh()`.
struct Mesh_check_options {
  /// Tetrahedra whose smallest dihedral angle is below this (degrees) are
  /// counted in `Mesh_check_report::small_angle_tetrahedra`.
  double min_dihedral_threshold = 10.0;
  /// Tetrahedra whose largest dihedral angle is above this (degrees) are
  /// counted in `Mesh_check_report::large_angle_tetrahedra`.
  double max_dihedral_threshold = 170.0;
  /// The domain box. Faces seen by one tetrahedron must lie on one of its
  /// six face planes; its volume is the reference for the total volume.
  /// Default: the bounding box of the mesh points.
  std::optional<CGAL::Bbox_3> box;
  /// Absolute tolerance of the "vertex on a box plane" test. 0 (the default)
  /// means exact comparison, right for meshers that put boundary vertices
  /// exactly on the box, as ours does.
  double box_tolerance = 0.0;
  /// Check the interface triangles against the tetrahedra.
  bool check_triangles = true;
  /// A face seen by one tetrahedron that is not on the box is an open face
  /// (a crack or hole: an error). With this option it counts as a boundary
  /// face instead when the triangle list holds it with `outside_material`
  /// on one side: for meshes whose boundary is no longer the box, such as
  /// the result of `strip_materials()`. Such a face without a triangle stays
  /// an open face, so cracks are still found. Needs `check_triangles`.
  bool boundary_triangles_close_faces = false;
  /// Keep at most this many human-readable problem descriptions.
  std::size_t max_messages = 20;
};

/// Tetrahedron count and volume of one material.
struct Material_statistics {
  std::size_t tetrahedra = 0;
  double volume = 0.0;
};

/// Result of `check_mesh()`. All counts are numbers of elements.
struct Mesh_check_report {
  // Sizes.
  std::size_t vertices = 0;
  std::size_t tetrahedra = 0;
  std::size_t triangles = 0;

  // Errors (any nonzero makes valid() false).
  std::size_t inverted_tetrahedra = 0;        ///< CGAL::orientation == NEGATIVE
  std::size_t flat_tetrahedra = 0;            ///< CGAL::orientation == COPLANAR
  std::size_t index_errors = 0;               ///< tetrahedra with an index >= number of points
  std::size_t repeated_index_tetrahedra = 0;  ///< tetrahedra with a vertex index twice
  bool material_count_mismatch = false;       ///< materials.size() != tetrahedra.size()
  std::size_t non_finite_vertices = 0;        ///< points with a NaN or infinite coordinate
  std::size_t duplicated_vertices = 0;        ///< points equal to an earlier point (all 3 coordinates ==)
  std::size_t nonmanifold_faces = 0;          ///< faces shared by more than two tetrahedra
  std::size_t open_faces = 0;                 ///< faces seen once that are not on the box (cracks, holes)

  // Warnings (reported, do not make the mesh invalid).
  std::size_t unreferenced_vertices = 0;  ///< points used by no tetrahedron
  std::size_t boundary_faces = 0;         ///< faces seen once, on the box
  std::size_t interface_faces = 0;        ///< faces between two tetrahedra of different materials

  // Interface triangles (see triangles_valid()).
  bool triangle_material_count_mismatch = false;    ///< triangle_materials.size() != triangles.size()
  std::size_t triangle_index_errors = 0;            ///< out-of-range or repeated index
  std::size_t triangles_not_faces = 0;              ///< triangles that are no face of any tetrahedron
  std::size_t duplicated_triangles = 0;             ///< triangles listed more than once
  std::size_t extra_triangles = 0;                  ///< triangles on a face between two tets of one material
  std::size_t missing_interface_triangles = 0;      ///< interface faces not listed in triangles
  std::size_t missing_boundary_triangles = 0;       ///< boundary faces not listed in triangles
  std::size_t inconsistent_triangle_materials = 0;  ///< {a,b} differs from the adjacent tets

  // Geometry.
  CGAL::Bbox_3 box;                    ///< the box used (given or bounding box of the points)
  double volume = 0.0;                 ///< sum of the signed tetrahedron volumes
  double box_volume = 0.0;             ///< volume of `box`
  double volume_relative_error = 0.0;  ///< |volume - box_volume| / box_volume
  std::map<int, Material_statistics> materials;

  // Quality.
  double dihedral_min = 0.0;  ///< over all valid tetrahedra, degrees
  double dihedral_max = 0.0;
  Dihedral_angle_histogram histogram;  ///< all six angles of every valid tetrahedron
  double min_dihedral_threshold = 10.0;
  double max_dihedral_threshold = 170.0;
  std::size_t small_angle_tetrahedra = 0;  ///< min dihedral < min_dihedral_threshold
  std::size_t large_angle_tetrahedra = 0;  ///< max dihedral > max_dihedral_threshold

  /// The first few problems found, one sentence each. Vertex, tetrahedron
  /// and triangle numbers are 1-based, as in the medit file.
  std::vector<std::string> messages;

  /// No inverted, flat, index, duplicate-vertex, non-manifold or crack error.
  bool valid() const {
    return inverted_tetrahedra == 0 && flat_tetrahedra == 0 && index_errors == 0 &&
           repeated_index_tetrahedra == 0 && !material_count_mismatch && non_finite_vertices == 0 &&
           duplicated_vertices == 0 && nonmanifold_faces == 0 && open_faces == 0;
  }

  /// The interface triangles are exactly the interface and boundary faces,
  /// each once, with the right material pairs.
  bool triangles_valid() const {
    return !triangle_material_count_mismatch && triangle_index_errors == 0 && triangles_not_faces == 0 &&
           duplicated_triangles == 0 && extra_triangles == 0 && missing_interface_triangles == 0 &&
           missing_boundary_triangles == 0 && inconsistent_triangle_materials == 0;
  }
};

namespace internal {

/// Neumaier's compensated sum: the total volume of 10M tetrahedra must still
/// match the box volume to ~1e-15, which plain summation does not guarantee.
class Compensated_sum {
 public:
  void add(double x) {
    const double t = sum_ + x;
    if (std::abs(sum_) >= std::abs(x))
      compensation_ += (sum_ - t) + x;
    else
      compensation_ += (x - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

inline double signed_volume(const Double_point_3& a, const Double_point_3& b, const Double_point_3& c,
                            const Double_point_3& d) {
  return dot(sub(b, a), cross(sub(c, a), sub(d, a))) / 6.0;
}

template <class K>
CGAL::Epick::Point_3 to_epick(const typename K::Point_3& p) {
  if constexpr (std::is_same<typename K::Point_3, CGAL::Epick::Point_3>::value) {
    return p;
  } else {
    return CGAL::Epick::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
}

class Message_log {
 public:
  Message_log(std::vector<std::string>& out, std::size_t max) : out_(out), max_(max) {}
  template <class... Args>
  void operator()(const Args&... args) {
    if (out_.size() >= max_) return;
    std::ostringstream s;
    (s << ... << args);
    out_.push_back(s.str());
  }

 private:
  std::vector<std::string>& out_;
  std::size_t max_;
};

}  // namespace internal

/// Checks a tetrahedral mesh: exact orientation of every tetrahedron,
/// index sanity, duplicated and unreferenced vertices, face conformity
/// (non-manifold faces, cracks and holes), volumes, dihedral angles, and the
/// consistency of the interface triangles. Runs in O(n log n) time with a few
/// bytes per face of extra memory (no map of faces); see doc/mesh_checker.md.
template <class K>
Mesh_check_report check_mesh(const Cleaved_mesh_3<K>& mesh, const Mesh_check_options& options = {}) {
  using namespace internal;
  using Index = typename Cleaved_mesh_3<K>::Index;
  constexpr int outside = Cleaved_mesh_3<K>::outside_material;

  Mesh_check_report r;
  Message_log log(r.messages, options.max_messages);
  const std::size_t nv = mesh.points.size();
  const std::size_t nt = mesh.tetrahedra.size();
  const std::size_t ntri = mesh.triangles.size();
  r.vertices = nv;
  r.tetrahedra = nt;
  r.triangles = ntri;
  r.min_dihedral_threshold = options.min_dihedral_threshold;
  r.max_dihedral_threshold = options.max_dihedral_threshold;

  if (mesh.materials.size() != nt) {
    r.material_count_mismatch = true;
    log(nt, " tetrahedra but ", mesh.materials.size(), " materials");
  }
  auto material_of = [&](std::size_t t) -> int {
    return t < mesh.materials.size() ? mesh.materials[t] : outside;
  };

  // Points as doubles, and the box.
  std::vector<Double_point_3> P(nv);
  for (std::size_t i = 0; i < nv; ++i) P[i] = to_double_point(mesh.points[i]);
  if (options.box) {
    r.box = *options.box;
  } else if (nv > 0) {
    double lo[3] = {P[0][0], P[0][1], P[0][2]}, hi[3] = {lo[0], lo[1], lo[2]};
    for (const auto& p : P)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], p[c]);
        hi[c] = std::max(hi[c], p[c]);
      }
    r.box = CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  } else {
    r.box = CGAL::Bbox_3(0, 0, 0, 0, 0, 0);
  }
  r.box_volume =
      (r.box.xmax() - r.box.xmin()) * (r.box.ymax() - r.box.ymin()) * (r.box.zmax() - r.box.zmin());

  // Per-tetrahedron checks. `usable[t]`: indices valid and distinct, so the
  // tetrahedron takes part in face matching and geometry.
  std::vector<char> usable(nt, 0);
  std::vector<char> referenced(nv, 0);
  Compensated_sum total_volume;
  std::map<int, Compensated_sum> material_volume;
  r.dihedral_min = std::numeric_limits<double>::infinity();
  r.dihedral_max = -std::numeric_limits<double>::infinity();
  int last_material = 0;
  Compensated_sum* last_sum = nullptr;
  Material_statistics* last_stats = nullptr;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& T = mesh.tetrahedra[t];
    bool in_range = true;
    for (Index v : T) {
      if (v >= nv)
        in_range = false;
      else
        referenced[v] = 1;
    }
    if (!in_range) {
      ++r.index_errors;
      log("tetrahedron ", t + 1, " has a vertex index outside [1, ", nv, "]");
      continue;
    }
    if (T[0] == T[1] || T[0] == T[2] || T[0] == T[3] || T[1] == T[2] || T[1] == T[3] || T[2] == T[3]) {
      ++r.repeated_index_tetrahedra;
      log("tetrahedron ", t + 1, " repeats a vertex index");
      continue;
    }
    usable[t] = 1;
    const CGAL::Orientation o =
        CGAL::orientation(to_epick<K>(mesh.points[T[0]]), to_epick<K>(mesh.points[T[1]]),
                          to_epick<K>(mesh.points[T[2]]), to_epick<K>(mesh.points[T[3]]));
    if (o == CGAL::NEGATIVE) {
      ++r.inverted_tetrahedra;
      log("tetrahedron ", t + 1, " is inverted (negative orientation)");
    } else if (o == CGAL::COPLANAR) {
      ++r.flat_tetrahedra;
      log("tetrahedron ", t + 1, " is flat (its four vertices are coplanar)");
    }
    const double vol = signed_volume(P[T[0]], P[T[1]], P[T[2]], P[T[3]]);
    total_volume.add(vol);
    // Neighbouring tetrahedra mostly share a material: look the map up only
    // when it changes (map nodes are stable, the pointers stay valid).
    const int m = material_of(t);
    if (m != last_material || last_sum == nullptr) {
      last_material = m;
      last_sum = &material_volume[m];
      last_stats = &r.materials[m];
    }
    last_sum->add(vol);
    ++last_stats->tetrahedra;

    const std::array<double, 6> a = dihedral_angles(P[T[0]], P[T[1]], P[T[2]], P[T[3]]);
    double lo = a[0], hi = a[0];
    for (double x : a) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      r.histogram.add(x);
    }
    r.dihedral_min = std::min(r.dihedral_min, lo);
    r.dihedral_max = std::max(r.dihedral_max, hi);
    if (lo < options.min_dihedral_threshold) ++r.small_angle_tetrahedra;
    if (hi > options.max_dihedral_threshold) ++r.large_angle_tetrahedra;
  }
  if (r.dihedral_min > r.dihedral_max) r.dihedral_min = r.dihedral_max = 0.0;  // no usable tetrahedron
  r.volume = total_volume.value();
  for (auto& mv : material_volume) r.materials[mv.first].volume = mv.second.value();
  r.volume_relative_error =
      r.box_volume > 0 ? std::abs(r.volume - r.box_volume) / r.box_volume : (r.volume == 0 ? 0.0 : 1.0);

  for (std::size_t v = 0; v < nv; ++v)
    if (!referenced[v]) ++r.unreferenced_vertices;
  if (r.unreferenced_vertices > 0) log(r.unreferenced_vertices, " vertices are used by no tetrahedron");

  // Duplicated vertices: sort indices by coordinates, compare neighbours
  // (non-finite points are left out: NaN would break the sort).
  {
    std::vector<Index> order;
    order.reserve(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      if (std::isfinite(P[i][0]) && std::isfinite(P[i][1]) && std::isfinite(P[i][2])) {
        order.push_back(static_cast<Index>(i));
      } else {
        ++r.non_finite_vertices;
        log("vertex ", i + 1, " has a non-finite coordinate");
      }
    }
    std::sort(order.begin(), order.end(), [&](Index a, Index b) { return P[a] < P[b]; });
    for (std::size_t i = 1; i < order.size(); ++i) {
      if (P[order[i]] == P[order[i - 1]]) {
        ++r.duplicated_vertices;
        log("vertices ", std::min(order[i], order[i - 1]) + 1, " and ", std::max(order[i], order[i - 1]) + 1,
            " have identical coordinates");
      }
    }
  }

  // Triangles: index sanity.
  const bool check_triangles = options.check_triangles;
  std::vector<char> triangle_usable(check_triangles ? ntri : 0, 0);
  if (check_triangles) {
    if (mesh.triangle_materials.size() != ntri) {
      r.triangle_material_count_mismatch = true;
      log(ntri, " triangles but ", mesh.triangle_materials.size(), " triangle material pairs");
    }
    for (std::size_t i = 0; i < ntri; ++i) {
      const auto& f = mesh.triangles[i];
      if (f[0] >= nv || f[1] >= nv || f[2] >= nv || f[0] == f[1] || f[0] == f[2] || f[1] == f[2]) {
        ++r.triangle_index_errors;
        log("triangle ", i + 1, " has an out-of-range or repeated vertex index");
      } else {
        triangle_usable[i] = 1;
      }
    }
  }

  // Faces.
  const CGAL::Bbox_3& box = r.box;
  const double tol = options.box_tolerance;
  auto on_plane = [tol](double x, double plane) { return std::abs(x - plane) <= tol; };
  auto face_on_box = [&](const std::array<std::uint32_t, 3>& f) {
    for (int c = 0; c < 3; ++c) {
      const double lo = c == 0 ? box.xmin() : c == 1 ? box.ymin() : box.zmin();
      const double hi = c == 0 ? box.xmax() : c == 1 ? box.ymax() : box.zmax();
      if (on_plane(P[f[0]][c], lo) && on_plane(P[f[1]][c], lo) && on_plane(P[f[2]][c], lo)) return true;
      if (on_plane(P[f[0]][c], hi) && on_plane(P[f[1]][c], hi) && on_plane(P[f[2]][c], hi)) return true;
    }
    return false;
  };
  static const std::vector<std::array<Index, 3>> no_triangles;
  const auto& triangles = check_triangles ? mesh.triangles : no_triangles;
  for_each_face_group(
      nv, mesh.tetrahedra, triangles, [&](std::size_t t) { return !usable[t]; },
      [&](std::size_t i) { return !triangle_usable[i]; },
      [&](const Face_entry* g, std::size_t n) {
        std::size_t tets = 0;
        while (tets < n && !g[tets].is_triangle()) ++tets;
        const std::size_t tris = n - tets;
        const auto face =
            tets > 0 ? tetrahedron_face(mesh.tetrahedra[g[0].index], g[0].local) : mesh.triangles[g[0].index];

        bool is_interface = false, is_boundary = false;
        if (tets > 2) {
          ++r.nonmanifold_faces;
          log("face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1, ") is shared by ", tets,
              " tetrahedra");
        } else if (tets == 1) {
          bool closed_by_triangle = false;
          if (options.boundary_triangles_close_faces && check_triangles &&
              mesh.triangle_materials.size() == ntri)
            for (std::size_t k = tets; k < n; ++k) {
              const auto& ab = mesh.triangle_materials[g[k].index];
              if (ab[0] == outside || ab[1] == outside) closed_by_triangle = true;
            }
          if (closed_by_triangle || face_on_box(face)) {
            ++r.boundary_faces;
            is_boundary = true;
          } else {
            ++r.open_faces;
            log("face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1, ") of tetrahedron ",
                g[0].index + 1, " has no neighbour and is not on the box (crack or hole)");
          }
        } else if (tets == 2 && material_of(g[0].index) != material_of(g[1].index)) {
          ++r.interface_faces;
          is_interface = true;
        }
        if (!check_triangles) return;

        if (tris == 0) {
          if (is_interface) {
            ++r.missing_interface_triangles;
            log("interface face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1,
                ") between tetrahedra ", g[0].index + 1, " and ", g[1].index + 1,
                " is not in the triangle list");
          } else if (is_boundary) {
            ++r.missing_boundary_triangles;
            log("boundary face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1, ") of tetrahedron ",
                g[0].index + 1, " is not in the triangle list");
          }
          return;
        }
        if (tris > 1) {
          r.duplicated_triangles += tris - 1;
          log("triangle ", g[tets + 1].index + 1, " repeats triangle ", g[tets].index + 1);
        }
        if (tets == 0) {
          r.triangles_not_faces += tris;
          log("triangle ", g[0].index + 1, " is not a face of any tetrahedron");
          return;
        }
        if (tets == 2 && !is_interface) {
          r.extra_triangles += tris;
          log("triangle ", g[tets].index + 1, " lies between two tetrahedra of material ",
              material_of(g[0].index));
          return;
        }
        if (tets > 2 || r.triangle_material_count_mismatch) return;
        // Expected {a, b}: the normal points from material a into material b.
        for (std::size_t k = tets; k < n; ++k) {
          const std::size_t i = g[k].index;
          const auto& tri = mesh.triangles[i];
          int into = outside, from = outside;
          for (std::size_t j = 0; j < tets; ++j) {
            const auto& T = mesh.tetrahedra[g[j].index];
            if (triangle_normal_points_into(tri, T, g[j].local))
              into = material_of(g[j].index);
            else
              from = material_of(g[j].index);
          }
          const auto& ab = mesh.triangle_materials[i];
          if (ab[0] != from || ab[1] != into) {
            ++r.inconsistent_triangle_materials;
            log("triangle ", i + 1, " has materials {", ab[0], ", ", ab[1], "} but its tetrahedra give {",
                from, ", ", into, "}");
          }
        }
      });
  return r;
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_CHECK_MESH_H
