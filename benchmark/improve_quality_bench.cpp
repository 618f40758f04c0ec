// The measurement behind doc/quality.md: reads a medit mesh (as written by
// cleave3), runs improve_quality() on it and prints the checker's angles,
// the per-material volume changes and the time of the pass.
//
//   improve_quality_bench MESH.mesh [--min A] [--max B] [--volume F] [--passes N] [--visits V]
//                         [--flips 0|1] [--out OUT.mesh] [--image LABELS.nrrd]
//   improve_quality_bench --mesh-image LABELS.nrrd [the options above] [--result ROWS.tsv]
//   improve_quality_bench --table ROWS.tsv --update doc/quality.md [--marker NAME]
//
// With --image, also the Dice of every label (octant samples, label_accuracy.h)
// before and after, over the labels of at least 1000 voxels.
// With --mesh-image, the mesh is made here from the label image at the
// default criteria and domain (those of `cleave3 IMAGE -o OUT`), single
// threaded, so the meshing time and the pass time come from one process;
// the Dice is measured against that image. --result appends one row
// (tab-separated, header on the first line of a new file) of the issue 11
// figures; --table renders such rows as the Markdown table between the
// markers "<!-- improve_quality_bench table -->" (or "<!-- NAME -->") and
// "<!-- end table -->" of the --update file, with the verdict of every target.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/improve_quality.h>
#include <CGAL/Lattice_cleaving_3/label_accuracy.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;

// The issue 11 targets of the pass.
constexpr double target_min_angle = 10, target_max_angle = 165;
constexpr double target_volume_change = 0.005, target_dice_change = 0.005, target_time_ratio = 2;

void print_histogram(const char* what, const LC::Mesh_check_report& r) {
  std::printf("%s histogram (angles per 5-degree bin, 0..180):", what);
  for (std::size_t b = 0; b < 180; b += 5) {
    std::uint64_t n = 0;
    for (std::size_t i = b; i < b + 5; ++i) n += r.histogram[i];
    std::printf(" %llu", static_cast<unsigned long long>(n));
  }
  std::printf("\n");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string base_name(const std::string& path) {
  std::string b = path.substr(path.find_last_of('/') + 1);
  for (const char* ext : {".gz", ".nii", ".nrrd", ".nhdr", ".mha", ".mhd", ".inr", ".vtk"})
    if (b.size() > std::string(ext).size() &&
        b.compare(b.size() - std::string(ext).size(), std::string::npos, ext) == 0)
      b.resize(b.size() - std::string(ext).size());
  return b;
}

// The columns of a result row, in file order.
const std::vector<std::string> columns = {
    "input",      "tets",        "min_before", "max_before", "min_after",     "max_after",
    "bad_before", "bad_after",   "moved",      "flips",      "volume_change", "dice_before",
    "dice_after", "dice_change", "pass_s",     "mesh_s",     "work_limit",    "valid"};

std::string fixed(double x, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

// Renders the rows of `rows_path` into the table of `doc_path` (between the markers).
int update_table(const std::string& rows_path, const std::string& doc_path, const std::string& marker) {
  std::ifstream in(rows_path);
  std::string line;
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, '\t');) f.push_back(x);
    if (header.empty()) {
      header = f;
      continue;
    }
    if (f == header) continue;  // a header repeated by a concatenation
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < f.size() && i < header.size(); ++i) r[header[i]] = f[i];
    rows.push_back(r);
  }
  if (rows.empty()) {
    std::cerr << rows_path << ": no rows\n";
    return 2;
  }
  auto d = [](const std::map<std::string, std::string>& r, const char* k) {
    return std::atof(r.at(k).c_str());
  };
  std::ostringstream t;
  t << "| input | tets | dihedral before | dihedral after | tets outside [30, 130] before -> after | "
       "vertices "
       "moved | flips | largest volume change | min Dice before -> after | largest Dice change | pass s | "
       "meshing s | pass / meshing | [10, 165] | volume <= 0.5% | Dice <= 0.005 | time <= 2x |\n";
  t << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::size_t met[4] = {0, 0, 0, 0};
  for (const auto& r : rows) {
    const double ratio = d(r, "pass_s") / std::max(1e-9, d(r, "mesh_s"));
    const bool ok[4] = {d(r, "min_after") >= target_min_angle && d(r, "max_after") <= target_max_angle &&
                            r.at("valid") == "1",
                        d(r, "volume_change") <= target_volume_change,
                        d(r, "dice_change") <= target_dice_change, ratio <= target_time_ratio};
    for (int i = 0; i < 4; ++i) met[i] += ok[i];
    t << "| " << r.at("input") << " | " << fixed(d(r, "tets") / 1e6, 2) << "M | ["
      << fixed(d(r, "min_before"), 2) << ", " << fixed(d(r, "max_before"), 2) << "] | ["
      << fixed(d(r, "min_after"), 2) << ", " << fixed(d(r, "max_after"), 2) << "] | " << r.at("bad_before")
      << " -> " << r.at("bad_after") << (r.at("work_limit") == "1" ? " (work cap)" : "") << " | "
      << r.at("moved") << " | " << r.at("flips") << " | " << fixed(100 * d(r, "volume_change"), 3) << "% | "
      << fixed(d(r, "dice_before"), 4) << " -> " << fixed(d(r, "dice_after"), 4) << " | "
      << fixed(d(r, "dice_change"), 6) << " | " << fixed(d(r, "pass_s"), 2) << " | "
      << fixed(d(r, "mesh_s"), 2) << " | " << fixed(ratio, 2) << " |";
    for (bool b : ok) t << (b ? " met |" : " **not met** |");
    t << "\n";
  }
  t << "\nTargets met on " << rows.size() << " volumes: angles within [10, 165] " << met[0]
    << ", volume change " << met[1] << ", Dice change " << met[2] << ", time " << met[3] << ".\n";

  std::ifstream din(doc_path);
  std::stringstream doc;
  doc << din.rdbuf();
  const std::string text = doc.str();
  const std::string begin_marker = "<!-- " + marker + " -->\n", end_marker = "<!-- end table -->";
  const std::size_t b = text.find(begin_marker), e = b == std::string::npos ? b : text.find(end_marker, b);
  if (e == std::string::npos) {
    std::cerr << doc_path << ": no markers " << begin_marker << " ... " << end_marker << "\n";
    return 2;
  }
  std::ofstream dout(doc_path);
  dout << text.substr(0, b + begin_marker.size()) << t.str() << text.substr(e);
  return dout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr
        << "usage: improve_quality_bench MESH.mesh [--min A] [--max B] [--volume F] [--passes N] [--visits V]"
           " [--flips 0|1] [--out F] [--image LABELS]\n"
           "       improve_quality_bench --mesh-image LABELS [options] [--result ROWS.tsv]\n"
           "       improve_quality_bench --table ROWS.tsv --update DOC.md [--marker NAME]\n";
    return 2;
  }
  LC::Quality_options o;
  std::string out, image_path, mesh_image, result, table, update, marker = "improve_quality_bench table";
  const bool from_file = std::string(argv[1]).rfind("--", 0) != 0;
  for (int i = from_file ? 2 : 1; i + 1 < argc; i += 2) {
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
    else if (a == "--floor")
      o.volume_budget_floor = x;
    else if (a == "--features")
      o.move_feature_vertices = x != 0;
    else if (a == "--budget-aware")
      o.budget_aware_moves = x != 0;
    else if (a == "--sliver" && x != 0)
      o = LC::sliver_pass_options();
    else if (a == "--out")
      out = argv[i + 1];
    else if (a == "--image")
      image_path = argv[i + 1];
    else if (a == "--mesh-image")
      mesh_image = argv[i + 1];
    else if (a == "--result")
      result = argv[i + 1];
    else if (a == "--table")
      table = argv[i + 1];
    else if (a == "--update")
      update = argv[i + 1];
    else if (a == "--marker")
      marker = argv[i + 1];
    else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  if (!table.empty()) return update_table(table, update, marker);
  if (from_file == !mesh_image.empty()) {
    std::cerr << "give either a mesh file or --mesh-image\n";
    return 2;
  }
  Mesh mesh;
  std::optional<LC::Label_image> image;
  double mesh_seconds = 0;
  std::string input = from_file ? std::string(argv[1]) : mesh_image;
  if (from_file) {
    std::ifstream in(argv[1]);
    std::string error;
    if (!CGAL::IO::read_MEDIT(in, mesh, &error)) {
      std::cerr << argv[1] << ": " << error << "\n";
      return 2;
    }
    if (!image_path.empty()) image = LC::read_label_image(image_path);
  } else {
    image = LC::read_label_image(mesh_image);
    // The defaults of `cleave3 IMAGE -o OUT --threads 1`.
    const CGAL::Labeled_image_cleaving_domain_3<K> domain(*image);
    const auto t0 = std::chrono::steady_clock::now();
    mesh = CGAL::make_cleaved_mesh_3(domain, CGAL::Cleaving_criteria_3<K>(), CGAL::parameters::threads = 1);
    mesh_seconds = seconds_since(t0);
  }
  std::optional<LC::Label_accuracy_report> dice_before;
  if (image) dice_before = LC::label_accuracy(mesh, *image);
  LC::Mesh_check_options co;
  const LC::Mesh_check_report before = LC::check_mesh(mesh, co);
  co.box = before.box;
  const std::size_t tets_before = mesh.tetrahedra.size();  // flips change the count
  const LC::Quality_statistics q = LC::improve_quality(mesh, o);
  const LC::Mesh_check_report after = LC::check_mesh(mesh, co);
  std::printf("%s: %zu tets, %zu vertices\n", input.c_str(), mesh.tetrahedra.size(), mesh.points.size());
  if (!from_file) std::printf("meshing time %.2f s (default criteria, one thread)\n", mesh_seconds);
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
  const bool valid = after.valid() && after.triangles_valid();
  std::printf("valid %s, triangles valid %s, inverted %zu, flat %zu\n", after.valid() ? "yes" : "NO",
              after.triangles_valid() ? "yes" : "NO", after.inverted_tetrahedra, after.flat_tetrahedra);
  std::printf("pass time %.2f s%s\n", q.seconds, q.work_limit_reached ? " (work limit reached)" : "");
  double worst = 0, dice_after_min = 1;
  if (image) {
    const LC::Label_accuracy_report dice_after = LC::label_accuracy(mesh, *image);
    dice_after_min = dice_after.min_dice();
    std::int32_t worst_label = 0;
    for (const auto& e : dice_before->labels) {
      const auto* a = dice_after.find(e.label);
      if (e.voxels < 1000 || !a) continue;
      if (std::abs(a->dice() - e.dice()) > worst)
        worst = std::abs(a->dice() - e.dice()), worst_label = e.label;
    }
    std::printf(
        "min Dice (labels >= 1000 voxels) before %.5f after %.5f; largest Dice change %.1e (label %d)\n",
        dice_before->min_dice(), dice_after_min, worst, int(worst_label));
  }
  print_histogram("before", before);
  print_histogram("after", after);
  if (!out.empty()) {
    std::ofstream os(out);
    CGAL::IO::write_MEDIT(os, mesh);
  }
  if (!result.empty()) {
    const bool fresh = !std::ifstream(result).good();
    std::ofstream r(result, std::ios::app);
    if (fresh)
      for (std::size_t i = 0; i < columns.size(); ++i)
        r << columns[i] << (i + 1 < columns.size() ? "\t" : "\n");
    const std::vector<std::string> v = {base_name(input),
                                        std::to_string(tets_before),
                                        fixed(before.dihedral_min, 4),
                                        fixed(before.dihedral_max, 4),
                                        fixed(after.dihedral_min, 4),
                                        fixed(after.dihedral_max, 4),
                                        std::to_string(q.bad_tetrahedra_before),
                                        std::to_string(q.bad_tetrahedra_after),
                                        std::to_string(q.vertices_moved),
                                        std::to_string(q.flips),
                                        fixed(q.max_relative_volume_change, 8),
                                        image ? fixed(dice_before->min_dice(), 6) : "",
                                        image ? fixed(dice_after_min, 6) : "",
                                        image ? fixed(worst, 8) : "",
                                        fixed(q.seconds, 3),
                                        fixed(mesh_seconds, 3),
                                        q.work_limit_reached ? "1" : "0",
                                        valid ? "1" : "0"};
    for (std::size_t i = 0; i < v.size(); ++i) r << v[i] << (i + 1 < v.size() ? "\t" : "\n");
    if (!r) {
      std::cerr << "cannot write " << result << "\n";
      return 2;
    }
  }
  return valid ? 0 : 1;
}
