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
#include <CGAL/Lattice_cleaving_3/IO/parallel_output.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/mesh_faces.h>
#include <CGAL/Lattice_cleaving_3/quality.h>
#include <CGAL/number_utils.h>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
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

/// Neumaier's compensated sum (the serial checker's sum before it became
/// exact; kept for callers that want a fast, nearly exact running sum).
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

/// The exact sum of doubles, rounded once at the end (to nearest, ties to
/// even): a fixed-point accumulator in units of 2^-1074, the smallest
/// subnormal, so that every finite double is an integer in it. The result
/// does not depend on the order of the terms, nor on how partial sums are
/// split and combined: the checker sums the volumes of chunks of tetrahedra
/// on threads and gets the same bits for any number of threads. A NaN or
/// infinite term makes the sum NaN (as the compensated sum did). Adding a
/// term costs a few integer operations.
class Exact_sum {
 public:
  void add(double x) {
    if (x == 0) return;
    if (!std::isfinite(x)) {
      non_finite_ = true;
      return;
    }
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const bool negative = (bits >> 63) != 0;
    const unsigned exponent = unsigned((bits >> 52) & 0x7ff);
    std::uint64_t mantissa = bits & ((std::uint64_t(1) << 52) - 1);
    unsigned shift = 0;  // |x| = mantissa * 2^(shift - 1074)
    if (exponent != 0) {
      mantissa |= std::uint64_t(1) << 52;
      shift = exponent - 1;
    }
    const unsigned limb = shift / 32;
    const unsigned __int128 v = static_cast<unsigned __int128>(mantissa) << (shift % 32);
    const std::int64_t p0 = std::int64_t(std::uint64_t(v) & 0xffffffffu);
    const std::int64_t p1 = std::int64_t(std::uint64_t(v >> 32) & 0xffffffffu);
    const std::int64_t p2 = std::int64_t(std::uint64_t(v >> 64));
    if (negative) {
      d_[limb] -= p0;
      d_[limb + 1] -= p1;
      d_[limb + 2] -= p2;
    } else {
      d_[limb] += p0;
      d_[limb + 1] += p1;
      d_[limb + 2] += p2;
    }
    // Each limb moves by less than 2^32 per term: carry long before 2^63.
    if (++pending_ == (std::uint32_t(1) << 30)) normalize();
  }
  void add(const Exact_sum& other) {
    Exact_sum o = other;
    o.normalize();
    normalize();
    for (std::size_t i = 0; i < limbs; ++i) d_[i] += o.d_[i];
    non_finite_ = non_finite_ || o.non_finite_;
    normalize();
  }
  /// The sum rounded to the nearest double (ties to even); NaN if a term was
  /// not finite, +-infinity if the sum overflows.
  double value() const {
    if (non_finite_) return std::numeric_limits<double>::quiet_NaN();
    Exact_sum a = *this;
    a.normalize();
    const bool negative = a.d_[limbs - 1] < 0;
    if (negative) {
      for (auto& x : a.d_) x = -x;
      a.normalize();
    }
    std::size_t top = limbs;
    while (top > 0 && a.d_[top - 1] == 0) --top;
    if (top == 0) return 0.0;
    // Bit i of the magnitude (limbs are now in [0, 2^32)).
    auto bit = [&](std::ptrdiff_t i) -> std::uint64_t {
      return i < 0 ? 0 : (std::uint64_t(a.d_[std::size_t(i) / 32]) >> (std::size_t(i) % 32)) & 1u;
    };
    std::ptrdiff_t msb = std::ptrdiff_t(top - 1) * 32;
    for (std::uint64_t t = std::uint64_t(a.d_[top - 1]) >> 1; t != 0; t >>= 1) ++msb;
    double magnitude;
    if (msb < 53) {
      std::uint64_t m = 0;
      for (std::ptrdiff_t i = msb; i >= 0; --i) m = (m << 1) | bit(i);
      magnitude = std::ldexp(double(m), -1074);  // exact: m < 2^53
    } else {
      const std::ptrdiff_t low = msb - 52;  // the 53 bits [low, msb]
      std::uint64_t m = 0;
      for (std::ptrdiff_t i = msb; i >= low; --i) m = (m << 1) | bit(i);
      const bool round = bit(low - 1) != 0;
      bool sticky = false;
      for (std::ptrdiff_t i = low - 2; i >= 0 && !sticky; --i) {
        if (i % 32 == 31 && a.d_[std::size_t(i) / 32] == 0) {
          i -= 31;  // a zero limb
          continue;
        }
        sticky = bit(i) != 0;
      }
      std::ptrdiff_t e = low;
      if (round && (sticky || (m & 1u))) {
        if (++m == (std::uint64_t(1) << 53)) {
          m >>= 1;
          ++e;
        }
      }
      magnitude = std::ldexp(double(m), int(e) - 1074);  // exact, or infinity
    }
    return negative ? -magnitude : magnitude;
  }

 private:
  // 2^-1074 .. 2^1024 is 2098 bits; 72 limbs of 32 bits leave room for 2^32
  // terms and the sign.
  static constexpr std::size_t limbs = 72;
  void normalize() {
    for (std::size_t i = 0; i + 1 < limbs; ++i) {
      const std::int64_t low = d_[i] & 0xffffffff;
      d_[i + 1] += (d_[i] - low) / (std::int64_t(1) << 32);
      d_[i] = low;
    }
    pending_ = 0;
  }
  std::array<std::int64_t, limbs> d_{};
  std::uint32_t pending_ = 0;
  bool non_finite_ = false;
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

/// Appends `part` to `out` up to `max` messages: per-chunk messages taken in
/// chunk order are the first messages of the serial loop.
inline void append_messages(std::vector<std::string>& out, std::vector<std::string>& part, std::size_t max) {
  for (auto& m : part) {
    if (out.size() >= max) break;
    out.push_back(std::move(m));
  }
  std::vector<std::string>().swap(part);
}

/// What one chunk of a loop that counts and reports one kind of error gives.
struct Counted_chunk {
  std::size_t count = 0;
  std::vector<std::string> messages;
};

/// Combines per-chunk results in chunk order: `add(chunk)` for each chunk,
/// then its messages appended to `messages` up to `max` (so they are the first
/// messages of the serial loop); the chunks are freed.
template <class Chunk, class Add>
void combine_chunks(std::vector<Chunk>& chunks, std::vector<std::string>& messages, std::size_t max,
                    Add&& add) {
  for (auto& c : chunks) {
    add(c);
    append_messages(messages, c.messages, max);
  }
  std::vector<Chunk>().swap(chunks);
}

/// Tetrahedra per chunk of the checker's loops, and vertices per chunk of
/// its face matching. Fixed: the chunks, hence the results, never depend on
/// the number of threads.
constexpr std::size_t check_grain = 16384;
constexpr std::size_t check_vertex_grain = 4096;

/// What one chunk of tetrahedra contributes to the report.
struct Tetrahedron_chunk {
  std::size_t index_errors = 0, repeated = 0, inverted = 0, flat = 0, small = 0, large = 0;
  double dihedral_min = std::numeric_limits<double>::infinity();
  double dihedral_max = -std::numeric_limits<double>::infinity();
  Dihedral_angle_histogram histogram;
  Exact_sum volume;
  struct Material {
    int label;
    std::size_t tetrahedra;
    Exact_sum volume;
  };
  std::vector<Material> materials;  // in order of first appearance in the chunk
  std::vector<std::string> messages;
};

/// What one chunk of vertices of the face matching contributes.
struct Face_chunk {
  std::size_t nonmanifold = 0, boundary = 0, open = 0, interface = 0, missing_interface = 0,
              missing_boundary = 0, duplicated = 0, not_faces = 0, extra = 0, inconsistent = 0;
  std::vector<std::string> messages;
};

/// check_mesh() on the threads of the enclosing arena.
template <class K>
Mesh_check_report check_mesh_in_arena(const Cleaved_mesh_3<K>& mesh, const Mesh_check_options& options) {
  using Index = typename Cleaved_mesh_3<K>::Index;
  constexpr int outside = Cleaved_mesh_3<K>::outside_material;
  const std::size_t max_messages = options.max_messages;

  Mesh_check_report r;
  Message_log log(r.messages, max_messages);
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

  // Points as doubles, and the box: per-chunk extremes combined in chunk
  // order with the serial loop's std::min / std::max, which keep the first
  // of equal values (and, as the serial loop, a NaN only at the first point).
  std::vector<Double_point_3> P(nv);
  {
    using Extremes = std::array<double, 6>;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<Extremes> parts(number_of_chunks(nv, check_grain), Extremes{inf, inf, inf, -inf, -inf, -inf});
    parallel_chunks(nv, check_grain, [&](std::size_t b, std::size_t e) {
      Extremes& x = parts[b / check_grain];
      for (std::size_t i = b; i < e; ++i) {
        P[i] = to_double_point(mesh.points[i]);
        for (std::size_t c = 0; c < 3; ++c) {
          x[c] = std::min(x[c], P[i][c]);
          x[c + 3] = std::max(x[c + 3], P[i][c]);
        }
      }
    });
    if (options.box) {
      r.box = *options.box;
    } else if (nv > 0) {
      double lo[3] = {P[0][0], P[0][1], P[0][2]}, hi[3] = {lo[0], lo[1], lo[2]};
      for (const auto& x : parts)
        for (std::size_t c = 0; c < 3; ++c) {
          lo[c] = std::min(lo[c], x[c]);
          hi[c] = std::max(hi[c], x[c + 3]);
        }
      r.box = CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    } else {
      r.box = CGAL::Bbox_3(0, 0, 0, 0, 0, 0);
    }
  }
  r.box_volume =
      (r.box.xmax() - r.box.xmin()) * (r.box.ymax() - r.box.ymin()) * (r.box.zmax() - r.box.zmin());

  // Per-tetrahedron checks, in chunks. `usable[t]`: indices valid and
  // distinct, so the tetrahedron takes part in face matching and geometry.
  std::vector<char> usable(nt, 0);
  std::unique_ptr<std::atomic<unsigned char>[]> referenced(new std::atomic<unsigned char>[nv]());
  std::vector<Tetrahedron_chunk> tet_chunks(number_of_chunks(nt, check_grain));
  parallel_chunks(nt, check_grain, [&](std::size_t b, std::size_t e) {
    Tetrahedron_chunk& c = tet_chunks[b / check_grain];
    Message_log clog(c.messages, max_messages);
    Tetrahedron_chunk::Material* last = nullptr;
    for (std::size_t t = b; t < e; ++t) {
      const auto& T = mesh.tetrahedra[t];
      bool in_range = true;
      for (Index v : T) {
        if (v >= nv)
          in_range = false;
        else
          referenced[v].store(1, std::memory_order_relaxed);
      }
      if (!in_range) {
        ++c.index_errors;
        clog("tetrahedron ", t + 1, " has a vertex index outside [1, ", nv, "]");
        continue;
      }
      if (T[0] == T[1] || T[0] == T[2] || T[0] == T[3] || T[1] == T[2] || T[1] == T[3] || T[2] == T[3]) {
        ++c.repeated;
        clog("tetrahedron ", t + 1, " repeats a vertex index");
        continue;
      }
      usable[t] = 1;
      const CGAL::Orientation o =
          CGAL::orientation(to_epick<K>(mesh.points[T[0]]), to_epick<K>(mesh.points[T[1]]),
                            to_epick<K>(mesh.points[T[2]]), to_epick<K>(mesh.points[T[3]]));
      if (o == CGAL::NEGATIVE) {
        ++c.inverted;
        clog("tetrahedron ", t + 1, " is inverted (negative orientation)");
      } else if (o == CGAL::COPLANAR) {
        ++c.flat;
        clog("tetrahedron ", t + 1, " is flat (its four vertices are coplanar)");
      }
      const double vol = signed_volume(P[T[0]], P[T[1]], P[T[2]], P[T[3]]);
      c.volume.add(vol);
      // Neighbouring tetrahedra mostly share a material: search the chunk's
      // short list only when it changes.
      const int m = material_of(t);
      if (last == nullptr || last->label != m) {
        last = nullptr;
        for (auto& x : c.materials)
          if (x.label == m) last = &x;
        if (last == nullptr) {
          c.materials.push_back({m, 0, Exact_sum()});
          last = &c.materials.back();
        }
      }
      last->volume.add(vol);
      ++last->tetrahedra;

      const std::array<double, 6> a = dihedral_angles(P[T[0]], P[T[1]], P[T[2]], P[T[3]]);
      double lo = a[0], hi = a[0];
      for (double x : a) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        c.histogram.add(x);
      }
      c.dihedral_min = std::min(c.dihedral_min, lo);
      c.dihedral_max = std::max(c.dihedral_max, hi);
      if (lo < options.min_dihedral_threshold) ++c.small;
      if (hi > options.max_dihedral_threshold) ++c.large;
    }
  });
  // Combined in chunk order.
  r.dihedral_min = std::numeric_limits<double>::infinity();
  r.dihedral_max = -std::numeric_limits<double>::infinity();
  Exact_sum total_volume;
  std::map<int, Exact_sum> material_volume;
  combine_chunks(tet_chunks, r.messages, max_messages, [&](const Tetrahedron_chunk& c) {
    r.index_errors += c.index_errors;
    r.repeated_index_tetrahedra += c.repeated;
    r.inverted_tetrahedra += c.inverted;
    r.flat_tetrahedra += c.flat;
    r.small_angle_tetrahedra += c.small;
    r.large_angle_tetrahedra += c.large;
    r.dihedral_min = std::min(r.dihedral_min, c.dihedral_min);
    r.dihedral_max = std::max(r.dihedral_max, c.dihedral_max);
    r.histogram.add(c.histogram);
    total_volume.add(c.volume);
    for (const auto& m : c.materials) {
      r.materials[m.label].tetrahedra += m.tetrahedra;
      material_volume[m.label].add(m.volume);
    }
  });
  if (r.dihedral_min > r.dihedral_max) r.dihedral_min = r.dihedral_max = 0.0;  // no usable tetrahedron
  r.volume = total_volume.value();
  for (auto& mv : material_volume) r.materials[mv.first].volume = mv.second.value();
  r.volume_relative_error =
      r.box_volume > 0 ? std::abs(r.volume - r.box_volume) / r.box_volume : (r.volume == 0 ? 0.0 : 1.0);

  {
    std::vector<std::size_t> unreferenced(number_of_chunks(nv, check_grain), 0);
    parallel_chunks(nv, check_grain, [&](std::size_t b, std::size_t e) {
      std::size_t n = 0;
      for (std::size_t v = b; v < e; ++v)
        if (!referenced[v].load(std::memory_order_relaxed)) ++n;
      unreferenced[b / check_grain] = n;
    });
    for (std::size_t n : unreferenced) r.unreferenced_vertices += n;
  }
  referenced.reset();
  if (r.unreferenced_vertices > 0) log(r.unreferenced_vertices, " vertices are used by no tetrahedron");

  // Duplicated vertices: sort indices by coordinates (ties by index, so the
  // order is unique and the parallel sort gives the serial one), compare
  // neighbours (non-finite points are left out: NaN would break the sort).
  {
    struct Finite_chunk {
      std::vector<Index> finite;
      std::vector<std::string> messages;
    };
    std::vector<Finite_chunk> parts(number_of_chunks(nv, check_grain));
    parallel_chunks(nv, check_grain, [&](std::size_t b, std::size_t e) {
      Finite_chunk& c = parts[b / check_grain];
      Message_log clog(c.messages, max_messages);
      c.finite.reserve(e - b);
      for (std::size_t i = b; i < e; ++i) {
        if (std::isfinite(P[i][0]) && std::isfinite(P[i][1]) && std::isfinite(P[i][2]))
          c.finite.push_back(static_cast<Index>(i));
        else
          clog("vertex ", i + 1, " has a non-finite coordinate");
      }
    });
    std::vector<Index> order;
    order.reserve(nv);
    combine_chunks(parts, r.messages, max_messages, [&](Finite_chunk& c) {
      order.insert(order.end(), c.finite.begin(), c.finite.end());
      std::vector<Index>().swap(c.finite);
    });
    r.non_finite_vertices = nv - order.size();
    tbb::parallel_sort(order.begin(), order.end(),
                       [&](Index a, Index b) { return P[a] < P[b] || (!(P[b] < P[a]) && a < b); });
    std::vector<Counted_chunk> dup(number_of_chunks(order.size(), check_grain));
    parallel_chunks(order.size(), check_grain, [&](std::size_t b, std::size_t e) {
      auto& c = dup[b / check_grain];
      Message_log clog(c.messages, max_messages);
      for (std::size_t i = std::max<std::size_t>(b, 1); i < e; ++i) {
        if (P[order[i]] == P[order[i - 1]]) {
          ++c.count;
          clog("vertices ", std::min(order[i], order[i - 1]) + 1, " and ",
               std::max(order[i], order[i - 1]) + 1, " have identical coordinates");
        }
      }
    });
    combine_chunks(dup, r.messages, max_messages,
                   [&](const Counted_chunk& c) { r.duplicated_vertices += c.count; });
  }

  // Triangles: index sanity.
  const bool check_triangles = options.check_triangles;
  std::vector<char> triangle_usable(check_triangles ? ntri : 0, 0);
  if (check_triangles) {
    if (mesh.triangle_materials.size() != ntri) {
      r.triangle_material_count_mismatch = true;
      log(ntri, " triangles but ", mesh.triangle_materials.size(), " triangle material pairs");
    }
    std::vector<Counted_chunk> parts(number_of_chunks(ntri, check_grain));
    parallel_chunks(ntri, check_grain, [&](std::size_t b, std::size_t e) {
      auto& c = parts[b / check_grain];
      Message_log clog(c.messages, max_messages);
      for (std::size_t i = b; i < e; ++i) {
        const auto& f = mesh.triangles[i];
        if (f[0] >= nv || f[1] >= nv || f[2] >= nv || f[0] == f[1] || f[0] == f[2] || f[1] == f[2]) {
          ++c.count;
          clog("triangle ", i + 1, " has an out-of-range or repeated vertex index");
        } else {
          triangle_usable[i] = 1;
        }
      }
    });
    combine_chunks(parts, r.messages, max_messages,
                   [&](const Counted_chunk& c) { r.triangle_index_errors += c.count; });
  }

  // Faces, grouped per chunk of vertices (their smallest vertex).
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
  const bool pair_count_mismatch = r.triangle_material_count_mismatch;
  std::vector<Face_chunk> face_chunks(number_of_chunks(nv, check_vertex_grain));
  parallel_face_groups(
      nv, mesh.tetrahedra, triangles, [&](std::size_t t) { return !usable[t]; },
      [&](std::size_t i) { return !triangle_usable[i]; }, check_vertex_grain,
      [&](std::size_t chunk, const Face_entry* g, std::size_t n) {
        Face_chunk& c = face_chunks[chunk];
        Message_log clog(c.messages, max_messages);
        std::size_t tets = 0;
        while (tets < n && !g[tets].is_triangle()) ++tets;
        const std::size_t tris = n - tets;
        const auto face =
            tets > 0 ? tetrahedron_face(mesh.tetrahedra[g[0].index], g[0].local) : mesh.triangles[g[0].index];

        bool is_interface = false, is_boundary = false;
        if (tets > 2) {
          ++c.nonmanifold;
          clog("face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1, ") is shared by ", tets,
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
            ++c.boundary;
            is_boundary = true;
          } else {
            ++c.open;
            clog("face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1, ") of tetrahedron ",
                 g[0].index + 1, " has no neighbour and is not on the box (crack or hole)");
          }
        } else if (tets == 2 && material_of(g[0].index) != material_of(g[1].index)) {
          ++c.interface;
          is_interface = true;
        }
        if (!check_triangles) return;

        if (tris == 0) {
          if (is_interface) {
            ++c.missing_interface;
            clog("interface face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1,
                 ") between tetrahedra ", g[0].index + 1, " and ", g[1].index + 1,
                 " is not in the triangle list");
          } else if (is_boundary) {
            ++c.missing_boundary;
            clog("boundary face (", face[0] + 1, ", ", face[1] + 1, ", ", face[2] + 1, ") of tetrahedron ",
                 g[0].index + 1, " is not in the triangle list");
          }
          return;
        }
        if (tris > 1) {
          c.duplicated += tris - 1;
          clog("triangle ", g[tets + 1].index + 1, " repeats triangle ", g[tets].index + 1);
        }
        if (tets == 0) {
          c.not_faces += tris;
          clog("triangle ", g[0].index + 1, " is not a face of any tetrahedron");
          return;
        }
        if (tets == 2 && !is_interface) {
          c.extra += tris;
          clog("triangle ", g[tets].index + 1, " lies between two tetrahedra of material ",
               material_of(g[0].index));
          return;
        }
        if (tets > 2 || pair_count_mismatch) return;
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
            ++c.inconsistent;
            clog("triangle ", i + 1, " has materials {", ab[0], ", ", ab[1], "} but its tetrahedra give {",
                 from, ", ", into, "}");
          }
        }
      });
  combine_chunks(face_chunks, r.messages, max_messages, [&](const Face_chunk& c) {
    r.nonmanifold_faces += c.nonmanifold;
    r.boundary_faces += c.boundary;
    r.open_faces += c.open;
    r.interface_faces += c.interface;
    r.missing_interface_triangles += c.missing_interface;
    r.missing_boundary_triangles += c.missing_boundary;
    r.duplicated_triangles += c.duplicated;
    r.triangles_not_faces += c.not_faces;
    r.extra_triangles += c.extra;
    r.inconsistent_triangle_materials += c.inconsistent;
  });
  return r;
}

}  // namespace internal

/// Checks a tetrahedral mesh: exact orientation of every tetrahedron,
/// index sanity, duplicated and unreferenced vertices, face conformity
/// (non-manifold faces, cracks and holes), volumes, dihedral angles, and the
/// consistency of the interface triangles. Runs in O(n log n) time with a few
/// bytes per face of extra memory (no map of faces); see doc/mesh_checker.md.
///
/// Named parameter `CGAL::parameters::threads = n` (0, the default: all
/// hardware threads): the checks run on `n` threads, in fixed chunks whose
/// results are combined in chunk order, and the volumes are exact sums
/// rounded once, so the report (every count, number and message) is the same
/// for any `n` (doc/mesh_checker.md, section "Threads").
template <class K, class... NamedParameters,
          std::enable_if_t<internal::are_threads_parameters<NamedParameters...>, int> = 0>
Mesh_check_report check_mesh(const Cleaved_mesh_3<K>& mesh, const Mesh_check_options& options,
                             const NamedParameters&... np) {
  return internal::run_with_threads(internal::threads_parameter(np...),
                                    [&] { return internal::check_mesh_in_arena(mesh, options); });
}

/// check_mesh(mesh, Mesh_check_options(), np...).
template <class K, class... NamedParameters,
          std::enable_if_t<internal::are_threads_parameters<NamedParameters...>, int> = 0>
Mesh_check_report check_mesh(const Cleaved_mesh_3<K>& mesh, const NamedParameters&... np) {
  return check_mesh(mesh, Mesh_check_options(), np...);
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_CHECK_MESH_H
