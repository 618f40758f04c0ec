// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// The adaptive background mesh: a strongly balanced octree over the cell
// index space of the fine BCC lattice (cell = the finest cell size),
// tetrahedralised with the BCC tetrahedra of every leaf level and the
// bisected, quadrisected and pyramid transition tetrahedra between levels
// (Isosurface Stuffing, Labelle and Shewchuk 2007, which the paper adopts
// in section 3.7). A model of BackgroundMesh_3.
//
// Construction, all sparse (nothing is allocated per fine cell or per fine
// vertex; the cost follows the number of leaves):
//  1. top-down: blocks of 2^L fine cells tile the box; a block is split
//     while it sticks out of the box or the refinement predicate asks for
//     it (sizing field, homogeneity: octree_refinement.h);
//  2. 2:1 strong balance: leaves sharing a face, an edge or a corner differ
//     by at most one level (a ripple over a work list: only splits);
//  3. tetrahedra per leaf B of level l with centre c, face by face:
//     - neighbour leaf of the same level with centre c': BCC tetrahedra
//       (c, c', P, Q) for each edge PQ of the face, bisected at the edge
//       midpoint when a finer leaf touches that edge;
//     - four finer neighbours: quadrisected tetrahedra (c, f, P, m) for
//       each half edge Pm (f: the face centre);
//     - a coarser neighbour: the face, a quarter of the neighbour's face,
//       split by its diagonal through the neighbour's face centre (two
//       tetrahedra from c; they match the neighbour's quadrisected ones);
//     - the box: the box-clipped tetrahedra (c, f, P, Q) (or half edges).
//     At level 0 this is exactly the clipped BCC lattice of BCC_lattice_3.
//  4. vertices: the integer half-cell coordinates of the used points,
//     sorted and made unique (z, then y, then x): deterministic dense ids.
//
// In parallel (doc/parallel.md): refinement level by level over the
// blocks of a level, its leaves and split blocks written at prefix-sum
// offsets; balance level by level, the search for too coarse neighbours
// and the splits (the union of the blocks to split, found on the frozen
// index) in parallel, only the erasure of split leaves from the index
// serial; the hash tables' rehashes; tetrahedra per leaf in chunks
// concatenated in leaf order. The leaves of the refinement and of
// the balance are sets (the coarsest balanced refinement is unique) and
// are sorted, so no order of work shows in the result.

#ifndef CGAL_LATTICE_CLEAVING_3_INTERNAL_OCTREE_LATTICE_3_H
#define CGAL_LATTICE_CLEAVING_3_INTERNAL_OCTREE_LATTICE_3_H

#include <CGAL/Lattice_cleaving_3/internal/background_mesh.h>
#include <CGAL/Lattice_cleaving_3/internal/geometry.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/internal/tetrahedron_incidence.h>
#include <CGAL/assertions.h>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Open-addressing hash map from 64-bit keys to 32-bit values (linear
/// probing, erase by backward shift): the octree's leaf index, queried a few
/// dozen times per leaf, several times faster than std::unordered_map. Keys
/// are never ~0. The keys are atomics (relaxed: plain loads and stores on
/// the usual targets) so that distinct keys can be inserted concurrently
/// into a reserved table (insert_concurrent, and the rehash); the slots a
/// key lands in may then depend on the threads, but no answer of find()
/// does (linear probing and backward-shift erasure are correct for any
/// order of insertion, and nothing iterates over the slots).
class Leaf_hash {
 public:
  static constexpr std::uint64_t empty = ~std::uint64_t(0);
  static constexpr std::uint32_t missing = 0xffffffffu;

  void reserve(std::size_t n) {
    std::size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    if (cap > capacity_) rehash(cap);
  }
  std::size_t size() const { return size_; }
  std::uint32_t find(std::uint64_t key) const {
    if (capacity_ == 0) return missing;
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      const std::uint64_t k = load(i);
      if (k == key) return values_[i];
      if (k == empty) return missing;
    }
  }
  void insert(std::uint64_t key, std::uint32_t value) {
    if (2 * (size_ + 1) > capacity_) rehash(std::max<std::size_t>(16, 2 * capacity_));
    std::size_t i = slot(key);
    while (load(i) != empty && load(i) != key) i = (i + 1) & mask_;
    if (load(i) == empty) ++size_;
    store(i, key);
    values_[i] = value;
  }
  /// insert() of a key that is not in the table, safe against concurrent
  /// calls with other such keys; reserve(size() + all of them) first, and
  /// add_count(how many) after.
  void insert_concurrent(std::uint64_t key, std::uint32_t value) {
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      std::uint64_t expected = empty;
      if (keys_[i].compare_exchange_strong(expected, key, std::memory_order_relaxed)) {
        values_[i] = value;
        return;
      }
    }
  }
  void add_count(std::size_t n) { size_ += n; }
  void erase(std::uint64_t key) {
    if (capacity_ == 0) return;
    std::size_t i = slot(key);
    while (load(i) != key) {
      if (load(i) == empty) return;
      i = (i + 1) & mask_;
    }
    // Backward-shift deletion keeps every probe chain unbroken.
    for (std::size_t j = (i + 1) & mask_; load(j) != empty; j = (j + 1) & mask_) {
      const std::size_t home = slot(load(j));
      if (((j - home) & mask_) >= ((j - i) & mask_)) {
        store(i, load(j));
        values_[i] = values_[j];
        i = j;
      }
    }
    store(i, empty);
    --size_;
  }

 private:
  std::uint64_t load(std::size_t i) const { return keys_[i].load(std::memory_order_relaxed); }
  void store(std::size_t i, std::uint64_t k) { keys_[i].store(k, std::memory_order_relaxed); }
  std::size_t slot(std::uint64_t key) const {
    key ^= key >> 31;
    key *= 0x9e3779b97f4a7c15ull;
    key ^= key >> 29;
    return std::size_t(key) & mask_;
  }
  /// The new table's slots cleared and the old keys moved in, both in
  /// parallel (the values of empty slots are never read: not initialised).
  void rehash(std::size_t cap) {
    std::unique_ptr<std::atomic<std::uint64_t>[]> old_keys(new std::atomic<std::uint64_t>[cap]);
    std::unique_ptr<std::uint32_t[]> old_values(new std::uint32_t[cap]);
    parallel_chunks(cap, std::size_t(1) << 16, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) old_keys[i].store(empty, std::memory_order_relaxed);
    });
    old_keys.swap(keys_);
    old_values.swap(values_);
    const std::size_t old_capacity = capacity_;
    capacity_ = cap;
    mask_ = cap - 1;
    parallel_chunks(old_capacity, std::size_t(1) << 14, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const std::uint64_t k = old_keys[i].load(std::memory_order_relaxed);
        if (k != empty) insert_concurrent(k, old_values[i]);
      }
    });
  }
  std::unique_ptr<std::atomic<std::uint64_t>[]> keys_;
  std::unique_ptr<std::uint32_t[]> values_;
  std::size_t capacity_ = 0, mask_ = 0, size_ = 0;
};

/// An aligned block of 2^level fine cells per axis, low corner (i, j, k).
struct Octree_block {
  std::uint32_t i, j, k;
  int level;
};

class Octree_lattice_3 {
 public:
  using Key = std::uint64_t;  // half-cell coordinates, 21 bits each: x | y << 21 | z << 42
  static constexpr int coordinate_bits = 21;
  static constexpr int max_levels = 15;  // block keys hold the level in 4 bits

  /// Tag of the constructor that stops after the leaves.
  struct Leaves_only {};

  Octree_lattice_3() = default;

  /// The fine lattice is that of BCC_lattice_3(lo, hi, h). `split(block)`
  /// is asked for every block inside the box of level >= 1, top-down; the
  /// coarsest level is max_level (capped by the box). Interfaces are cleaved
  /// in whatever leaf they fall, transition tetrahedra included
  /// (doc/algorithm.md, section 5). Throws std::length_error when the fine
  /// lattice has 2^20 cells or more on an axis.
  ///
  /// With `align` > 0 the number of fine cells on each axis is rounded up to
  /// a multiple of the largest power of two up to 2^align that adds at most
  /// 5% (the cell shrinks to match): a block sticking out of the box is
  /// split down to blocks that fit, so an unaligned far face would carry a
  /// layer of finest leaves (and their balance) wherever the data is.
  template <class Split>
  Octree_lattice_3(const Vec3& lo, const Vec3& hi, double h, int max_level, Split&& split, int align = 0)
      : Octree_lattice_3(Leaves_only(), lo, hi, h, max_level, split, align) {
    tetrahedralise();
  }

  /// Only the leaves (refined and balanced), no tetrahedra: what a size
  /// prediction needs (leaves_per_level()), at a fraction of the cost.
  ///
  /// A prediction that only has to show that the octree is too large stops
  /// early: once it is known to have more than `max_leaves` leaves (the
  /// leaves so far and the blocks still to refine, each at least one leaf;
  /// the balance only splits), the refinement stops and truncated() is
  /// true. leaves_per_level() then counts those leaves and blocks at their
  /// levels: a lower bound of the full octree's, in that any weight per
  /// leaf whose 8 children together weigh at least as much as their parent
  /// gives a smaller total (predicted_tetrahedra's: 8 x 12.1 > 17.5). A
  /// truncated octree cannot be completed.
  template <class Split>
  Octree_lattice_3(Leaves_only, const Vec3& lo, const Vec3& hi, double h, int max_level, Split&& split,
                   int align = 0, std::size_t max_leaves = std::numeric_limits<std::size_t>::max())
      : lo_(lo), hi_(hi), n_(fine_cells(lo, hi, h, align)) {
    for (std::size_t a = 0; a < 3; ++a) h_[a] = (hi[a] - lo[a]) / double(n_[a]);
    max_level_ = std::max(0, std::min(max_level, max_levels));
    while (max_level_ > 0 && (std::uint32_t(1) << max_level_) > std::max({n_[0], n_[1], n_[2]})) --max_level_;
    refine(split, max_leaves);
    truncated_ = truncated_ || leaves_.size() > max_leaves;
    if (!truncated_) balance();
    split_ = Leaf_hash();  // only refinement and balance need it
    count_levels();
  }

  /// Adds the tetrahedra to an octree built with Leaves_only (no-op when it
  /// has them): the same background mesh as the full constructor gives.
  void complete() {
    if (truncated_) throw std::logic_error("octree lattice: a truncated size prediction cannot be completed");
    if (tets_.empty()) tetrahedralise();
  }

  /// Whether the refinement stopped at `max_leaves` (the Leaves_only
  /// constructor): leaves_per_level() is then a lower bound.
  bool truncated() const { return truncated_; }

  /// The fine cells per axis of the octree lattice of cell h over [lo, hi]
  /// (see the constructor for `align`).
  static std::array<std::uint32_t, 3> fine_cells(const Vec3& lo, const Vec3& hi, double h, int align = 0) {
    std::array<std::uint32_t, 3> n{};
    for (std::size_t a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      if (!(extent > 0)) throw std::invalid_argument("octree lattice: empty box");
      double cells = std::max(1.0, std::ceil(extent / h * (1 - 1e-12)));
      for (int m = std::min(align, max_levels); m > 0; --m) {
        const double block = double(std::uint64_t(1) << m), rounded = std::ceil(cells / block) * block;
        if (rounded <= 1.05 * cells) {
          cells = rounded;
          break;
        }
      }
      if (!(cells < double(1u << (coordinate_bits - 1))))
        throw std::length_error("octree lattice: more than 2^20 fine cells along one axis");
      n[a] = std::uint32_t(cells);
    }
    return n;
  }

  /// The fine cell size per axis that goes with fine_cells().
  static Vec3 fine_spacing(const Vec3& lo, const Vec3& hi, double h, int align = 0) {
    const auto n = fine_cells(lo, hi, h, align);
    Vec3 s;
    for (std::size_t a = 0; a < 3; ++a) s[a] = (hi[a] - lo[a]) / double(n[a]);
    return s;
  }

  // ------------------------------------------------ BackgroundMesh_3
  std::uint64_t number_of_vertices() const { return keys_.size(); }
  std::uint64_t number_of_tetrahedra() const { return tets_.size(); }
  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }

  std::array<std::int64_t, 3> half_coordinates(Vertex_id v) const { return decode(keys_[std::size_t(v)]); }

  Vec3 position(Vertex_id v) const {
    const auto c = half_coordinates(v);
    Vec3 p;
    for (std::size_t a = 0; a < 3; ++a)
      p[a] = c[a] == 2 * std::int64_t(n_[a]) ? hi_[a] : lo_[a] + 0.5 * double(c[a]) * h_[a];
    return p;
  }

  unsigned fixed_axes(Vertex_id v) const {
    const auto c = half_coordinates(v);
    unsigned m = 0;
    for (std::size_t a = 0; a < 3; ++a)
      if (c[a] == 0 || c[a] == 2 * std::int64_t(n_[a])) m |= 1u << a;
    return m;
  }

  std::array<Vertex_id, 4> tetrahedron(Tet_id t) const {
    const auto& x = tets_[std::size_t(t)];
    return {x[0], x[1], x[2], x[3]};
  }

  template <class F, class Progress>
  void for_each_tetrahedron(F&& f, Progress&& progress) const {
    const std::size_t n = tets_.size(), step = std::max<std::size_t>(1, n / 64);
    for (std::size_t t = 0; t < n; ++t) {
      if (t % step == 0) progress(double(t) / double(n));
      f(Tet_id(t), tetrahedron(Tet_id(t)));
    }
  }

  void incident_tetrahedra(Vertex_id v, std::vector<Tet_id>& out) const {
    CGAL_assertion(!incident_start_.empty());
    for (std::uint32_t i = incident_start_[std::size_t(v)]; i < incident_start_[std::size_t(v) + 1]; ++i)
      out.push_back(incident_[i]);
  }

  /// Frees the vertex-to-tetrahedron incidence (4 bytes per corner), which
  /// only snap-and-warp reads: the output stage, the memory peak of a run,
  /// then runs without it. incident_tetrahedra is not called after this.
  void release_incidence() {
    std::vector<std::uint32_t>().swap(incident_start_);
    std::vector<std::uint32_t>().swap(incident_);
  }

  Edge_class edge_class(Vertex_id a, Vertex_id b) const {
    return edge_class_of(half_coordinates(a), half_coordinates(b));
  }

  int box_face(Tet_id t, const std::array<Vertex_id, 4>&) const { return box_face_[std::size_t(t)]; }

  // ------------------------------------------------ statistics
  const std::array<std::uint32_t, 3>& cells() const { return n_; }
  const Vec3& spacing() const { return h_; }
  int max_level() const { return used_level_; }
  std::size_t number_of_leaves() const { return leaves_.size(); }
  /// Leaves and tetrahedra per level (index = level).
  const std::vector<std::uint64_t>& leaves_per_level() const { return leaves_per_level_; }
  const std::vector<std::uint64_t>& tetrahedra_per_level() const { return tets_per_level_; }
  std::size_t memory_bytes() const {
    return keys_.capacity() * sizeof(Key) + tets_.capacity() * sizeof(tets_[0]) + box_face_.capacity() +
           incident_start_.capacity() * 4 + incident_.capacity() * 4 +
           leaves_.capacity() * sizeof(Octree_block);
  }

  /// Level of the leaf holding fine cell (i, j, k), -1 outside the box.
  int leaf_level(std::int64_t i, std::int64_t j, std::int64_t k) const {
    if (!in_box(i, j, k)) return -1;
    for (int m = 0; m <= max_level_; ++m)
      if (in_leaf_of_level(i, j, k, m)) return m;
    return -1;  // not reached: the leaves tile the box
  }

  /// The leaves; in (k, j, i) order of their low corners once the
  /// tetrahedra are built.
  const std::vector<Octree_block>& leaves() const { return leaves_; }

 private:
  static Key encode(std::int64_t x, std::int64_t y, std::int64_t z) {
    return Key(x) | (Key(y) << coordinate_bits) | (Key(z) << (2 * coordinate_bits));
  }
  static std::array<std::int64_t, 3> decode(Key k) {
    const Key mask = (Key(1) << coordinate_bits) - 1;
    return {std::int64_t(k & mask), std::int64_t((k >> coordinate_bits) & mask),
            std::int64_t(k >> (2 * coordinate_bits))};
  }
  static std::uint64_t block_key(std::uint32_t i, std::uint32_t j, std::uint32_t k, int level) {
    return std::uint64_t(i) | (std::uint64_t(j) << 20) | (std::uint64_t(k) << 40) |
           (std::uint64_t(level) << 60);
  }
  bool inside(const Octree_block& b) const {
    const std::uint32_t s = std::uint32_t(1) << b.level;
    return b.i + s <= n_[0] && b.j + s <= n_[1] && b.k + s <= n_[2];
  }

  /// Top-down, one level at a time: the blocks of a level are asked in
  /// parallel (`split` must answer concurrent calls).
  template <class Split>
  void refine(Split& split, std::size_t max_leaves) {
    const std::uint32_t S = std::uint32_t(1) << max_level_;
    std::vector<Octree_block> level;
    for (std::uint32_t k = 0; k < n_[2]; k += S)
      for (std::uint32_t j = 0; j < n_[1]; j += S)
        for (std::uint32_t i = 0; i < n_[0]; i += S) level.push_back({i, j, k, max_level_});
    while (!level.empty()) {
      if (leaves_.size() + level.size() > max_leaves) {
        // Counted only (count_levels reads leaves_), never indexed.
        leaves_.insert(leaves_.end(), level.begin(), level.end());
        truncated_ = true;
        return;
      }
      // The blocks of a level share it; at level 0 they are all leaves, and
      // most of the octree's leaves (the prediction's peak memory): no
      // gather for them.
      if (level.front().level == 0) {
        add_leaves(level);
        break;
      }
      // Leaves, split blocks, and the children of split blocks, in block order.
      enum Kind : std::uint8_t { LEAF, SPLIT, CHILD };
      const auto next = parallel_gather<std::pair<Octree_block, Kind>>(
          level.size(), 256,
          [&](std::size_t b, std::size_t e, std::vector<std::pair<Octree_block, Kind>>& out) {
            for (std::size_t x = b; x < e; ++x) {
              const Octree_block& block = level[x];
              if (block.level > 0 && (!inside(block) || split(block))) {
                out.push_back({block, SPLIT});
                const std::uint32_t h = std::uint32_t(1) << (block.level - 1);
                for (int c = 0; c < 8; ++c) {
                  const Octree_block child{block.i + ((c & 1) ? h : 0), block.j + ((c & 2) ? h : 0),
                                           block.k + ((c & 4) ? h : 0), block.level - 1};
                  if (child.i < n_[0] && child.j < n_[1] && child.k < n_[2]) out.push_back({child, CHILD});
                }
              } else {
                out.push_back({block, LEAF});
              }
            }
          });
      // Each kind counted per chunk of `next`, then every entry written at
      // its offset in parallel: the next level and the leaves in the order
      // of `next`, as a serial pass gives them.
      const std::size_t grain = std::size_t(1) << 12, chunks = number_of_chunks(next.size(), grain);
      std::vector<std::array<std::size_t, 3>> offsets(chunks + 1, {0, 0, 0});
      parallel_chunks(next.size(), grain, [&](std::size_t b, std::size_t e) {
        auto& c = offsets[b / grain + 1];
        for (std::size_t x = b; x < e; ++x) ++c[next[x].second];
      });
      for (std::size_t c = 0; c < chunks; ++c)
        for (std::size_t k = 0; k < 3; ++k) offsets[c + 1][k] += offsets[c][k];
      const std::array<std::size_t, 3> total = offsets[chunks];
      std::vector<Octree_block> children(total[CHILD]);
      const std::size_t first = leaves_.size();
      reserve_leaves(total[LEAF]);
      leaves_.resize(first + total[LEAF]);
      split_.reserve(split_.size() + total[SPLIT]);
      parallel_chunks(next.size(), grain, [&](std::size_t b, std::size_t e) {
        std::array<std::size_t, 3> at = offsets[b / grain];
        for (std::size_t x = b; x < e; ++x) {
          const Octree_block& block = next[x].first;
          const std::uint64_t key = block_key(block.i, block.j, block.k, block.level);
          if (next[x].second == CHILD) {
            children[at[CHILD]++] = block;
          } else if (next[x].second == SPLIT) {
            split_.insert_concurrent(key, 0);
          } else {
            leaves_[first + at[LEAF]] = block;
            leaf_index_.insert_concurrent(key, std::uint32_t(first + at[LEAF]));
            ++at[LEAF];
          }
        }
      });
      leaf_index_.add_count(total[LEAF]);
      split_.add_count(total[SPLIT]);
      level.swap(children);
    }
  }

  /// Room for `more` leaves (exact: the doubling of push_back would
  /// overshoot by up to the octree's size).
  void reserve_leaves(std::size_t more) {
    leaves_.reserve(leaves_.size() + more);
    leaf_index_.reserve(leaf_index_.size() + more);
  }

  /// add_leaf() of every block of `blocks` (none of them a leaf yet), in
  /// parallel.
  void add_leaves(const std::vector<Octree_block>& blocks) {
    reserve_leaves(blocks.size());
    const std::size_t first = leaves_.size();
    leaves_.resize(first + blocks.size());
    parallel_chunks(blocks.size(), 1 << 12, [&](std::size_t b, std::size_t e) {
      for (std::size_t x = b; x < e; ++x) {
        const Octree_block& c = blocks[x];
        leaves_[first + x] = c;
        leaf_index_.insert_concurrent(block_key(c.i, c.j, c.k, c.level), std::uint32_t(first + x));
      }
    });
    leaf_index_.add_count(blocks.size());
  }

  /// The leaf of level >= min_level holding fine cell c, or -1.
  std::int64_t coarse_leaf_at(std::uint32_t i, std::uint32_t j, std::uint32_t k, int min_level) const {
    for (int m = min_level; m <= max_level_; ++m) {
      const std::uint32_t it = leaf_index_.find(block_key(i >> m << m, j >> m << m, k >> m << m, m));
      if (it != Leaf_hash::missing) return std::int64_t(it);
    }
    return -1;
  }

  /// 2:1 strong balance by splitting, one level at a time from the finest.
  /// A leaf of level >= l + 2 next to a leaf B of level l is next to B's
  /// parent P and holds P's whole neighbouring block of level l + 1 (it is
  /// aligned); conversely, once the finer levels are balanced, every child
  /// of P facing such a leaf is a leaf of level l. So for every parent P of
  /// level-l leaves and each of its 26 neighbouring blocks of level l + 1,
  /// the leaf of level >= l + 2 holding that block is split, and so is its
  /// child holding the block, down to level l + 1. Every split is forced, so
  /// the result is the unique coarsest balanced refinement whatever the
  /// order. Later levels only split leaves coarser than l + 2, which hold
  /// no neighbour of a level-l leaf any more. The search runs in parallel
  /// on the frozen index, and so do the splits: splitting the leaf holding a
  /// cell until it is finer than l + 2 splits the leaf of level m >= l + 2
  /// that holds the cell in the frozen index and its descendants holding
  /// the cell down to level l + 2, whatever the order of the cells; the
  /// union of these blocks is split at once (their children that are not
  /// split themselves become leaves). Only erasing the split leaves from
  /// the index is serial.
  void balance() {
    std::vector<std::uint8_t> dead(leaves_.size(), 0);
    for (int l = 0; l + 2 <= max_level_; ++l) {
      std::vector<Key> parents = parallel_gather<Key>(
          leaves_.size(), 1 << 14, [&](std::size_t b, std::size_t e, std::vector<Key>& out) {
            for (std::size_t i = b; i < e; ++i)
              if (!dead[i] && leaves_[i].level == l) {
                const Octree_block& c = leaves_[i];
                out.push_back(
                    encode(c.i >> (l + 1) << (l + 1), c.j >> (l + 1) << (l + 1), c.k >> (l + 1) << (l + 1)));
              }
          });
      sort_unique(parents);
      std::vector<Key> blocks = parallel_gather<
          Key>(parents.size(), 1024, [&](std::size_t b, std::size_t e, std::vector<Key>& out) {
        for (std::size_t x = b; x < e; ++x) {
          const auto c = decode(parents[x]);
          too_coarse_neighbours({std::uint32_t(c[0]), std::uint32_t(c[1]), std::uint32_t(c[2]), l + 1}, out);
        }
      });
      sort_unique(blocks);
      std::vector<std::uint64_t> split = parallel_gather<std::uint64_t>(
          blocks.size(), 1024, [&](std::size_t b, std::size_t e, std::vector<std::uint64_t>& out) {
            for (std::size_t x = b; x < e; ++x) {
              const auto c = decode(blocks[x]);
              const std::uint32_t i = std::uint32_t(c[0]), j = std::uint32_t(c[1]), k = std::uint32_t(c[2]);
              const std::int64_t n = coarse_leaf_at(i, j, k, l + 2);
              if (n < 0) continue;
              for (int m = leaves_[std::size_t(n)].level; m >= l + 2; --m)
                out.push_back(block_key(i >> m << m, j >> m << m, k >> m << m, m));
            }
          });
      sort_unique(split);
      if (split.empty()) continue;
      std::vector<Octree_block> children = parallel_gather<Octree_block>(
          split.size(), 256, [&](std::size_t b, std::size_t e, std::vector<Octree_block>& out) {
            for (std::size_t x = b; x < e; ++x) {
              const Octree_block big = block_of_key(split[x]);
              const std::uint32_t h = std::uint32_t(1) << (big.level - 1);
              for (int c = 0; c < 8; ++c) {
                const Octree_block child{big.i + ((c & 1) ? h : 0), big.j + ((c & 2) ? h : 0),
                                         big.k + ((c & 4) ? h : 0), big.level - 1};
                if (!std::binary_search(split.begin(), split.end(),
                                        block_key(child.i, child.j, child.k, child.level)))
                  out.push_back(child);
              }
            }
          });
      // The split blocks that are leaves now (the others are their descendants).
      std::vector<std::uint64_t> split_leaves = parallel_gather<std::uint64_t>(
          split.size(), 1024, [&](std::size_t b, std::size_t e, std::vector<std::uint64_t>& out) {
            for (std::size_t x = b; x < e; ++x) {
              const std::uint32_t n = leaf_index_.find(split[x]);
              if (n == Leaf_hash::missing) continue;
              dead[n] = 1;
              out.push_back(split[x]);
            }
          });
      for (const std::uint64_t key : split_leaves) leaf_index_.erase(key);
      split_.reserve(split_.size() + split.size());
      parallel_chunks(split.size(), 1024, [&](std::size_t b, std::size_t e) {
        for (std::size_t x = b; x < e; ++x) split_.insert_concurrent(split[x], 0);
      });
      split_.add_count(split.size());
      dead.resize(dead.size() + children.size(), 0);
      add_leaves(children);
    }
    leaves_ = parallel_gather<Octree_block>(
        leaves_.size(), 1 << 14, [&](std::size_t b, std::size_t e, std::vector<Octree_block>& out) {
          for (std::size_t i = b; i < e; ++i)
            if (!dead[i]) out.push_back(leaves_[i]);
        });
  }

  static Octree_block block_of_key(std::uint64_t key) {
    const std::uint64_t mask = (std::uint64_t(1) << 20) - 1;
    return {std::uint32_t(key & mask), std::uint32_t((key >> 20) & mask), std::uint32_t((key >> 40) & mask),
            int(key >> 60)};
  }

  /// The fine cells of the neighbouring blocks of the split block p (level
  /// l + 1) held by a leaf of level >= l + 2, as encode() keys. Neighbours
  /// inside p's parent (level l + 2) are skipped: that block is split, so
  /// the leaves inside it are finer. A neighbour whose own level-(l + 2)
  /// block was split is finer too: one lookup decides the common case.
  void too_coarse_neighbours(const Octree_block& p, std::vector<Key>& out) const {
    const std::int64_t s = std::int64_t(1) << p.level;
    const std::int64_t c[3] = {std::int64_t(p.i), std::int64_t(p.j), std::int64_t(p.k)};
    const int up = p.level + 1;
    const std::int64_t g = std::int64_t(1) << up;  // the parent's extent
    for (int d = 0; d < 27; ++d) {
      if (d == 13) continue;
      const std::int64_t x[3] = {c[0] + (d % 3 - 1) * s, c[1] + (d / 3 % 3 - 1) * s, c[2] + (d / 9 - 1) * s};
      bool outside_parent = false, in_box = true;
      for (int a = 0; a < 3; ++a) {
        if (x[a] < 0 || x[a] >= std::int64_t(n_[std::size_t(a)])) in_box = false;
        if (x[a] / g != c[a] / g || x[a] < 0) outside_parent = true;
      }
      if (!in_box || !outside_parent) continue;
      const std::uint32_t xi = std::uint32_t(x[0]), xj = std::uint32_t(x[1]), xk = std::uint32_t(x[2]);
      if (split_.find(block_key(xi >> up << up, xj >> up << up, xk >> up << up, up)) != Leaf_hash::missing)
        continue;
      out.push_back(encode(x[0], x[1], x[2]));
    }
  }

  static void sort_unique(std::vector<Key>& keys) {
    tbb::parallel_sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  }

  /// Leaves and the finest level used, per level. After the balance the
  /// index holds exactly the leaves (its values, positions during the
  /// refinement and the balance, are stale: leaf_level() does not read
  /// them), so nothing else is rebuilt; a size prediction stops here.
  void count_levels() {
    const std::size_t grain = std::size_t(1) << 14;
    std::vector<std::array<std::uint64_t, max_levels + 1>> counts(number_of_chunks(leaves_.size(), grain));
    parallel_chunks(leaves_.size(), grain, [&](std::size_t b, std::size_t e) {
      auto& c = counts[b / grain];
      c.fill(0);
      for (std::size_t i = b; i < e; ++i) ++c[std::size_t(leaves_[i].level)];
    });
    leaves_per_level_.assign(std::size_t(max_level_ + 1), 0);
    used_level_ = 0;
    for (const auto& c : counts)
      for (std::size_t l = 0; l < leaves_per_level_.size(); ++l) leaves_per_level_[l] += c[l];
    for (std::size_t l = 0; l < leaves_per_level_.size(); ++l)
      if (leaves_per_level_[l] > 0) used_level_ = int(l);
  }

  /// Leaves in (k, j, i) order of their low corners (a total order: leaves
  /// are disjoint), so that the tetrahedra do not depend on the order of
  /// the refinement and the balance.
  void sort_leaves() {
    tbb::parallel_sort(leaves_.begin(), leaves_.end(), [](const Octree_block& a, const Octree_block& b) {
      if (a.k != b.k) return a.k < b.k;
      if (a.j != b.j) return a.j < b.j;
      return a.i < b.i;
    });
  }

  bool in_box(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < std::int64_t(n_[0]) && j < std::int64_t(n_[1]) &&
           k < std::int64_t(n_[2]);
  }

  /// Whether fine cell (i, j, k), in the box, lies in a leaf of level m.
  bool in_leaf_of_level(std::int64_t i, std::int64_t j, std::int64_t k, int m) const {
    return leaf_index_.find(block_key(std::uint32_t(i) >> m << m, std::uint32_t(j) >> m << m,
                                      std::uint32_t(k) >> m << m, m)) != Leaf_hash::missing;
  }

  /// leaf_level for a fine cell of a leaf that touches a leaf of level l:
  /// by the strong balance its level is l - 1, l or l + 1, asked first
  /// (one to three lookups, not one per level from 0).
  int leaf_level_near(std::int64_t i, std::int64_t j, std::int64_t k, int l) const {
    if (!in_box(i, j, k)) return -1;
    for (int m : {l, l - 1, l + 1})
      if (m >= 0 && m <= max_level_ && in_leaf_of_level(i, j, k, m)) return m;
    return leaf_level(i, j, k);  // not reached once balanced
  }

  /// A finer leaf touches the edge PQ (half coordinates; an edge of a face
  /// of a level-l leaf) iff a fine cell around its midpoint is finer than l.
  /// The leaves around the edge touch the leaf, so by the strong balance a
  /// finer one is of level l - 1: one lookup per cell.
  bool edge_is_split(const std::int64_t P[3], const std::int64_t Q[3], int l) const {
    std::int64_t M[3];
    int t = 0;
    for (int a = 0; a < 3; ++a) {
      M[a] = (P[a] + Q[a]) / 2;
      if (P[a] != Q[a]) t = a;
    }
    const int r1 = (t + 1) % 3, r2 = (t + 2) % 3;
    for (int dt = -1; dt <= 0; ++dt)
      for (int d1 = -1; d1 <= 0; ++d1)
        for (int d2 = -1; d2 <= 0; ++d2) {
          std::int64_t c[3];
          c[t] = M[t] / 2 + dt;
          c[r1] = M[r1] / 2 + d1;
          c[r2] = M[r2] / 2 + d2;
          if (!in_box(c[0], c[1], c[2])) continue;
          CGAL_assertion(leaf_level(c[0], c[1], c[2]) >= l - 1);
          if (in_leaf_of_level(c[0], c[1], c[2], l - 1)) return true;
        }
    return false;
  }

  struct Raw_tet {
    std::array<Key, 4> v;
    std::int8_t box;  // local face on the box (the face opposite the leaf centre: 0) or no_box_face
    std::uint8_t level;
  };

  /// The tetrahedra of one leaf (section 3 of the header comment).
  void leaf_tetrahedra(const Octree_block& B, std::vector<Raw_tet>& out) const {
    const int l = B.level;
    const std::int64_t S = std::int64_t(1) << l;  // half the extent in half units
    const std::int64_t O[3] = {2 * std::int64_t(B.i), 2 * std::int64_t(B.j), 2 * std::int64_t(B.k)};
    const std::int64_t E = 2 * S;
    const Key centre = encode(O[0] + S, O[1] + S, O[2] + S);
    static const int cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    auto emit = [&](Key a, Key b, Key c, Key d, bool box) {
      out.push_back({{a, b, c, d}, std::int8_t(box ? 0 : no_box_face), std::uint8_t(l)});
    };
    auto key = [](const std::int64_t* P) { return encode(P[0], P[1], P[2]); };
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        std::int64_t nb[3] = {std::int64_t(B.i), std::int64_t(B.j), std::int64_t(B.k)};
        nb[a] = side == 0 ? nb[a] - 1 : nb[a] + S;
        const int ln = leaf_level_near(nb[0], nb[1], nb[2], l);
        auto corner = [&](int c, std::int64_t* P) {
          P[a] = O[a] + side * E;
          P[u] = O[u] + cu[c & 3] * E;
          P[w] = O[w] + cv[c & 3] * E;
        };
        std::int64_t F[3];
        F[a] = O[a] + side * E;
        F[u] = O[u] + S;
        F[w] = O[w] + S;
        if (ln < 0 || ln == l) {
          if (ln == l && side == 0) continue;  // emitted by the neighbour
          Key apex;
          if (ln < 0) {
            apex = key(F);
          } else {
            std::int64_t C[3] = {O[0] + S, O[1] + S, O[2] + S};
            C[a] += E;
            apex = key(C);
          }
          const bool box = ln < 0;
          for (int e = 0; e < 4; ++e) {
            std::int64_t P[3], Q[3];
            corner(e, P);
            corner(e + 1, Q);
            if (l > 0 && edge_is_split(P, Q, l)) {
              const std::int64_t M[3] = {(P[0] + Q[0]) / 2, (P[1] + Q[1]) / 2, (P[2] + Q[2]) / 2};
              emit(centre, apex, key(P), key(M), box);
              emit(centre, apex, key(M), key(Q), box);
            } else {
              emit(centre, apex, key(P), key(Q), box);
            }
          }
        } else if (ln < l) {
          for (int e = 0; e < 4; ++e) {
            std::int64_t P[3], Q[3];
            corner(e, P);
            corner(e + 1, Q);
            const std::int64_t M[3] = {(P[0] + Q[0]) / 2, (P[1] + Q[1]) / 2, (P[2] + Q[2]) / 2};
            emit(centre, key(F), key(P), key(M), false);
            emit(centre, key(F), key(M), key(Q), false);
          }
        } else {
          // Coarser neighbour: split by the diagonal through its face centre.
          const std::int64_t lowc[3] = {std::int64_t(B.i), std::int64_t(B.j), std::int64_t(B.k)};
          const std::int64_t base_u = (lowc[u] >> (l + 1)) << (l + 1), base_w = (lowc[w] >> (l + 1))
                                                                                << (l + 1);
          const int ccu = (O[u] / 2 == base_u) ? 1 : 0, ccv = (O[w] / 2 == base_w) ? 1 : 0;
          auto at = [&](int x, int y) {
            std::int64_t P[3];
            P[a] = O[a] + side * E;
            P[u] = O[u] + x * E;
            P[w] = O[w] + y * E;
            return key(P);
          };
          const Key b = at(ccu, ccv), opp = at(1 - ccu, 1 - ccv);
          emit(centre, b, at(ccu, 1 - ccv), opp, false);
          emit(centre, b, opp, at(1 - ccu, ccv), false);
        }
      }
  }

  Vec3 key_position(Key k) const {
    const auto c = decode(k);
    Vec3 p;
    for (std::size_t a = 0; a < 3; ++a)
      p[a] = c[a] == 2 * std::int64_t(n_[a]) ? hi_[a] : lo_[a] + 0.5 * double(c[a]) * h_[a];
    return p;
  }

  void tetrahedralise() {
    sort_leaves();
    std::vector<Raw_tet> raw = parallel_gather<Raw_tet>(
        leaves_.size(), 512, [&](std::size_t b, std::size_t e, std::vector<Raw_tet>& out) {
          for (std::size_t x = b; x < e; ++x) leaf_tetrahedra(leaves_[x], out);
        });
    // Each vertex is a corner of about 23 tetrahedra, most of them of the
    // same or nearby leaves, whose tetrahedra are consecutive: made unique
    // within each run of 16 tetrahedra first (a sort of 64 keys in cache),
    // in place, the keys are about a quarter as many for the sort of all
    // of them (totalseg_torso at 3.1M tetrahedra: 10.1M -> 2.8M, and the
    // gathering and sorting 0.63 -> 0.41 s at one thread).
    keys_.resize(4 * raw.size());
    constexpr std::size_t grain = std::size_t(1) << 14, run = 16;
    std::vector<std::size_t> kept(number_of_chunks(raw.size(), grain));
    parallel_chunks(raw.size(), grain, [&](std::size_t b, std::size_t e) {
      const auto start = keys_.begin() + std::ptrdiff_t(4 * b);
      auto end = start;
      for (std::size_t r = b; r < e; r += run) {
        const auto first = end;
        for (std::size_t t = r; t < std::min(e, r + run); ++t)
          for (std::size_t i = 0; i < 4; ++i) *end++ = raw[t].v[i];
        std::sort(first, end);
        end = std::unique(first, end);
      }
      kept[b / grain] = std::size_t(end - start);
    });
    // The chunks' keys, moved to the front in chunk order (each before its own slots).
    std::size_t at = 0;
    for (std::size_t c = 0; c < kept.size(); ++c) {
      const auto from = keys_.begin() + std::ptrdiff_t(4 * c * grain);
      std::move(from, from + std::ptrdiff_t(kept[c]), keys_.begin() + std::ptrdiff_t(at));
      at += kept[c];
    }
    keys_.resize(at);
    // Sort by (z, y, x): the key's natural order.
    tbb::parallel_sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    keys_.shrink_to_fit();
    tets_.resize(raw.size());
    box_face_.resize(raw.size());
    tets_per_level_.assign(std::size_t(max_level_ + 1), 0);
    for (const Raw_tet& t : raw) ++tets_per_level_[t.level];
    parallel_chunks(raw.size(), 1 << 12, [&](std::size_t b, std::size_t e) {
      for (std::size_t t = b; t < e; ++t) orient_and_number(raw[t], t);
    });
    raw.clear();
    raw.shrink_to_fit();
    build_incidence();
  }

  /// Tetrahedron t from its raw keys: dense vertex ids, positively oriented.
  void orient_and_number(const Raw_tet& raw_t, std::size_t t) {
    std::array<std::uint32_t, 4> ids;
    for (int i = 0; i < 4; ++i)
      ids[std::size_t(i)] = std::uint32_t(
          std::lower_bound(keys_.begin(), keys_.end(), raw_t.v[std::size_t(i)]) - keys_.begin());
    // The leaf centre stays first, so the box face (opposite it) stays face 0.
    if (orientation_3(key_position(raw_t.v[0]), key_position(raw_t.v[1]), key_position(raw_t.v[2]),
                      key_position(raw_t.v[3])) == CGAL::NEGATIVE)
      std::swap(ids[2], ids[3]);
    tets_[t] = ids;
    box_face_[t] = raw_t.box;
  }

  void build_incidence() { tetrahedron_incidence(keys_.size(), tets_, incident_start_, incident_); }

  Vec3 lo_{}, hi_{}, h_{};
  std::array<std::uint32_t, 3> n_{};
  int max_level_ = 0, used_level_ = 0;
  bool truncated_ = false;
  std::vector<Octree_block> leaves_;
  Leaf_hash leaf_index_;
  Leaf_hash split_;  // the blocks split by refine() and balance() (values unused)
  std::vector<Key> keys_;
  std::vector<std::array<std::uint32_t, 4>> tets_;
  std::vector<std::int8_t> box_face_;
  std::vector<std::uint32_t> incident_start_, incident_;
  std::vector<std::uint64_t> leaves_per_level_, tets_per_level_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_INTERNAL_OCTREE_LATTICE_3_H
