// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Cost of the data-driven sizing field (issue 9): seconds and bytes of each
// stage on label volumes, to show linear time independent of the label
// count. Not a timed test.
//
//   sizing_field_benchmark [--repeat N] [--threads T] [--lfs-only] [--stages] [--dump PREFIX] VOLUME...
//
// One line per volume and stage: name, voxels, labels, stage, median wall
// and CPU seconds over N runs (default 3), CPU ns per voxel, bytes held.
// (The machine is shared: CPU seconds are the comparable number.)
// --threads T runs in a T-thread arena (default: TBB's default).
// --lfs-only skips the Sizing_grid and Label_pyramid stages.
// --stages adds one line per stage of local_feature_size (lfs:...), timed
// apart by the same calls in the same order, each the median of N runs
// (a rule's run includes copying the 1-byte marks it starts from; bytes
// are not tracked there: 0).
// --dump PREFIX writes the lfs floats of each volume, raw, to
// PREFIX<volume>.lfs: the files (or their md5s) show that a faster lfs
// gives the same bytes.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/internal/feature_size.h>
#include <CGAL/Lattice_cleaving_3/internal/label_pyramid.h>
#include <CGAL/Lattice_cleaving_3/internal/parallel.h>
#include <CGAL/Lattice_cleaving_3/internal/sizing_grid.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_image_cleaving_domain_3<K>;
namespace internal = CGAL::Lattice_cleaving_3::internal;

struct Seconds {
  double wall, cpu;
};

Seconds median_seconds(int repeat, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    f();
    cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

std::string base_name(const std::string& path) {
  std::string s = path.substr(path.find_last_of('/') + 1);
  return s.substr(0, s.find('.'));
}

/// The stages of internal::local_feature_size() with a label image, each
/// timed: the same calls as there, in the same order.
template <class Report>
void time_lfs_stages(const Domain& domain, int repeat, Report report) {
  const internal::Feature_size_options options;
  const internal::Voxel_grid g(domain.dims(), domain.spacing());
  std::vector<std::uint16_t> labels;
  internal::Face_offsets ft;
  std::vector<std::uint8_t> medial;
  std::vector<float> lfs;
  report("lfs:label_copy", median_seconds(repeat, [&] { labels = internal::compact_labels(domain); }));
  report("lfs:transform",
         median_seconds(repeat, [&] { ft = internal::interface_feature_transform(g, labels); }));
  const internal::Medial_input in(g, labels, ft, options);
  report("lfs:pair_rule", median_seconds(repeat, [&] {
           medial.assign(g.size(), 0);
           internal::mark_medial_pairs(in, medial);
         }));
  const std::vector<std::uint8_t> pairs = medial;
  report("lfs:depth_maxima", median_seconds(repeat, [&] {
           medial = pairs;
           internal::mark_depth_maxima(in, medial);
         }));
  const std::vector<std::uint8_t> marked = medial;
  report("lfs:pruning", median_seconds(repeat, [&] {
           medial = marked;
           internal::prune_medial_voxels(in, options, medial, lfs);
         }));
  report("lfs:edt_and_sum", median_seconds(repeat, [&] {
           lfs.resize(g.size());
           internal::for_each_voxel(
               g, [&](std::size_t v) { lfs[v] = medial[v] ? 0.0f : std::numeric_limits<float>::infinity(); });
           internal::squared_distance_transform(g, lfs, [&](std::size_t v, float d2) {
             lfs[v] = float(std::sqrt(double(d2)) + std::sqrt(g.squared_length(ft[v])));
           });
         }));
}

bool write_floats(const std::string& path, const std::vector<float>& values) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()), std::streamsize(values.size() * sizeof(float)));
  return bool(out);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  unsigned threads = 0;
  bool lfs_only = false, stages = false;
  std::string dump;
  std::vector<std::string> paths;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--repeat" && a + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++a]));
    else if (arg == "--threads" && a + 1 < argc)
      threads = unsigned(std::max(1, std::atoi(argv[++a])));
    else if (arg == "--dump" && a + 1 < argc)
      dump = argv[++a];
    else if (arg == "--lfs-only")
      lfs_only = true;
    else if (arg == "--stages")
      stages = true;
    else
      paths.push_back(arg);
  }
  if (paths.empty()) {
    std::fprintf(stderr,
                 "usage: sizing_field_benchmark [--repeat N] [--threads T] [--lfs-only] [--stages] "
                 "[--dump PREFIX] VOLUME...\n");
    return 2;
  }
  // Without --threads, TBB's default (no arena).
  std::unique_ptr<internal::Thread_arena> arena;
  if (threads > 0) arena = std::make_unique<internal::Thread_arena>(threads);
  auto run = [&](const std::function<void()>& f) {
    if (arena)
      arena->execute(f);
    else
      f();
  };
  std::printf("%-24s %11s %6s %-20s %8s %8s %8s %12s\n", "volume", "voxels", "labels", "stage", "wall_s",
              "cpu_s", "ns/voxel", "bytes");
  for (const std::string& path : paths) {
    const Domain domain(CGAL::Lattice_cleaving_3::read_label_image(path));
    const double n = double(domain.number_of_voxels());
    auto report = [&](const char* stage, Seconds seconds, double bytes) {
      std::printf("%-24s %11.0f %6d %-20s %8.3f %8.3f %8.1f %12.0f\n", base_name(path).c_str(), n,
                  domain.number_of_materials(), stage, seconds.wall, seconds.cpu, 1e9 * seconds.cpu / n,
                  bytes);
      std::fflush(stdout);
    };
    std::vector<float> lfs;
    report("local_feature_size",
           median_seconds(repeat, [&] { run([&] { lfs = internal::local_feature_size(domain); }); }),
           14 * n /* peak: labels (2 B) and two face-offset arrays (6 + 6 B) */);
    if (!dump.empty() && !write_floats(dump + base_name(path) + ".lfs", lfs)) {
      std::fprintf(stderr, "cannot write %s%s.lfs\n", dump.c_str(), base_name(path).c_str());
      return 1;
    }
    if (stages)
      run([&] {
        time_lfs_stages(domain, repeat, [&](const char* stage, Seconds s) { report(stage, s, 0); });
      });
    if (lfs_only) continue;
    internal::Sizing_grid_options options;
    options.min_cell_size = domain.sampling_step();
    options.grading_rate = 0.5;
    internal::Sizing_grid grid;
    const Seconds grid_seconds = median_seconds(repeat, [&] {
      run([&] {
        grid = internal::Sizing_grid(lfs, domain.dims(), domain.spacing(), domain.origin(), options);
      });
    });
    report("Sizing_grid", grid_seconds, double(grid.memory_bytes()));
    std::size_t bytes = 0;
    const Seconds pyramid_seconds = median_seconds(repeat, [&] {
      run([&] {
        const internal::Label_pyramid<Domain> pyramid(domain);
        bytes = pyramid.memory_bytes();
      });
    });
    report("Label_pyramid", pyramid_seconds, double(bytes));
  }
  return 0;
}
