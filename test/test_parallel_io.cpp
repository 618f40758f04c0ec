// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Issue #14, the checker and the writers on threads: the check report (every
// count, number and message) and the bytes of every writer are the same for
// 1, 2, 3 and 8 threads (more than this machine has cores), and the same as
// a serial computation done here, on a bundled mesh, the Kuhn box, an
// analytic domain and a shared volume; an invalid mesh gets the messages a
// serial loop gives. Meshes are large enough that every loop has many chunks.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/IO/write_VTU.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/IO/write_gmsh.h>
#include <CGAL/IO/write_meshb.h>
#include <CGAL/IO/write_surfaces.h>
#include <CGAL/IO/write_tetgen.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/IO/write_mesh_files.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Mesh = CGAL::Cleaved_mesh_3<K>;
using Function = std::function<double(const P&)>;
namespace LC = CGAL::Lattice_cleaving_3;
namespace np = CGAL::parameters;

const std::vector<unsigned> thread_counts = {1, 2, 3, 8};

std::size_t hash_of(const std::string& s) { return std::hash<std::string>()(s); }

// ------------------------------------------------------------- the inputs

Mesh bundled_mesh() {
  std::ifstream in(std::string(LC3_TEST_DATA_DIR) + "/kuhn_box_two_materials.mesh");
  Mesh m;
  std::string error;
  EXPECT_TRUE(CGAL::IO::read_MEDIT(in, m, &error)) << error;
  return m;
}

/// Two overlapping balls in a box: three materials, triple lines.
Mesh analytic_mesh() {
  auto norm = [](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); };
  auto d1 = [=](const P& p) { return norm(p.x() + 0.21, p.y() - 0.03, p.z() + 0.02); };
  auto d2 = [=](const P& p) { return norm(p.x() - 0.19, p.y() + 0.05, p.z() - 0.01); };
  const CGAL::Implicit_functions_cleaving_domain_3<K> domain(
      std::vector<Function>{[=](const P& p) { return std::min(d1(p), d2(p)) - 0.42; },
                            [=](const P& p) { return 0.42 - d1(p); },
                            [=](const P& p) { return 0.42 - d2(p); }},
      K::Iso_cuboid_3(-1, -1, -1, 1, 1, 1));
  return CGAL::make_cleaved_mesh_3(domain, CGAL::Cleaving_criteria_3<K>(np::cell_size = 0.04));
}

bool shared_volume_exists(const std::string& path) { return std::filesystem::exists(path); }

const std::string shared_volume = std::string(LC3_SHARED_DATA_DIR) + "/itksnap_mricrop_seg.nrrd";

Mesh shared_mesh() {
  const LC::Label_image image = LC::read_label_image(shared_volume);
  const CGAL::Labeled_image_cleaving_domain_3<K> domain(image);
  return CGAL::make_cleaved_mesh_3(domain, CGAL::Cleaving_criteria_3<K>());
}

// ------------------------------------------------ the serial computations

/// The sums, extremes and counts of the per-tetrahedron loop of check_mesh(),
/// computed as the serial checker did: one loop in tetrahedron order, the
/// volumes with Neumaier's compensated sum.
struct Serial_reference {
  std::size_t inverted = 0, flat = 0, small = 0, large = 0;
  double volume = 0, dihedral_min = 0, dihedral_max = 0;
  std::map<int, double> volumes;
  std::map<int, std::size_t> counts;
  LC::Dihedral_angle_histogram histogram;
  CGAL::Bbox_3 box;
};

Serial_reference serial_reference(const Mesh& m) {
  Serial_reference s;
  std::vector<LC::Double_point_3> p;
  for (const auto& q : m.points) p.push_back({q.x(), q.y(), q.z()});
  double lo[3] = {p[0][0], p[0][1], p[0][2]}, hi[3] = {lo[0], lo[1], lo[2]};
  for (const auto& q : p)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], q[c]);
      hi[c] = std::max(hi[c], q[c]);
    }
  s.box = CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  LC::internal::Compensated_sum total;
  std::map<int, LC::internal::Compensated_sum> per_material;
  double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin;
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& T = m.tetrahedra[t];
    const auto o = CGAL::orientation(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]);
    if (o == CGAL::NEGATIVE) ++s.inverted;
    if (o == CGAL::COPLANAR) ++s.flat;
    const double v = LC::internal::signed_volume(p[T[0]], p[T[1]], p[T[2]], p[T[3]]);
    total.add(v);
    per_material[m.materials[t]].add(v);
    ++s.counts[m.materials[t]];
    const auto a = LC::dihedral_angles(p[T[0]], p[T[1]], p[T[2]], p[T[3]]);
    const double amin = *std::min_element(a.begin(), a.end()), amax = *std::max_element(a.begin(), a.end());
    for (double x : a) s.histogram.add(x);
    dmin = std::min(dmin, amin);
    dmax = std::max(dmax, amax);
    if (amin < 10.0) ++s.small;
    if (amax > 170.0) ++s.large;
  }
  s.volume = total.value();
  for (const auto& [label, sum] : per_material) s.volumes[label] = sum.value();
  s.dihedral_min = dmin;
  s.dihedral_max = dmax;
  return s;
}

/// write_MEDIT() as a plain serial loop (the format of doc/user_manual.md).
std::string serial_medit(const Mesh& m) {
  auto real = [](double v) {
    char b[40];
    return std::string(b, std::to_chars(b, b + sizeof b, v, std::chars_format::general, 17).ptr);
  };
  const auto patches = LC::internal::medit_patches(m.triangle_materials);
  std::string s = "MeshVersionFormatted 1\nDimension 3\n";
  s += "# Written by Lattice Cleaving 3. Tetrahedra ref = material label.\n";
  s += "# Triangles ref = patch id of the unordered material pair (-1 = outside):\n";
  for (std::size_t i = 0; i < patches.size(); ++i)
    s += "# patch " + std::to_string(i + 1) + " = materials " + std::to_string(patches[i][0]) + " " +
         std::to_string(patches[i][1]) + "\n";
  s += "Vertices\n" + std::to_string(m.points.size()) + "\n";
  for (const auto& p : m.points) s += real(p.x()) + " " + real(p.y()) + " " + real(p.z()) + " 0\n";
  s += "Tetrahedra\n" + std::to_string(m.tetrahedra.size()) + "\n";
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    for (auto v : m.tetrahedra[t]) s += std::to_string(v + 1) + " ";
    s += std::to_string(m.materials[t]) + "\n";
  }
  s += "Triangles\n" + std::to_string(m.triangles.size()) + "\n";
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    for (auto v : m.triangles[i]) s += std::to_string(v + 1) + " ";
    const auto& ab = m.triangle_materials[i];
    const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
    s += std::to_string(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin() + 1) + "\n";
  }
  return s + "End\n";
}

/// write_TETGEN_ele() as a plain serial loop.
std::string serial_tetgen_ele(const Mesh& m) {
  std::string s = std::to_string(m.tetrahedra.size()) + " 4 1\n";
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    s += std::to_string(t);
    for (auto v : m.tetrahedra[t]) s += " " + std::to_string(v);
    s += " " + std::to_string(m.materials[t]) + "\n";
  }
  return s + "# Written by Lattice Cleaving 3. Region attribute = material label.\n";
}

// ------------------------------------------------------- what is compared

std::string report_json(const LC::Mesh_check_report& r) {
  std::ostringstream os;
  LC::write_report_json(os, r);
  LC::write_report_text(os, r);
  return os.str();
}

/// Every writer's bytes, by name.
std::map<std::string, std::string> all_writers(const Mesh& m, unsigned threads) {
  using CGAL::IO::VTU_encoding;
  std::map<std::string, std::string> out;
  auto add = [&](const std::string& name, const std::function<bool(std::ostream&)>& write) {
    std::ostringstream os;
    EXPECT_TRUE(write(os)) << name << ", " << threads << " threads";
    out[name] = os.str();
  };
  const auto t = np::threads = threads;
  add("medit", [&](std::ostream& os) { return CGAL::IO::write_MEDIT(os, m, t); });
  add("meshb3", [&](std::ostream& os) { return CGAL::IO::write_MESHB(os, m, t); });
  add("meshb2", [&](std::ostream& os) { return CGAL::IO::write_MESHB(os, m, 2, t); });
  add("vtu ascii", [&](std::ostream& os) { return CGAL::IO::write_VTU(os, m, t); });
  for (auto [name, e] : {std::pair<const char*, VTU_encoding>{"raw", VTU_encoding::raw},
                         {"zlib", VTU_encoding::zlib},
                         {"zlib_fast", VTU_encoding::zlib_fast}}) {
    add(std::string("vtu ") + name,
        [&](std::ostream& os) { return CGAL::IO::write_VTU(os, m, e, 1, threads); });
    add(std::string("vtu interfaces ") + name,
        [&](std::ostream& os) { return CGAL::IO::write_VTU_interfaces(os, m, e, 1, threads); });
  }
  add("vtu interfaces ascii", [&](std::ostream& os) {
    return CGAL::IO::write_VTU_interfaces(os, m, VTU_encoding::ascii, 1, threads);
  });
  add("gmsh ascii", [&](std::ostream& os) { return CGAL::IO::write_GMSH(os, m, t); });
  add("gmsh binary", [&](std::ostream& os) { return CGAL::IO::write_GMSH_binary(os, m, t); });
  add("tetgen node", [&](std::ostream& os) { return CGAL::IO::write_TETGEN_node(os, m, t); });
  add("tetgen ele", [&](std::ostream& os) { return CGAL::IO::write_TETGEN_ele(os, m, t); });
  for (const auto& ab : CGAL::IO::interface_material_pairs(m))
    add("surface " + CGAL::IO::interface_surface_file_name(ab[0], ab[1]),
        [&](std::ostream& os) { return CGAL::IO::write_interface_surface_OFF(os, m, ab[0], ab[1], t); });
  return out;
}

/// The checks of a valid mesh: the report and the writers' bytes for every
/// thread count against the serial results.
void expect_independent_of_threads(const Mesh& m, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_GT(m.tetrahedra.size(), 4 * LC::internal::check_grain) << "too small for several chunks";
  // The serial results, computed here.
  const Serial_reference s = serial_reference(m);
  const std::size_t medit_hash = hash_of(serial_medit(m));
  const std::size_t ele_hash = hash_of(serial_tetgen_ele(m));

  std::size_t report_hash = 0;
  std::map<std::string, std::size_t> writer_hash;
  for (unsigned t : thread_counts) {
    SCOPED_TRACE(std::to_string(t) + " threads");
    const auto r = LC::check_mesh(m, np::threads = t);
    EXPECT_TRUE(r.valid());
    EXPECT_TRUE(r.triangles_valid());
    // Bit for bit the serial loop's sums, extremes and counts.
    EXPECT_EQ(r.volume, s.volume);
    EXPECT_EQ(r.dihedral_min, s.dihedral_min);
    EXPECT_EQ(r.dihedral_max, s.dihedral_max);
    EXPECT_EQ(r.inverted_tetrahedra, s.inverted);
    EXPECT_EQ(r.flat_tetrahedra, s.flat);
    EXPECT_EQ(r.small_angle_tetrahedra, s.small);
    EXPECT_EQ(r.large_angle_tetrahedra, s.large);
    EXPECT_EQ(r.histogram.bins(), s.histogram.bins());
    EXPECT_TRUE(r.box == s.box);
    ASSERT_EQ(r.materials.size(), s.volumes.size());
    for (const auto& [label, stats] : r.materials) {
      EXPECT_EQ(stats.volume, s.volumes.at(label)) << "material " << label;
      EXPECT_EQ(stats.tetrahedra, s.counts.at(label)) << "material " << label;
    }
    const std::size_t h = hash_of(report_json(r));
    if (t == 1) report_hash = h;
    EXPECT_EQ(h, report_hash) << "report differs from the one-thread report";

    const auto files = all_writers(m, t);
    EXPECT_EQ(hash_of(files.at("medit")), medit_hash) << "medit differs from the serial writer";
    EXPECT_EQ(hash_of(files.at("tetgen ele")), ele_hash) << "tetgen .ele differs from the serial writer";
    for (const auto& [name, bytes] : files) {
      EXPECT_FALSE(bytes.empty()) << name;
      if (t == 1) writer_hash[name] = hash_of(bytes);
      EXPECT_EQ(hash_of(bytes), writer_hash[name]) << name << " differs from the one-thread bytes";
    }
  }
}

// ------------------------------------------------------------------ tests

TEST(ParallelIo, ExactSumIsTheCorrectlyRoundedSumInAnyOrder) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-1074, 1000);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> x;
    const int n = 1 + int(rng() % 3000);
    for (int i = 0; i < n; ++i) {
      switch (trial % 4) {
        case 0:  // volumes: positive, similar sizes
          x.push_back(std::ldexp(0.5 + 0.5 * std::abs(unit(rng)), -20));
          break;
        case 1:  // any magnitude, any sign (subnormals included)
          x.push_back(std::ldexp(unit(rng), exponent(rng)));
          break;
        case 2:  // cancellation: pairs that nearly cancel, and one tiny term
          x.push_back(unit(rng) * 1e10);
          x.push_back(-x.back() * (1 + 1e-15));
          break;
        default:  // near the top of the range, no overflow of the sum
          x.push_back(std::ldexp(unit(rng), 1010));
      }
    }
    CGAL::Gmpq exact(0);
    for (double v : x) exact += CGAL::Gmpq(v);
    LC::internal::Exact_sum sum;
    for (double v : x) sum.add(v);
    const double r = sum.value();
    ASSERT_TRUE(std::isfinite(r));
    // Nearest double: no neighbour of r is closer to the exact sum.
    const CGAL::Gmpq err = CGAL::abs(exact - CGAL::Gmpq(r));
    for (double nb : {std::nextafter(r, -INFINITY), std::nextafter(r, INFINITY)})
      if (std::isfinite(nb)) {
        EXPECT_LE(err, CGAL::abs(exact - CGAL::Gmpq(nb))) << "trial " << trial;
      }
    // Any order, any split into partial sums combined in any order.
    std::shuffle(x.begin(), x.end(), rng);
    std::vector<LC::internal::Exact_sum> parts(7);
    for (std::size_t i = 0; i < x.size(); ++i) parts[rng() % parts.size()].add(x[i]);
    LC::internal::Exact_sum combined;
    for (std::size_t i = parts.size(); i-- > 0;) combined.add(parts[i]);
    EXPECT_EQ(combined.value(), r) << "trial " << trial;
    if (trial % 4 == 0) {
      // Well-conditioned sums: the compensated sum of the serial checker is
      // correctly rounded too.
      LC::internal::Compensated_sum c;
      for (double v : x) c.add(v);
      EXPECT_EQ(c.value(), r);
    }
  }
  LC::internal::Exact_sum empty, special;
  EXPECT_EQ(empty.value(), 0.0);
  special.add(1.0);
  special.add(std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(special.value()));
  LC::internal::Exact_sum tiny;
  tiny.add(std::numeric_limits<double>::denorm_min());
  tiny.add(std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(tiny.value(), 2 * std::numeric_limits<double>::denorm_min());
  LC::internal::Exact_sum huge;
  huge.add(std::numeric_limits<double>::max());
  huge.add(std::numeric_limits<double>::max());
  EXPECT_EQ(huge.value(), std::numeric_limits<double>::infinity());
  LC::internal::Exact_sum tie;  // 1 + 2^-53 is halfway: ties to even (1)
  tie.add(1.0);
  tie.add(std::ldexp(1.0, -53));
  EXPECT_EQ(tie.value(), 1.0);
  tie.add(std::ldexp(1.0, -105));  // just above halfway: up
  EXPECT_EQ(tie.value(), std::nextafter(1.0, 2.0));
}

TEST(ParallelIo, BundledMeshAndKuhnBox) {
  const Mesh bundled = bundled_mesh();
  // Small: only compare across thread counts (a single chunk is no test of
  // the chunking, but the bundled file must go through the same code).
  const auto r1 = report_json(LC::check_mesh(bundled, np::threads = 1));
  const auto w1 = all_writers(bundled, 1);
  for (unsigned t : thread_counts) {
    EXPECT_EQ(report_json(LC::check_mesh(bundled, np::threads = t)), r1) << t << " threads";
    EXPECT_TRUE(all_writers(bundled, t) == w1) << t << " threads";
  }
  expect_independent_of_threads(LC::make_kuhn_box_mesh<K>(28), "Kuhn box 28^3");
}

TEST(ParallelIo, AnalyticDomain) { expect_independent_of_threads(analytic_mesh(), "two balls"); }

TEST(ParallelIo, SharedVolume) {
  if (!shared_volume_exists(shared_volume)) GTEST_SKIP() << shared_volume << " not found";
  expect_independent_of_threads(shared_mesh(), "itksnap_mricrop_seg");
}

TEST(ParallelIo, InvalidMeshGetsTheSerialMessages) {
  // A Kuhn box (many chunks of tetrahedra, vertices and faces) with errors
  // spread over the chunks.
  Mesh m = LC::make_kuhn_box_mesh<K>(28);
  m.points.push_back(m.points[20000]);  // a duplicated (and unreferenced) vertex
  const std::size_t nt = m.tetrahedra.size();
  const std::vector<std::size_t> inverted = {7, 16390, 40000, 65536, 99999, nt - 3};
  for (std::size_t t : inverted) std::swap(m.tetrahedra[t][0], m.tetrahedra[t][1]);
  const std::size_t out_of_range = 50001;
  m.tetrahedra[out_of_range][2] = std::uint32_t(m.points.size() + 5);
  const std::size_t repeated = 120000;
  m.tetrahedra[repeated][3] = m.tetrahedra[repeated][0];
  m.triangles[10][1] = m.triangles[10][0];                                                // a bad triangle
  m.triangle_materials[20] = {m.triangle_materials[20][1], m.triangle_materials[20][0]};  // wrong pair

  // The tetrahedron loop's messages, in tetrahedron order, come first.
  std::vector<std::pair<std::size_t, std::string>> tet_messages;
  for (std::size_t t : inverted)
    tet_messages.push_back(
        {t, "tetrahedron " + std::to_string(t + 1) + " is inverted (negative orientation)"});
  tet_messages.push_back({out_of_range, "tetrahedron " + std::to_string(out_of_range + 1) +
                                            " has a vertex index outside [1, " +
                                            std::to_string(m.points.size()) + "]"});
  tet_messages.push_back(
      {repeated, "tetrahedron " + std::to_string(repeated + 1) + " repeats a vertex index"});
  std::sort(tet_messages.begin(), tet_messages.end());

  LC::Mesh_check_options options;
  options.max_messages = 100000;
  std::string reference;
  std::vector<std::string> all_messages;
  for (unsigned t : thread_counts) {
    SCOPED_TRACE(std::to_string(t) + " threads");
    const auto r = LC::check_mesh(m, options, np::threads = t);
    EXPECT_FALSE(r.valid());
    EXPECT_FALSE(r.triangles_valid());
    EXPECT_EQ(r.inverted_tetrahedra, inverted.size());
    EXPECT_EQ(r.index_errors, 1u);
    EXPECT_EQ(r.repeated_index_tetrahedra, 1u);
    EXPECT_EQ(r.duplicated_vertices, 1u);
    EXPECT_EQ(r.unreferenced_vertices, 1u);
    EXPECT_EQ(r.triangle_index_errors, 1u);
    EXPECT_GT(r.open_faces, 0u);
    EXPECT_GE(r.inconsistent_triangle_materials, 1u);
    ASSERT_GE(r.messages.size(), tet_messages.size() + 4);
    for (std::size_t i = 0; i < tet_messages.size(); ++i) EXPECT_EQ(r.messages[i], tet_messages[i].second);
    EXPECT_NE(
        std::find(r.messages.begin(), r.messages.end(),
                  "vertices 20001 and " + std::to_string(m.points.size()) + " have identical coordinates"),
        r.messages.end());
    const std::string text = report_json(r);
    if (t == 1) {
      reference = text;
      all_messages = r.messages;
    }
    EXPECT_EQ(text, reference);
    // The default cap keeps the first 20 of the same list.
    const auto capped = LC::check_mesh(m, np::threads = t);
    ASSERT_EQ(capped.messages.size(), 20u);
    EXPECT_TRUE(std::equal(capped.messages.begin(), capped.messages.end(), all_messages.begin()));
  }
}

TEST(ParallelIo, MeshFilesAreIdenticalAndAtomicForAnyThreadCount) {
  const Mesh m = LC::make_kuhn_box_mesh<K>(24);
  namespace fs = std::filesystem;
  auto read = [](const std::string& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  std::map<std::string, std::size_t> reference;
  for (unsigned t : thread_counts) {
    const std::string dir = lc3_test::tmp().file("files_" + std::to_string(t));
    fs::create_directories(dir);
    for (bool ascii : {false, true})
      for (const char* name : {"m.mesh", "m.meshb", "m.vtu", "m.vtm", "m.msh", "m.node"}) {
        LC::IO::Mesh_output_options o;
        o.ascii = ascii;
        o.threads = t;
        for (const auto& f : LC::IO::write_mesh_files(dir + "/" + name, m, o)) {
          const std::string key = (ascii ? "ascii " : "") + fs::path(f).filename().string();
          const std::size_t h = hash_of(read(f));
          if (t == 1) reference[key] = h;
          EXPECT_EQ(h, reference[key]) << key << ", " << t << " threads";
        }
      }
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(reference.size(), 2 * 9u);
}

TEST(ParallelIo, ThreadsParameterIsChecked) {
  const Mesh m = LC::make_kuhn_box_mesh<K>(2);
  std::ostringstream os;
  EXPECT_THROW(CGAL::IO::write_MEDIT(os, m, np::threads = -1), std::invalid_argument);
  EXPECT_THROW(LC::check_mesh(m, np::threads = 2000), std::invalid_argument);
  EXPECT_TRUE(LC::check_mesh(m, np::threads = 0).valid());  // 0: all hardware threads
  EXPECT_TRUE(CGAL::IO::write_MEDIT(os, m, np::threads = 0));
  // An empty mesh on many threads.
  const Mesh empty;
  EXPECT_EQ(report_json(LC::check_mesh(empty, np::threads = 8)), report_json(LC::check_mesh(empty)));
  EXPECT_TRUE(all_writers(empty, 8) == all_writers(empty, 1));
}

TEST(ParallelIo, WriterErrorReachesTheCaller) {
  // A stream whose buffer throws on a worker-formatted chunk's write.
  struct Failing : std::streambuf {
    std::size_t left = 100000;
    std::streamsize xsputn(const char*, std::streamsize n) override {
      if (std::size_t(n) > left) throw std::runtime_error("disk full");
      left -= std::size_t(n);
      return n;
    }
    int_type overflow(int_type c) override { return xsputn(nullptr, 1) == 1 ? c : traits_type::eof(); }
  };
  const Mesh m = LC::make_kuhn_box_mesh<K>(20);
  for (unsigned t : thread_counts) {
    Failing buffer;
    std::ostream os(&buffer);
    os.exceptions(std::ios::badbit);
    EXPECT_THROW(CGAL::IO::write_MEDIT(os, m, np::threads = t), std::exception) << t << " threads";
  }
}

}  // namespace
