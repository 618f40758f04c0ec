// The measurement behind doc/quality.md: reads a medit mesh (as written by
// cleave3), runs improve_quality() on it and prints the checker's angles,
// the per-material volume changes and the time of the pass.
//
//   improve_quality_bench MESH.mesh [--min A] [--max B] [--volume F] [--passes N] [--out OUT.mesh]
//                         [--image LABELS.nrrd]
//
// With --image, also the Dice of every label (octant samples, label_accuracy.h)
// before and after, over the labels of at least 1000 voxels.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/improve_quality.h>
#include <CGAL/Lattice_cleaving_3/label_accuracy.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;

void print_histogram(const char* what, const LC::Mesh_check_report& r) {
  std::printf("%s histogram (angles per 5-degree bin, 0..180):", what);
  for (std::size_t b = 0; b < 180; b += 5) {
    std::uint64_t n = 0;
    for (std::size_t i = b; i < b + 5; ++i) n += r.histogram[i];
    std::printf(" %llu", static_cast<unsigned long long>(n));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr
        << "usage: improve_quality_bench MESH.mesh [--min A] [--max B] [--volume F] [--passes N] [--out F]\n";
    return 2;
  }
  LC::Quality_options o;
  std::string out, image_path;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const double x = std::atof(argv[i + 1]);
    if (a == "--min")
      o.min_dihedral_target = x;
    else if (a == "--max")
      o.max_dihedral_target = x;
    else if (a == "--volume")
      o.max_relative_volume_change = x;
    else if (a == "--visits")
      o.max_visits_per_tetrahedron = x;
    else if (a == "--flips")
      o.flips = x != 0;
    else if (a == "--passes")
      o.max_passes = unsigned(x);
    else if (a == "--out")
      out = argv[i + 1];
    else if (a == "--image")
      image_path = argv[i + 1];
    else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  Mesh mesh;
  {
    std::ifstream in(argv[1]);
    std::string error;
    if (!CGAL::IO::read_MEDIT(in, mesh, &error)) {
      std::cerr << argv[1] << ": " << error << "\n";
      return 2;
    }
  }
  std::optional<LC::Label_image> image;
  std::optional<LC::Label_accuracy_report> dice_before;
  if (!image_path.empty()) {
    image = LC::read_label_image(image_path);
    dice_before = LC::label_accuracy(mesh, *image);
  }
  LC::Mesh_check_options co;
  const LC::Mesh_check_report before = LC::check_mesh(mesh, co);
  co.box = before.box;
  const LC::Quality_statistics q = LC::improve_quality(mesh, o);
  const LC::Mesh_check_report after = LC::check_mesh(mesh, co);
  std::printf("%s: %zu tets, %zu vertices\n", argv[1], mesh.tetrahedra.size(), mesh.points.size());
  std::printf("targets [%g, %g], volume budget %g, passes <= %u\n", o.min_dihedral_target,
              o.max_dihedral_target, o.max_relative_volume_change, o.max_passes);
  std::printf("dihedral before [%.3f, %.3f] after [%.3f, %.3f]\n", before.dihedral_min, before.dihedral_max,
              after.dihedral_min, after.dihedral_max);
  std::printf("tets outside the targets: %zu -> %zu; tets min < 10: %zu -> %zu; max > 170: %zu -> %zu\n",
              q.bad_tetrahedra_before, q.bad_tetrahedra_after, before.small_angle_tetrahedra,
              after.small_angle_tetrahedra, before.large_angle_tetrahedra, after.large_angle_tetrahedra);
  std::printf("moves %zu, vertices moved %zu, visits %zu (fixed %zu), passes %zu, flips %zu\n", q.moves,
              q.vertices_moved, q.visits, q.fixed_visits, q.passes, q.flips);
  std::printf("max relative volume change %.3e, max relative swept volume %.3e\n",
              q.max_relative_volume_change, q.max_relative_swept_volume);
  std::printf("valid %s, triangles valid %s, inverted %zu, flat %zu\n", after.valid() ? "yes" : "NO",
              after.triangles_valid() ? "yes" : "NO", after.inverted_tetrahedra, after.flat_tetrahedra);
  std::printf("pass time %.2f s%s\n", q.seconds, q.work_limit_reached ? " (work limit reached)" : "");
  if (image) {
    const LC::Label_accuracy_report dice_after = LC::label_accuracy(mesh, *image);
    double worst = 0;
    std::int32_t worst_label = 0;
    for (const auto& e : dice_before->labels) {
      const auto* a = dice_after.find(e.label);
      if (e.voxels < 1000 || !a) continue;
      if (std::abs(a->dice() - e.dice()) > worst)
        worst = std::abs(a->dice() - e.dice()), worst_label = e.label;
    }
    std::printf(
        "min Dice (labels >= 1000 voxels) before %.5f after %.5f; largest Dice change %.1e (label %d)\n",
        dice_before->min_dice(), dice_after.min_dice(), worst, int(worst_label));
  }
  print_histogram("before", before);
  print_histogram("after", after);
  if (!out.empty()) {
    std::ofstream os(out);
    CGAL::IO::write_MEDIT(os, mesh);
  }
  return after.valid() && after.triangles_valid() ? 0 : 1;
}
