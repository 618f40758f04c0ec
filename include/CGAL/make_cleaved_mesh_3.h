// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// CGAL::make_cleaved_mesh_3(domain, criteria): lattice cleaving (Bronson,
// Levine, Whitaker, IEEE TVCG 2014) of a background mesh that is either the
// uniform BCC lattice or, by default, an adaptive octree lattice whose cells
// follow the sizing field and the data (doc/algorithm.md, doc/grading.md).
//
// Outline: domain -> sizing field -> background mesh -> labels of its
// vertices -> band -> interface points -> snap and warp -> stencil ->
// output (internal/cleaving_pipeline.h runs the stages after the
// background mesh).

#ifndef CGAL_MAKE_CLEAVED_MESH_3_H
#define CGAL_MAKE_CLEAVED_MESH_3_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Lattice_cleaving_3/Cleaving_statistics.h>
#include <CGAL/Lattice_cleaving_3/execution_options.h>
#include <CGAL/Lattice_cleaving_3/improve_quality.h>
#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/Octree_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/internal/cleaving_pipeline.h>
#include <CGAL/Lattice_cleaving_3/internal/label_floors.h>
#include <CGAL/Lattice_cleaving_3/internal/label_sizes.h>
#include <CGAL/Lattice_cleaving_3/internal/octree_refinement.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/internal/tetrahedron_budget.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <unistd.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

inline std::size_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : std::size_t(0);
}

/// Throws std::length_error, before anything is allocated, when the fine
/// lattice of cell h over [lo, hi] has more than max_vertices vertices, or,
/// for a uniform mesh, would not fit in memory: about 2 bytes (labels) + 6
/// tets x 20 bytes + 24 bytes per lattice vertex. (An adaptive mesh
/// allocates nothing per fine vertex; its size follows the output.)
inline void check_lattice_size(const Vec3& lo, const Vec3& hi, double h, std::size_t max_vertices,
                               bool uniform, std::size_t memory_limit) {
  double cells = 1;
  for (std::size_t a = 0; a < 3; ++a) cells *= std::ceil((hi[a] - lo[a]) / h * (1 - 1e-12)) + 1;
  const double vertices = 2.2 * cells;
  const double bytes = vertices * (2 + 6 * 20 + 24);
  const double ram = double(physical_memory_bytes());
  const double limit = memory_limit > 0 ? double(memory_limit) : 0.8 * ram;
  if (vertices > double(max_vertices) || (uniform && limit > 0 && bytes > limit)) {
    std::ostringstream s;
    s << "make_cleaved_mesh_3: cell size " << h << " is too small for memory: the lattice would have about "
      << std::llround(vertices / 1e6) << " million vertices and the mesh would need about "
      << std::llround(bytes / 1e9) << " GB";
    if (memory_limit > 0)
      s << " (memory_limit is " << std::llround(double(memory_limit) / 1e9) << " GB)";
    else if (ram > 0)
      s << " (this machine has " << std::llround(ram / 1e9) << " GB)";
    s << "; use a larger cell size";
    throw std::length_error(s.str());
  }
}

template <class D, class = void>
struct Has_voxel_grid : std::false_type {};
template <class D>
struct Has_voxel_grid<
    D, std::void_t<decltype(std::declval<const D&>().dims()), decltype(std::declval<const D&>().spacing()),
                   decltype(std::declval<const D&>().origin())>> : std::true_type {};

/// What the sizing grids of a voxel-grid domain are made from, computed
/// once (every sizing grid of a budget search reuses them): the local
/// feature size (doc/sizing_field.md) and, when a budget may raise the
/// interface floor, the voxel count of each voxel's label and its floor
/// shift (label_floors.h). Empty for implicit domains (they have no data
/// to measure).
struct Data_sizing_inputs {
  std::shared_ptr<const std::vector<float>> lfs;
  std::shared_ptr<const Default_init_vector<std::uint32_t>> label_sizes;
  std::shared_ptr<const Default_init_vector<std::uint8_t>> floor_shifts;
};

template <class Domain>
Data_sizing_inputs data_sizing_inputs(const Domain& domain, bool with_label_sizes, bool with_thickness) {
  Data_sizing_inputs in;
  if constexpr (Has_voxel_grid<Domain>::value) {
    in.lfs = std::make_shared<const std::vector<float>>(CGAL::Lattice_cleaving_3::local_feature_size(domain));
    // One scan of the labels gives both the sizes and the floor shifts.
    auto from_labels = [&](const auto& labels) {
      if (!with_thickness) {
        in.label_sizes = std::make_shared<const Default_init_vector<std::uint32_t>>(label_sizes(labels));
        return;
      }
      const Label_thickness t = label_thickness(labels);
      in.label_sizes = std::make_shared<const Default_init_vector<std::uint32_t>>(label_sizes(t));
      in.floor_shifts = std::make_shared<const Default_init_vector<std::uint8_t>>(voxel_floor_shifts(t));
    };
    if (with_label_sizes) {
      if constexpr (Has_voxel_labels<Domain>::value)
        from_labels(domain);
      else
        from_labels(argmax_labels(domain));
    }
  } else {
    (void)domain, (void)with_label_sizes, (void)with_thickness;
  }
  return in;
}

/// The sizing field from the data with interface floor `floor` (>= h0, the
/// domain's own cell); null without data. Above h0, thin labels get a
/// floor `floor` / 2^k chosen from their mean thickness (label_floors.h),
/// and small labels one at which they hold two cells (label_sizes.h),
/// never below h0 (doc/grading.md, rule 5).
/// `recycled`, if any, lends its storage (Sizing_grid's recycling constructor).
template <class Domain>
std::shared_ptr<Sizing_grid> data_sizing(const Domain& domain, const Data_sizing_inputs& in, double floor,
                                         double h0, const Cleaving_parameters& params,
                                         std::shared_ptr<Sizing_grid> recycled = nullptr) {
  if constexpr (Has_voxel_grid<Domain>::value) {
    if (!in.lfs) return nullptr;
    Sizing_grid_options o;
    o.min_cell_size = floor;
    o.feature_scale = params.feature_scale_;
    if (params.max_cell_size_ > 0) o.max_cell_size = std::max(floor, params.max_cell_size_);
    o.grading_rate = params.grading_rate_;
    o.sizing_field = params.sizing_field_;
    if (floor > h0 * (1 + 1e-9)) {
      const auto& sp = domain.spacing();
      o.fine_cell_size = h0;
      o.voxel_volume = sp[0] * sp[1] * sp[2];
      if (in.label_sizes) o.label_sizes = in.label_sizes.get();
      if (in.floor_shifts) o.label_floor_shift = in.floor_shifts.get();
    }
    return std::make_shared<Sizing_grid>(*in.lfs, domain.dims(), domain.spacing(), domain.origin(), o,
                                         recycled ? std::move(*recycled) : Sizing_grid());
  } else {
    (void)domain, (void)in, (void)floor, (void)h0, (void)params, (void)recycled;
    return nullptr;
  }
}

/// Far box faces are aligned to blocks of up to 2^4 fine cells
/// (Octree_lattice_3's `align`), unless the lattice keeps its cell exactly.
constexpr int octree_alignment = 4;

/// Whether x is within 1e-9 of a positive whole number.
inline bool is_whole(double x) { return x >= 0.5 && std::abs(x - std::round(x)) <= 1e-9 * x; }

/// Whether the fine lattice of cell h can keep h exactly and lie on the
/// voxel faces of a label image: h a whole multiple or fraction of the
/// voxel on every axis, and the box a whole number of cells. There the
/// faithful indicators put the interfaces, and cleaving reproduces them
/// exactly; rounding the cell count to blocks (octree_alignment) shrinks
/// the cell and loses that: thin labels lose volume and vertices fall next
/// to interfaces (low angles). The price of the exact count is a layer of
/// fine leaves on the far box faces (doc/grading.md, Construction), so
/// other domains, whose interfaces the lattice cannot follow, round.
template <class Domain>
bool keeps_voxel_lattice(const Domain& domain, const Vec3& lo, const Vec3& hi, double h) {
  if constexpr (Has_voxel_labels<Domain>::value && Has_voxel_grid<Domain>::value) {
    const auto spacing = domain.spacing();
    for (std::size_t a = 0; a < 3; ++a) {
      const double ratio = h / double(spacing[a]);
      if (!is_whole(ratio) && !is_whole(1 / ratio)) return false;
      if (!is_whole((hi[a] - lo[a]) / h)) return false;
    }
    return true;
  } else {
    (void)domain, (void)lo, (void)hi, (void)h;
    return false;
  }
}

/// The fine lattice cell under an interface floor `floor` >= h0: floor / 2^k
/// with floor / 2^k <= h0 (so that small labels can still be refined
/// to the domain's own cell, octree_refinement.h), or one level coarser
/// when that lattice would be too large to address.
inline double lattice_cell_for_floor(double floor, double h0, const Vec3& lo, const Vec3& hi,
                                     std::size_t max_vertices) {
  double h = floor;
  while (h > h0 * (1 + 1e-9)) h *= 0.5;
  double cells = 1;
  for (std::size_t a = 0; a < 3; ++a) cells *= (hi[a] - lo[a]) / h + 1;
  if (h < floor && (2.2 * cells > double(max_vertices) ||
                    std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / h > double(1u << 19)))
    h *= 2;
  return h;
}

/// The leaves of the adaptive background mesh of `domain` (doc/grading.md;
/// Octree_lattice_3::complete() adds its tetrahedra): an octree over the
/// fine lattice of cell h whose interface cells follow the sizing grid
/// (else the floor), split by the sizing fields and the data. With
/// `max_leaves`, a size prediction that may stop early (truncated()).
template <class Domain>
Octree_lattice_3 adaptive_background_mesh(const Domain& domain, const Vec3& lo, const Vec3& hi, double h,
                                          double floor, const Cleaving_parameters& params,
                                          const std::shared_ptr<const Sizing_grid>& sizing, int align,
                                          std::size_t max_leaves = std::numeric_limits<std::size_t>::max()) {
  Refinement_options options;
  options.min_cell_size = floor;
  options.max_cell_size = params.max_cell_size_;
  options.sizing = params.sizing_field_;
  if (sizing)
    options.larger_than_interface = [sizing](const Vec3& a, const Vec3& b, double size) {
      return sizing->exceeds_min_in_box(a, b, size, size_tolerance);
    };
  const Vec3 spacing = Octree_lattice_3::fine_spacing(lo, hi, h, align);
  Octree_refinement<Domain> refinement(domain, lo, hi, spacing, options);
  return Octree_lattice_3(Octree_lattice_3::Leaves_only(), lo, hi, h, refinement.max_level(), refinement,
                          align, max_leaves);
}

/// The interface floor of the tetrahedron budget, the octree alignment of
/// its lattice, and the leaves of the octree predicted at it (null without
/// a budget), which the mesher completes instead of building them again.
struct Floor_choice {
  Budget_choice budget;
  int align = octree_alignment;
  std::unique_ptr<Octree_lattice_3> leaves;
};

/// The interface floor for the tetrahedron budget (tetrahedron_budget.h):
/// h0 when the predicted mesh fits, else the smallest floor that fits. At
/// h0 the exact lattice (keeps_voxel_lattice) comes first: it is taken when it
/// fits; its far-face layers can make it the one that does not.
template <class Domain>
Floor_choice floor_for_budget(const Domain& domain, const Vec3& lo, const Vec3& hi, double h0,
                              std::size_t budget, const Cleaving_parameters& params,
                              const Data_sizing_inputs& in, std::size_t max_vertices) {
  Floor_choice choice;
  const bool exact = keeps_voxel_lattice(domain, lo, hi, h0);
  if (exact) choice.align = 0;
  if (budget == 0) {
    choice.budget = {h0, 0, 0};
    return choice;
  }
  const std::size_t max_leaves = prediction_max_leaves(budget);
  // Each prediction builds its sizing grid in the storage of the last one
  // (no longer referenced once its octree is built).
  std::shared_ptr<Sizing_grid> spare;
  auto leaves_at = [&](double floor, int align) {
    const double h = lattice_cell_for_floor(floor, h0, lo, hi, max_vertices);
    std::shared_ptr<Sizing_grid> sizing = data_sizing(domain, in, floor, h0, params, std::move(spare));
    auto leaves = std::make_unique<Octree_lattice_3>(
        adaptive_background_mesh(domain, lo, hi, h, floor, params, sizing, align, max_leaves));
    if (sizing.use_count() == 1) spare = std::move(sizing);
    return leaves;
  };
  unsigned exact_predictions = 0;
  if (exact) {
    choice.leaves = leaves_at(h0, 0);
    const double n = predicted_tetrahedra(choice.leaves->leaves_per_level());
    if (n <= double(budget) && !choice.leaves->truncated()) {
      choice.budget = {h0, n, 1};
      return choice;
    }
    choice.leaves.reset();
    choice.align = octree_alignment;
    exact_predictions = 1;
  }
  // Only the leaves the search can still choose are kept (a head's first
  // prediction alone has millions): the fitting one of the smallest floor,
  // and, while none fits, the one of the fewest tetrahedra
  // (cell_size_for_budget's choice).
  struct Kept {
    double floor = 0, n = 0;
    std::unique_ptr<Octree_lattice_3> leaves;
  } fit, fewest;
  auto predict = [&](double floor) {
    auto leaves = leaves_at(floor, octree_alignment);
    const double n = predicted_tetrahedra(leaves->leaves_per_level());
    if (leaves->truncated()) return Size_prediction(n, true);
    if (n <= double(budget)) {
      if (!fit.leaves || floor < fit.floor) fit = {floor, n, std::move(leaves)};
      fewest = {};
    } else if (!fit.leaves && (!fewest.leaves || n < fewest.n)) {
      fewest = {floor, n, std::move(leaves)};
    }
    return Size_prediction(n);
  };
  choice.budget = cell_size_for_budget(h0, double(budget), predict,
                                       std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}));
  choice.budget.predictions += exact_predictions;
  for (Kept* k : {&fit, &fewest})
    if (k->leaves && k->floor == choice.budget.cell_size) choice.leaves = std::move(k->leaves);
  return choice;
}

/// The finest cell: the criteria's, else the domain's sampling step.
template <class Domain, class K>
double finest_cell(const Domain& domain, const Cleaving_criteria_3<K>& criteria) {
  double h = criteria.cell_size();
  if (!(h > 0)) h = domain.sampling_step();
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument(
        "make_cleaved_mesh_3: no cell size: give CGAL::parameters::cell_size = h (the domain has no natural "
        "sampling step)");
  return h;
}

/// The domain's box [lo, hi]; throws when it is empty or not finite, or
/// when an axis is 2e6 cells of h long or more.
template <class Domain>
std::pair<Vec3, Vec3> checked_box(const Domain& domain, double h) {
  const auto& box = domain.bbox();
  const Vec3 lo{CGAL::to_double(box.xmin()), CGAL::to_double(box.ymin()), CGAL::to_double(box.zmin())};
  const Vec3 hi{CGAL::to_double(box.xmax()), CGAL::to_double(box.ymax()), CGAL::to_double(box.zmax())};
  for (std::size_t a = 0; a < 3; ++a) {
    if (!(hi[a] > lo[a]) || !std::isfinite(lo[a]) || !std::isfinite(hi[a]))
      throw std::invalid_argument("make_cleaved_mesh_3: the domain's bounding box is empty or not finite");
    if (!((hi[a] - lo[a]) / h < 2e6)) {
      std::ostringstream s;
      s << "make_cleaved_mesh_3: cell size " << h << " is too small for the domain (" << (hi[a] - lo[a])
        << " long on axis " << a << ")";
      throw std::length_error(s.str());
    }
  }
  return {lo, hi};
}

/// The size of the background mesh, into the statistics.
inline void record_background_mesh(const BCC_lattice_3& lattice, Cleaving_statistics& stats) {
  stats.lattice_cells = lattice.cells();
  stats.lattice_spacing = lattice.spacing();
  stats.lattice_vertices = lattice.number_of_vertices();
  stats.lattice_tetrahedra = lattice.number_of_tetrahedra();
  stats.background_tetrahedra_per_level[0] = lattice.number_of_tetrahedra();
}

inline void record_background_mesh(const Octree_lattice_3& octree, Cleaving_statistics& stats) {
  stats.lattice_cells = {octree.cells()[0], octree.cells()[1], octree.cells()[2]};
  stats.lattice_spacing = octree.spacing();
  stats.lattice_vertices = octree.number_of_vertices();
  stats.lattice_tetrahedra = octree.number_of_tetrahedra();
  stats.octree_levels = unsigned(octree.max_level());
  stats.fine_cells = octree.leaves_per_level()[0];
  for (std::size_t l = 0;
       l < octree.tetrahedra_per_level().size() && l < stats.background_tetrahedra_per_level.size(); ++l) {
    stats.background_tetrahedra_per_level[l] = octree.tetrahedra_per_level()[l];
    stats.background_leaves_per_level[l] = octree.leaves_per_level()[l];
  }
}

/// The adaptive background mesh: the sizing inputs measured on the data,
/// the interface floor the tetrahedron budget allows (floor_for_budget),
/// then the octree lattice at that floor, completed.
template <class Domain, class K>
Octree_lattice_3 adaptive_lattice(const Domain& domain, const Vec3& lo, const Vec3& hi, double h,
                                  const Cleaving_criteria_3<K>& criteria, const Progress_callback& progress,
                                  Cleaving_statistics& stats) {
  const auto& params = criteria.parameters();
  auto t0 = std::chrono::steady_clock::now();
  if (progress) progress("computing the sizing field", 0);
  const Data_sizing_inputs inputs =
      data_sizing_inputs(domain, criteria.max_tetrahedra() > 0, criteria.thin_label_floors());
  stats.seconds_sizing = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  if (progress) progress("building the adaptive octree", 0);
  Floor_choice floor = floor_for_budget(domain, lo, hi, h, criteria.max_tetrahedra(), params, inputs,
                                        criteria.max_lattice_vertices());
  const Budget_choice& budget = floor.budget;
  stats.seconds_budget = seconds_since(t0);
  stats.interface_floor = budget.cell_size;
  stats.predicted_tetrahedra = std::uint64_t(budget.predicted);
  stats.budget_predictions = unsigned(budget.predictions);
  // The leaves of the accepted prediction, else (no budget) built now.
  Octree_lattice_3 octree =
      floor.leaves ? std::move(*floor.leaves)
                   : adaptive_background_mesh(
                         domain, lo, hi,
                         lattice_cell_for_floor(budget.cell_size, h, lo, hi, criteria.max_lattice_vertices()),
                         budget.cell_size, params, data_sizing(domain, inputs, budget.cell_size, h, params),
                         floor.align);
  floor.leaves.reset();
  octree.complete();
  stats.seconds_grading = seconds_since(t0);
  record_background_mesh(octree, stats);
  return octree;
}

/// The quality pass the named parameters ask for: by default the sliver
/// pass of graded meshes (improve_quality.h, doc/quality.md).
template <class K, class... NamedParameters>
void run_quality_pass(Cleaved_mesh_3<K>& mesh, bool graded, const Progress_callback& progress,
                      Cleaving_statistics& stats, const NamedParameters&... np) {
  const auto quality = quality_pass_from(graded, np...);
  if (!quality) return;
  if (progress) progress("improving quality", 0);
  const Quality_statistics q = Gives_quality_pass<NamedParameters...>::value
                                   ? improve_quality(mesh, *quality)
                                   : default_quality_pass(mesh, *quality);
  stats.quality_pass_vertices_moved = q.vertices_moved;
  stats.dihedral_min_before_quality_pass = q.dihedral_min_before;
  stats.dihedral_max_before_quality_pass = q.dihedral_max_before;
  stats.seconds_quality_pass = q.seconds;
}

}  // namespace internal
}  // namespace Lattice_cleaving_3

/// Meshes `domain` (a model of `CleavingDomain_3`) with lattice cleaving.
/// The mesh fills the domain's bounding box; every tetrahedron carries the
/// label of its material (`domain.material_label(m)`). Deterministic: the
/// same input gives the same mesh, whatever the number of threads.
///
/// Execution options follow the criteria as keyword named parameters, in any
/// order (Lattice_cleaving_3/execution_options.h): `CGAL::parameters::threads
/// = n`, `progress = callback(const char* stage, double fraction)`,
/// `statistics = &stats` (a Cleaving_statistics*), `memory_limit = bytes`.
///
/// Throws std::invalid_argument for unusable criteria or domains and
/// std::length_error when the lattice would not fit in memory.
template <class Domain, class K, class... NamedParameters>
Cleaved_mesh_3<K> make_cleaved_mesh_3(const Domain& domain, const Cleaving_criteria_3<K>& criteria,
                                      const NamedParameters&... np) {
  using namespace Lattice_cleaving_3::internal;
  namespace LC = Lattice_cleaving_3;
  const auto t_start = std::chrono::steady_clock::now();
  const LC::Execution_options options = LC::execution_options(np...);
  LC::Cleaving_statistics stats;
  const LC::Progress_callback& progress = options.progress;

  const int nm = domain.number_of_materials();
  if (nm < 1) throw std::invalid_argument("make_cleaved_mesh_3: the domain has no material");
  if (nm > 65535) throw std::invalid_argument("make_cleaved_mesh_3: more than 65535 materials");
  const double h = finest_cell(domain, criteria);
  const std::pair<Vec3, Vec3> box = checked_box(domain, h);
  // References, not a structured binding: C++17 lambdas cannot capture one.
  const Vec3 &lo = box.first, &hi = box.second;
  check_lattice_size(lo, hi, h, criteria.max_lattice_vertices(), !criteria.grading(), options.memory_limit);
  Cleaved_mesh_3<K> mesh;
  // Every stage runs on the arena's threads (internal/parallel.h); the
  // bytes of the mesh do not depend on their number.
  Thread_arena arena(options.threads);
  arena.execute([&] {
    if (criteria.grading()) {
      // Not const: the pipeline frees its incidence after snap-and-warp.
      Octree_lattice_3 octree = adaptive_lattice(domain, lo, hi, h, criteria, progress, stats);
      LC::Cleaving_parameters adaptive = criteria.parameters();
      adaptive.warp_guard_angle_ = criteria.warp_guard_angle();
      mesh = cleave_background_mesh<K>(domain, octree, adaptive, progress, stats);
    } else {
      BCC_lattice_3 lattice(lo, hi, h);
      record_background_mesh(lattice, stats);
      mesh = cleave_background_mesh<K>(domain, lattice, criteria.parameters(), progress, stats);
    }
    run_quality_pass(mesh, criteria.grading(), progress, stats, np...);
  });
  stats.seconds_total = seconds_since(t_start);
  if (progress) progress("done", 1);
  if (options.statistics) *options.statistics = stats;
  return mesh;
}

}  // namespace CGAL

#endif  // CGAL_MAKE_CLEAVED_MESH_3_H
