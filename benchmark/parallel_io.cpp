// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// parallel_io: seconds of the mesh checker and of every writer at several
// thread counts (issue #14), and whether their output is the same.
//
//   parallel_io MESH.mesh [REPEATS [THREADS,THREADS,...]]
//
// Reads MESH.mesh (read_MEDIT), then for each stage (check_mesh and each
// writer, to a stream that discards the bytes: the encoding alone, no disk)
// and each thread count (default 1,2) runs it REPEATS times (default 5,
// thread counts interleaved), and prints a Markdown table of the medians
// with the speed-up against the first thread count; the first row times a
// loop of independent arithmetic, the speed-up the machine allows at that
// moment (other processes take cores). Before timing, each
// stage's output (the JSON and text report, the file bytes) is hashed once
// per thread count; the program exits 1 if a hash differs. Used by
// benchmark/parallel_io.sh, which writes the tables of doc/mesh_checker.md
// and doc/io_formats.md.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_VTU.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/IO/write_gmsh.h>
#include <CGAL/IO/write_meshb.h>
#include <CGAL/IO/write_tetgen.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;
namespace np = CGAL::parameters;

/// Discards the bytes; with `hash`, keeps their FNV-1a hash and count.
class Sink : public std::streambuf {
 public:
  explicit Sink(bool hash) : hash_(hash) {}
  std::uint64_t hash() const { return h_; }
  std::uint64_t bytes() const { return n_; }

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (hash_)
      for (std::streamsize i = 0; i < n; ++i) h_ = (h_ ^ static_cast<unsigned char>(s[i])) * 1099511628211ull;
    n_ += std::uint64_t(n);
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      const char ch = traits_type::to_char_type(c);
      xsputn(&ch, 1);
    }
    return traits_type::not_eof(c);
  }

 private:
  bool hash_;
  std::uint64_t h_ = 1469598103934665603ull;
  std::uint64_t n_ = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Stage {
  std::string name;
  std::function<void(std::ostream&, unsigned)> run;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: parallel_io MESH.mesh [REPEATS [THREADS,THREADS,...]]\n";
    return 2;
  }
  const std::string input = argv[1];
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  std::vector<unsigned> threads;
  {
    std::stringstream list(argc > 3 ? argv[3] : "1,2");
    for (std::string item; std::getline(list, item, ',');) threads.push_back(unsigned(std::stoul(item)));
  }
  try {
    Mesh mesh;
    {
      std::ifstream in(input, std::ios::binary);
      std::string err;
      if (!in || !CGAL::IO::read_MEDIT(in, mesh, &err)) throw std::runtime_error(input + ": " + err);
    }
    using CGAL::IO::VTU_encoding;
    const std::vector<Stage> stages = {
        // What the machine gives a perfectly parallel loop at these thread
        // counts now (other processes take cores): the ceiling of the rows
        // below.
        {"calibration (independent arithmetic)",
         [&](std::ostream& os, unsigned t) {
           std::vector<double> sums(256);
           LC::internal::run_with_threads(t, [&] {
             LC::internal::parallel_chunks(sums.size(), 1, [&](std::size_t b, std::size_t) {
               double x = 0;
               for (int i = 0; i < 400000; ++i) x += std::sqrt(double(i) + double(b));
               sums[b] = x;
             });
           });
           for (double x : sums) os << x << '\n';
         }},
        {"check_mesh",
         [&](std::ostream& os, unsigned t) {
           const auto r = LC::check_mesh(mesh, np::threads = t);
           LC::write_report_json(os, r);
           LC::write_report_text(os, r);
         }},
        {"medit ASCII (.mesh)",
         [&](std::ostream& os, unsigned t) { CGAL::IO::write_MEDIT(os, mesh, np::threads = t); }},
        {"medit binary (.meshb)",
         [&](std::ostream& os, unsigned t) { CGAL::IO::write_MESHB(os, mesh, np::threads = t); }},
        {"VTU ASCII", [&](std::ostream& os, unsigned t) { CGAL::IO::write_VTU(os, mesh, np::threads = t); }},
        {"VTU raw",
         [&](std::ostream& os, unsigned t) { CGAL::IO::write_VTU(os, mesh, VTU_encoding::raw, 1, t); }},
        {"VTU zlib",
         [&](std::ostream& os, unsigned t) { CGAL::IO::write_VTU(os, mesh, VTU_encoding::zlib, 1, t); }},
        {"Gmsh ASCII",
         [&](std::ostream& os, unsigned t) { CGAL::IO::write_GMSH(os, mesh, np::threads = t); }},
        {"Gmsh binary",
         [&](std::ostream& os, unsigned t) { CGAL::IO::write_GMSH_binary(os, mesh, np::threads = t); }},
        {"TetGen .node + .ele",
         [&](std::ostream& os, unsigned t) {
           CGAL::IO::write_TETGEN_node(os, mesh, np::threads = t);
           CGAL::IO::write_TETGEN_ele(os, mesh, np::threads = t);
         }},
    };
    bool all_same = true;
    std::ostringstream table;
    table << "| stage | MB |";
    for (unsigned t : threads) table << " s at " << t << " |";
    for (std::size_t i = 1; i < threads.size(); ++i) table << " speed-up at " << threads[i] << " |";
    table << " output identical |\n|---|---|";
    for (std::size_t i = 0; i < 2 * threads.size(); ++i)
      if (i + 1 < 2 * threads.size()) table << "---|";
    table << "---|\n";
    for (const auto& stage : stages) {
      std::vector<std::uint64_t> hashes;
      std::uint64_t bytes = 0;
      for (unsigned t : threads) {
        Sink sink(true);
        std::ostream os(&sink);
        stage.run(os, t);
        hashes.push_back(sink.hash());
        bytes = sink.bytes();
      }
      const bool same =
          std::all_of(hashes.begin(), hashes.end(), [&](std::uint64_t h) { return h == hashes[0]; });
      all_same = all_same && same;
      std::vector<std::vector<double>> seconds(threads.size());
      for (int r = 0; r < repeats; ++r)
        for (std::size_t i = 0; i < threads.size(); ++i) {
          Sink sink(false);
          std::ostream os(&sink);
          const auto t0 = std::chrono::steady_clock::now();
          stage.run(os, threads[i]);
          seconds[i].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
      std::vector<double> med;
      for (const auto& s : seconds) med.push_back(median(s));
      table << "| " << stage.name << " | " << std::fixed << std::setprecision(1) << double(bytes) / 1e6
            << " |";
      table << std::setprecision(3);
      for (double m : med) table << " " << m << " |";
      table << std::setprecision(2);
      for (std::size_t i = 1; i < med.size(); ++i) table << " " << med[0] / med[i] << "x |";
      table << " " << (same ? "yes" : "NO") << " |\n";
      std::cerr << "parallel_io: " << stage.name << " done\n";
    }
    std::cout << "Mesh: " << mesh.points.size() << " vertices, " << mesh.tetrahedra.size() << " tetrahedra, "
              << mesh.triangles.size() << " triangles; median of " << repeats
              << " runs per thread count (interleaved); output to a stream that discards it (no disk); "
                 "MB: bytes written (check_mesh: its JSON and text report).\n\n"
              << table.str();
    if (!all_same) {
      std::cerr << "parallel_io: the output differs between thread counts\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "parallel_io: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
