// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Helpers shared by the test programs.

#ifndef LC3_TEST_SUPPORT_H
#define LC3_TEST_SUPPORT_H

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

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

/// The bytes of v in little- or big-endian order (what a file would hold).
template <class T>
std::vector<unsigned char> to_bytes(const std::vector<T>& v, bool big_endian) {
  std::vector<unsigned char> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  if (big_endian)
    for (std::size_t i = 0; i < b.size(); i += sizeof(T))
      std::reverse(b.begin() + long(i), b.begin() + long(i + sizeof(T)));
  return b;
}

}  // namespace lc3_test

#endif  // LC3_TEST_SUPPORT_H
