// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Helpers shared by the test programs.

#ifndef LC3_TEST_SUPPORT_H
#define LC3_TEST_SUPPORT_H

#include <cstdlib>
#include <string>

#include <stdlib.h>

namespace lc3_test {

/// A private temporary directory, removed when the program ends.
struct Temp_dir {
  std::string path;
  Temp_dir() {
    char buf[] = "/tmp/lc3_test_XXXXXX";
    const char* d = ::mkdtemp(buf);
    path = d ? d : "/tmp";
  }
  ~Temp_dir() { std::system(("rm -rf '" + path + "'").c_str()); }
  Temp_dir(const Temp_dir&) = delete;
  Temp_dir& operator=(const Temp_dir&) = delete;
  std::string file(const std::string& name) const { return path + "/" + name; }
};

/// The test program's temporary directory.
inline Temp_dir& tmp() {
  static Temp_dir t;
  return t;
}

}  // namespace lc3_test

#endif  // LC3_TEST_SUPPORT_H
