// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Small locale-independent string helpers shared by the image readers and
// cleave3 (file extensions, case-insensitive header keys).

#ifndef CGAL_LATTICE_CLEAVING_3_IO_TEXT_UTILITIES_H
#define CGAL_LATTICE_CLEAVING_3_IO_TEXT_UTILITIES_H

#include <cctype>
#include <string>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace IO {
namespace internal {

/// ASCII lower case (no locale: header keys and extensions are ASCII).
inline std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Without leading and trailing white space.
inline std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace internal
}  // namespace IO
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_TEXT_UTILITIES_H
