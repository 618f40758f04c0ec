// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// write_formats_benchmark: how long writing one mesh takes in every output
// format of cleave3 -o, ASCII against binary (issue #13: binary VTU or
// .meshb in at most 1/5 of the ASCII time, at most 1/2 of the ASCII size).
//
//   write_formats_benchmark MESH.mesh DIR [REPEATS [FILE,FILE,...]]
//
// Reads MESH.mesh (read_MEDIT), then writes it REPEATS times (default 3)
// into DIR per format exactly as cleave3 does (write_mesh_files(): an
// atomic write, temporary file + fsync + rename) and also to /dev/null
// (the encoding alone), and prints per format the median and range of
// both times and the size of the files, as a Markdown table row (only the
// cases whose file names are listed, when a list is given). Results and
// the command: doc/io_formats.md, section 4.1.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/IO/write_mesh_files.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
namespace LC = CGAL::Lattice_cleaving_3;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Stats {
  double median, lo, hi;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: write_formats_benchmark MESH.mesh DIR [REPEATS [FILE,FILE,...]]\n";
    return 2;
  }
  const std::string input = argv[1], dir = argv[2];
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  const std::string only = argc > 4 ? "," + std::string(argv[4]) + "," : std::string();
  try {
    CGAL::Cleaved_mesh_3<K> mesh;
    {
      const auto t0 = std::chrono::steady_clock::now();
      std::ifstream in(input, std::ios::binary);
      std::string err;
      if (!in || !CGAL::IO::read_MEDIT(in, mesh, &err)) throw std::runtime_error(input + ": " + err);
      std::cerr << "read " << input << ": " << mesh.points.size() << " vertices, " << mesh.tetrahedra.size()
                << " tetrahedra, " << mesh.triangles.size() << " triangles in " << seconds_since(t0)
                << " s\n";
    }
    std::filesystem::create_directories(dir);
    struct Case {
      const char* name;
      const char* file;
      bool ascii;
      CGAL::IO::VTU_encoding vtu;
    };
    const Case cases[] = {
        {"medit ASCII", "m.mesh", true, CGAL::IO::VTU_encoding::raw},
        {"medit binary (.meshb v3)", "m.meshb", false, CGAL::IO::VTU_encoding::raw},
        {"VTU ASCII (--ascii)", "m_ascii.vtu", true, CGAL::IO::VTU_encoding::raw},
        {"VTU binary raw (default)", "m_raw.vtu", false, CGAL::IO::VTU_encoding::raw},
        {"VTU binary zlib (--vtu-compression zlib)", "m_zlib.vtu", false, CGAL::IO::VTU_encoding::zlib},
        {"VTU binary zlib-fast (--vtu-compression zlib-fast)", "m_zlib_fast.vtu", false,
         CGAL::IO::VTU_encoding::zlib_fast},
        {"Gmsh 4.1 ASCII (--ascii)", "m_ascii.msh", true, CGAL::IO::VTU_encoding::raw},
        {"Gmsh 4.1 binary (default)", "m_binary.msh", false, CGAL::IO::VTU_encoding::raw},
        {"VTM ASCII (--ascii)", "m_ascii.vtm", true, CGAL::IO::VTU_encoding::raw},
        {"VTM binary raw (default)", "m_raw.vtm", false, CGAL::IO::VTU_encoding::raw},
        {"VTM binary zlib-fast", "m_zlib_fast.vtm", false, CGAL::IO::VTU_encoding::zlib_fast},
    };
    std::cout
        << "| format | file | atomic write, median (min-max) s | encoding only (/dev/null) s | size MB |\n";
    std::cout << "|---|---|---|---|---|\n";
    for (const Case& c : cases) {
      if (!only.empty() && only.find("," + std::string(c.file) + ",") == std::string::npos) continue;
      LC::IO::Mesh_output_options options;
      options.ascii = c.ascii;
      options.vtu_binary = c.vtu;
      const std::string path = (std::filesystem::path(dir) / c.file).string();
      std::vector<double> atomic, encode;
      std::vector<std::string> files;
      for (int r = 0; r < repeats; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        files = LC::IO::write_mesh_files(path, mesh, options);
        atomic.push_back(seconds_since(t0));
        t0 = std::chrono::steady_clock::now();
        LC::IO::write_mesh_files(path, mesh, options,
                                 [](const std::string&, const std::function<bool(std::ostream&)>& writer) {
                                   std::ofstream null("/dev/null", std::ios::binary);
                                   if (!writer(null)) throw std::runtime_error("writer failed");
                                 });
        encode.push_back(seconds_since(t0));
      }
      std::uintmax_t bytes = 0;
      for (const auto& f : files) bytes += std::filesystem::file_size(f);
      const Stats a = stats(atomic), e = stats(encode);
      char row[512];
      std::snprintf(row, sizeof(row), "| %s | `%s` | %.2f (%.2f-%.2f) | %.2f (%.2f-%.2f) | %.1f |\n", c.name,
                    c.file, a.median, a.lo, a.hi, e.median, e.lo, e.hi, double(bytes) / 1e6);
      std::cout << row << std::flush;
      for (const auto& f : files) std::filesystem::remove(f);
    }
  } catch (const std::exception& e) {
    std::cerr << "write_formats_benchmark: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
