// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Exact face matching on index meshes: groups the triangular faces of
// tetrahedra (and, optionally, a list of triangles) that have the same three
// vertex indices. Used by the mesh checker and the medit reader.

#ifndef CGAL_LATTICE_CLEAVING_3_MESH_FACES_H
#define CGAL_LATTICE_CLEAVING_3_MESH_FACES_H

#include <CGAL/Lattice_cleaving_3/internal/parallel.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Vertices of the face of a tetrahedron opposite its local vertex `f`,
/// ordered so that the face's normal (right-hand rule) points *out of* a
/// positively oriented tetrahedron.
inline std::array<std::uint32_t, 3> tetrahedron_face(const std::array<std::uint32_t, 4>& t, int f) {
  // (face, t[f]) must be an odd permutation of (t0,t1,t2,t3): then
  // orientation(face, t[f]) is NEGATIVE, t[f] lies behind the face.
  switch (f) {
    case 0:
      return {t[1], t[2], t[3]};
    case 1:
      return {t[0], t[3], t[2]};
    case 2:
      return {t[0], t[1], t[3]};
    default:
      return {t[0], t[2], t[1]};
  }
}

/// One element of a face group: either face `local` of tetrahedron `index`,
/// or triangle `index` of the triangle list (`local == -1`).
struct Face_entry {
  std::uint32_t index;
  int local;
  bool is_triangle() const { return local < 0; }
};

struct Face_bucket_key {
  std::uint64_t key;  // (middle vertex << 32) | largest vertex
  std::uint32_t id;
};

// The groups of one bucket (the face ids ids[begin, end), whose smallest
// vertex is the same), visited as visit(first, count). The bucket is sorted
// on (key, id), unique: the entries of a group come ordered by id,
// tetrahedron faces first, whatever order the bucket was filled in.
// (std::sort: stable_sort would allocate for every bucket.)
template <class Face_of, class Visit>
void visit_bucket_groups(std::uint32_t begin, std::uint32_t end, const std::vector<std::uint32_t>& ids,
                         const Face_of& face_of, std::uint32_t triangle_base,
                         std::vector<Face_bucket_key>& bucket, std::vector<Face_entry>& group,
                         Visit&& visit) {
  if (begin == end) return;
  bucket.clear();
  for (std::uint32_t k = begin; k < end; ++k) {
    auto f = face_of(ids[k]);
    std::sort(f.begin(), f.end());
    bucket.push_back({(std::uint64_t(f[1]) << 32) | f[2], ids[k]});
  }
  std::sort(bucket.begin(), bucket.end(), [](const Face_bucket_key& a, const Face_bucket_key& b) {
    return a.key < b.key || (a.key == b.key && a.id < b.id);
  });
  for (std::size_t i = 0; i < bucket.size();) {
    std::size_t j = i + 1;
    while (j < bucket.size() && bucket[j].key == bucket[i].key) ++j;
    group.clear();
    for (std::size_t k = i; k < j; ++k) {
      const std::uint32_t id = bucket[k].id;
      if (id < triangle_base)
        group.push_back({id / 4, static_cast<int>(id % 4)});
      else
        group.push_back({id - triangle_base, -1});
    }
    visit(static_cast<const Face_entry*>(group.data()), group.size());
    i = j;
  }
}

/// Groups all faces of `tetrahedra` (skipping the ones for which
/// `skip_tetrahedron(t)` is true) and all `triangles` (skipping
/// `skip_triangle(i)`) by their unordered vertex triple and calls
/// `visit(const Face_entry* first, std::size_t count)` once per distinct
/// triple. Entries of a group are in increasing order of (kind, index) with
/// tetrahedron faces first.
///
/// Exact (vertex indices, no geometry) and without any map of faces: faces are
/// bucketed by their smallest vertex with a counting sort (4 bytes per face),
/// then each bucket, a few dozen faces, is sorted on the packed 64-bit key of
/// the two other vertices. This is linear in the mesh size apart from the tiny
/// per-vertex sorts, and handles any number of vertices below 2^32.
/// All indices of non-skipped elements must be `< number_of_points` and
/// distinct within an element.
template <class Tetrahedra, class Triangles, class Skip_tetrahedron, class Skip_triangle, class Visitor>
void for_each_face_group(std::size_t number_of_points, const Tetrahedra& tetrahedra,
                         const Triangles& triangles, Skip_tetrahedron skip_tetrahedron,
                         Skip_triangle skip_triangle, Visitor visit) {
  const std::size_t nt = tetrahedra.size();
  const std::size_t ntri = triangles.size();
  // Face ids: 4*t + f for tetrahedron faces, 4*nt + i for triangle i.
  if (4 * static_cast<std::uint64_t>(nt) + ntri >= (std::uint64_t(1) << 32))
    throw std::length_error("for_each_face_group: more than 2^32 faces");
  const std::uint32_t triangle_base = static_cast<std::uint32_t>(4 * nt);

  auto face_of = [&](std::uint32_t id) -> std::array<std::uint32_t, 3> {
    if (id < triangle_base) {
      const auto& t = tetrahedra[id / 4];
      return tetrahedron_face({t[0], t[1], t[2], t[3]}, static_cast<int>(id % 4));
    }
    const auto& tr = triangles[id - triangle_base];
    return {tr[0], tr[1], tr[2]};
  };
  auto min_of = [](const std::array<std::uint32_t, 3>& f) { return std::min(f[0], std::min(f[1], f[2])); };

  // Counting sort of face ids by smallest vertex.
  std::vector<std::uint32_t> offsets(number_of_points + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    if (skip_tetrahedron(t)) continue;
    for (int f = 0; f < 4; ++f) ++offsets[min_of(face_of(static_cast<std::uint32_t>(4 * t + f))) + 1];
  }
  for (std::size_t i = 0; i < ntri; ++i) {
    if (skip_triangle(i)) continue;
    ++offsets[min_of(face_of(static_cast<std::uint32_t>(triangle_base + i))) + 1];
  }
  for (std::size_t v = 0; v < number_of_points; ++v) offsets[v + 1] += offsets[v];
  std::vector<std::uint32_t> ids(offsets[number_of_points]);
  {
    std::vector<std::uint32_t> cursor(offsets.begin(), offsets.end() - 1);
    for (std::size_t t = 0; t < nt; ++t) {
      if (skip_tetrahedron(t)) continue;
      for (int f = 0; f < 4; ++f) {
        const auto id = static_cast<std::uint32_t>(4 * t + f);
        ids[cursor[min_of(face_of(id))]++] = id;
      }
    }
    for (std::size_t i = 0; i < ntri; ++i) {
      if (skip_triangle(i)) continue;
      const auto id = static_cast<std::uint32_t>(triangle_base + i);
      ids[cursor[min_of(face_of(id))]++] = id;
    }
  }

  std::vector<Face_bucket_key> bucket;
  std::vector<Face_entry> group;
  for (std::size_t v = 0; v < number_of_points; ++v)
    visit_bucket_groups(offsets[v], offsets[v + 1], ids, face_of, triangle_base, bucket, group,
                        [&](const Face_entry* first, std::size_t count) { visit(first, count); });
}

/// The parallel form of for_each_face_group(), on the threads of the
/// enclosing arena: the same groups, with their entries in the same order,
/// but visited as `visit(chunk, const Face_entry* first, std::size_t count)`
/// where `chunk` is the index of the chunk `[chunk grain, (chunk + 1) grain)`
/// of vertices holding the group's smallest vertex. The groups of one chunk
/// are visited in the order for_each_face_group() visits them, by one thread;
/// chunks run concurrently. So per-chunk results taken in chunk order are
/// those of the serial loop, for any number of threads. Returns the number of
/// chunks, `ceil(number_of_points / grain)`.
///
/// The faces are bucketed by their smallest vertex with concurrent counters
/// (the order inside a bucket is then arbitrary), and each bucket is sorted on
/// (key, face id), a key unique to every face, so the grouping does not
/// depend on the scheduling.
template <class Tetrahedra, class Triangles, class Skip_tetrahedron, class Skip_triangle, class Visitor>
std::size_t parallel_face_groups(std::size_t number_of_points, const Tetrahedra& tetrahedra,
                                 const Triangles& triangles, Skip_tetrahedron skip_tetrahedron,
                                 Skip_triangle skip_triangle, std::size_t grain, Visitor visit) {
  const std::size_t nt = tetrahedra.size();
  const std::size_t ntri = triangles.size();
  if (4 * static_cast<std::uint64_t>(nt) + ntri >= (std::uint64_t(1) << 32))
    throw std::length_error("parallel_face_groups: more than 2^32 faces");
  const std::uint32_t triangle_base = static_cast<std::uint32_t>(4 * nt);
  grain = std::max<std::size_t>(1, grain);

  auto face_of = [&](std::uint32_t id) -> std::array<std::uint32_t, 3> {
    if (id < triangle_base) {
      const auto& t = tetrahedra[id / 4];
      return tetrahedron_face({t[0], t[1], t[2], t[3]}, static_cast<int>(id % 4));
    }
    const auto& tr = triangles[id - triangle_base];
    return {tr[0], tr[1], tr[2]};
  };
  auto min_of = [](const std::array<std::uint32_t, 3>& f) { return std::min(f[0], std::min(f[1], f[2])); };

  // Bucket sizes. The smallest vertex of a tetrahedron is the smallest of its
  // three faces through it, the second smallest that of the fourth face.
  std::unique_ptr<std::atomic<std::uint32_t>[]> counter(
      new std::atomic<std::uint32_t>[number_of_points + 1]());
  constexpr std::size_t element_grain = 16384;
  auto count_tetrahedra = [&](std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t) {
      if (skip_tetrahedron(t)) continue;
      std::array<std::uint32_t, 4> v = {tetrahedra[t][0], tetrahedra[t][1], tetrahedra[t][2],
                                        tetrahedra[t][3]};
      std::sort(v.begin(), v.end());
      counter[v[0]].fetch_add(3, std::memory_order_relaxed);
      counter[v[1]].fetch_add(1, std::memory_order_relaxed);
    }
  };
  auto count_triangles = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (skip_triangle(i)) continue;
      counter[min_of(face_of(static_cast<std::uint32_t>(triangle_base + i)))].fetch_add(
          1, std::memory_order_relaxed);
    }
  };
  parallel_chunks(nt, element_grain, count_tetrahedra);
  parallel_chunks(ntri, element_grain, count_triangles);
  std::vector<std::uint32_t> offsets(number_of_points + 1, 0);
  for (std::size_t v = 0; v < number_of_points; ++v) {
    offsets[v + 1] = offsets[v] + counter[v].load(std::memory_order_relaxed);
    counter[v].store(offsets[v], std::memory_order_relaxed);  // now the cursor of bucket v
  }
  std::vector<std::uint32_t> ids(offsets[number_of_points]);
  parallel_chunks(nt, element_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t) {
      if (skip_tetrahedron(t)) continue;
      for (int f = 0; f < 4; ++f) {
        const auto id = static_cast<std::uint32_t>(4 * t + f);
        ids[counter[min_of(face_of(id))].fetch_add(1, std::memory_order_relaxed)] = id;
      }
    }
  });
  parallel_chunks(ntri, element_grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (skip_triangle(i)) continue;
      const auto id = static_cast<std::uint32_t>(triangle_base + i);
      ids[counter[min_of(face_of(id))].fetch_add(1, std::memory_order_relaxed)] = id;
    }
  });
  counter.reset();

  parallel_chunks(number_of_points, grain, [&](std::size_t first, std::size_t last) {
    const std::size_t chunk = first / grain;
    std::vector<Face_bucket_key> bucket;
    std::vector<Face_entry> group;
    for (std::size_t v = first; v < last; ++v)
      visit_bucket_groups(offsets[v], offsets[v + 1], ids, face_of, triangle_base, bucket, group,
                          [&](const Face_entry* f, std::size_t count) { visit(chunk, f, count); });
  });
  return number_of_chunks(number_of_points, grain);
}

/// Parity of the permutation taking `(a[0..3])` to `(b[0..3])` (both made of
/// the same four distinct values): +1 even, -1 odd.
inline int permutation_parity(const std::array<std::uint32_t, 4>& a, const std::array<std::uint32_t, 4>& b) {
  std::array<int, 4> p{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (b[i] == a[j]) p[i] = j;
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (p[i] > p[j]) ++inversions;
  return inversions % 2 == 0 ? 1 : -1;
}

/// For a triangle `tri` that is a face of tetrahedron `t` (opposite local
/// vertex `f`): true if the triangle's normal points into `t`, assuming `t` is
/// positively oriented. Purely combinatorial, hence exact.
inline bool triangle_normal_points_into(const std::array<std::uint32_t, 3>& tri,
                                        const std::array<std::uint32_t, 4>& t, int f) {
  // orientation(tri0, tri1, tri2, t[f]) has the sign of the permutation from t.
  return permutation_parity(t, {tri[0], tri[1], tri[2], t[f]}) > 0;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_MESH_FACES_H
