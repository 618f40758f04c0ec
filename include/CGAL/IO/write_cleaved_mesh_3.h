// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Medit (.mesh, ASCII) output and input of CGAL::Cleaved_mesh_3.
// The file layout and the reference numbers are documented in
// doc/user_manual.md, section "Medit files".

#ifndef CGAL_IO_WRITE_CLEAVED_MESH_3_H
#define CGAL_IO_WRITE_CLEAVED_MESH_3_H

#include <CGAL/Cleaved_mesh_3.h>
#include <CGAL/Lattice_cleaving_3/mesh_faces.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <istream>
#include <iterator>
#include <limits>
#include <locale>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {

/// Buffered, locale-independent text output: numbers go through
/// std::to_chars, which ignores the global and the stream locale.
class Medit_writer {
 public:
  explicit Medit_writer(std::ostream& os) : os_(os) { buffer_.reserve(capacity + 64); }
  ~Medit_writer() { flush(); }

  void text(const char* s) {
    buffer_ += s;
    maybe_flush();
  }
  template <class Int>
  void integer(Int v) {
    char buf[24];
    const auto res = std::to_chars(buf, buf + sizeof(buf), v);
    buffer_.append(buf, res.ptr);
  }
  // max_digits10 (17) significant digits in the shortest of %e / %f style:
  // every double reads back to itself.
  void real(double v) {
    char buf[40];
    const auto res = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general,
                                   std::numeric_limits<double>::max_digits10);
    buffer_.append(buf, res.ptr);
  }
  /// The three coordinates of a point, separated by spaces (no newline).
  template <class Point>
  void point(const Point& p) {
    real(CGAL::to_double(p.x()));
    put(' ');
    real(CGAL::to_double(p.y()));
    put(' ');
    real(CGAL::to_double(p.z()));
  }

  void put(char c) {
    buffer_ += c;
    maybe_flush();
  }
  void flush() {
    if (!buffer_.empty()) os_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t capacity = 1 << 20;
  void maybe_flush() {
    if (buffer_.size() >= capacity) flush();
  }
  std::ostream& os_;
  std::string buffer_;
};

/// Sorted list of the unordered material pairs of the triangles; patch id of
/// a pair = 1 + its position.
template <class Pairs>
std::vector<std::array<std::int32_t, 2>> medit_patches(const Pairs& triangle_materials) {
  std::vector<std::array<std::int32_t, 2>> patches;
  patches.reserve(triangle_materials.size());
  for (const auto& ab : triangle_materials)
    patches.push_back({std::min(ab[0], ab[1]), std::max(ab[0], ab[1])});
  std::sort(patches.begin(), patches.end());
  patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
  return patches;
}

/// Tokenizer over a whole medit file held in memory. Skips white space and
/// `#` comments, remembers the line number, and collects our own patch table
/// comments (`# patch ID = materials A B`).
class Medit_tokenizer {
 public:
  explicit Medit_tokenizer(std::string text) : text_(std::move(text)) {}

  /// Next token, or an empty view at the end of input.
  std::pair<const char*, std::size_t> next() {
    skip();
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '#') ++pos_;
    return {text_.data() + begin, pos_ - begin};
  }
  std::size_t line() const { return line_; }
  const std::map<int, std::array<std::int32_t, 2>>& patches() const { return patches_; }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }
  void skip() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (is_space(c)) {
        ++pos_;
      } else if (c == '#') {
        const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
        parse_comment(text_.substr(pos_ + 1, end - pos_ - 1));
        pos_ = end;
      } else {
        break;
      }
    }
  }
  void parse_comment(const std::string& c) {
    std::istringstream in(c);
    in.imbue(std::locale::classic());
    std::string patch, eq, materials;
    int id;
    std::int32_t a, b;
    if (in >> patch >> id >> eq >> materials >> a >> b && patch == "patch" && eq == "=" &&
        materials == "materials")
      patches_[id] = {a, b};
  }

  std::string text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::map<int, std::array<std::int32_t, 2>> patches_;
};

}  // namespace internal
}  // namespace Lattice_cleaving_3

namespace IO {

/// Writes `mesh` as an ASCII medit file (see doc/user_manual.md):
/// `Vertices` (reference 0), `Tetrahedra` (reference = material label),
/// `Triangles` (each interface and boundary triangle once, in the mesh's
/// vertex order; reference = 1-based patch id of the unordered material
/// pair, patches numbered in increasing pair order, the pair table written
/// as `# patch ID = materials A B` comments). Coordinates have
/// `max_digits10` significant digits and do not depend on any locale.
/// Returns false, writing nothing, if the mesh arrays have inconsistent
/// sizes, and false if the stream fails.
template <class K>
bool write_MEDIT(std::ostream& os, const Cleaved_mesh_3<K>& mesh) {
  if (mesh.materials.size() != mesh.tetrahedra.size() ||
      mesh.triangle_materials.size() != mesh.triangles.size())
    return false;
  const auto patches = Lattice_cleaving_3::internal::medit_patches(mesh.triangle_materials);
  {
    Lattice_cleaving_3::internal::Medit_writer w(os);
    w.text("MeshVersionFormatted 1\nDimension 3\n");
    w.text("# Written by Lattice Cleaving 3. Tetrahedra ref = material label.\n");
    w.text("# Triangles ref = patch id of the unordered material pair (-1 = outside):\n");
    for (std::size_t i = 0; i < patches.size(); ++i) {
      w.text("# patch ");
      w.integer(i + 1);
      w.text(" = materials ");
      w.integer(patches[i][0]);
      w.put(' ');
      w.integer(patches[i][1]);
      w.put('\n');
    }
    w.text("Vertices\n");
    w.integer(mesh.points.size());
    w.put('\n');
    for (const auto& p : mesh.points) {
      w.point(p);
      w.text(" 0\n");
    }
    w.text("Tetrahedra\n");
    w.integer(mesh.tetrahedra.size());
    w.put('\n');
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      for (auto v : mesh.tetrahedra[t]) {
        w.integer(std::uint64_t(v) + 1);
        w.put(' ');
      }
      w.integer(mesh.materials[t]);
      w.put('\n');
    }
    w.text("Triangles\n");
    w.integer(mesh.triangles.size());
    w.put('\n');
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (auto v : mesh.triangles[i]) {
        w.integer(std::uint64_t(v) + 1);
        w.put(' ');
      }
      const auto& ab = mesh.triangle_materials[i];
      const std::array<std::int32_t, 2> key = {std::min(ab[0], ab[1]), std::max(ab[0], ab[1])};
      w.integer(std::lower_bound(patches.begin(), patches.end(), key) - patches.begin() + 1);
      w.put('\n');
    }
    w.text("End\n");
  }
  return static_cast<bool>(os);
}

/// Reads an ASCII medit file into `mesh` (which is cleared first).
///
/// Reads the files of `write_MEDIT()` back exactly, and the files of CGAL
/// Mesh_3's `output_to_medit()` and of other medit writers: `#` comments
/// anywhere, vertex references ignored, triangles listed twice (once per
/// side) kept once (first occurrence), `Edges`, `Corners`, `Ridges`,
/// `Required*`, `Normals`, `Tangents` and surface `Quadrilaterals` skipped.
/// Volume elements other than tetrahedra (hexahedra, prisms, pyramids) are an
/// error, since they cannot be represented. Tetrahedron references become
/// the materials. The material pair of each triangle is recomputed from the
/// tetrahedra on its two sides (exact, by vertex indices): `{a, b}` with the
/// triangle's normal pointing from `a` into `b`, and `outside_material` on
/// the side without a tetrahedron; a triangle that is no tetrahedron face
/// gets the pair of its patch comment if there is one, else
/// `{outside_material, outside_material}`.
///
/// Returns false on a syntax or range error; `*error` (if given) then holds
/// a message with the line number, and `mesh` is empty.
template <class K>
bool read_MEDIT(std::istream& is, Cleaved_mesh_3<K>& mesh, std::string* error) {
  using Mesh = Cleaved_mesh_3<K>;
  using Index = typename Mesh::Index;
  using Lattice_cleaving_3::internal::Medit_tokenizer;
  mesh.clear();

  std::string text;
  {
    std::ostringstream buffer;
    buffer << is.rdbuf();
    if (is.bad()) {
      if (error) *error = "medit: read error";
      return false;
    }
    text = std::move(buffer).str();
  }
  Medit_tokenizer tok(std::move(text));
  std::string message;
  auto fail = [&](const std::string& what) {
    if (error) {
      std::ostringstream s;
      s << "medit, line " << tok.line() << ": " << what;
      *error = s.str();
    }
    mesh.clear();
    return false;
  };
  auto fail_after_parse = [&](const std::string& what) {
    if (error) *error = "medit: " + what;
    mesh.clear();
    return false;
  };
  auto token_string = [](std::pair<const char*, std::size_t> t) { return std::string(t.first, t.second); };
  auto parse_int = [&](auto& value, const char* what) {
    auto t = tok.next();
    const char* b = t.first;
    const char* e = t.first + t.second;
    if (b != e && *b == '+') ++b;
    const auto res = std::from_chars(b, e, value);
    if (t.second == 0 || res.ec != std::errc() || res.ptr != e) {
      message = std::string("expected ") + what +
                (t.second ? ", found '" + token_string(t) + "'" : ", found end of file");
      return false;
    }
    return true;
  };
  auto parse_real = [&](double& value, const char* what) {
    auto t = tok.next();
    const char* b = t.first;
    const char* e = t.first + t.second;
    if (b != e && *b == '+') ++b;
    const auto res = std::from_chars(b, e, value);
    if (t.second == 0 || res.ec != std::errc() || res.ptr != e || !std::isfinite(value)) {
      message = std::string("expected ") + what +
                (t.second ? ", found '" + token_string(t) + "'" : ", found end of file");
      return false;
    }
    return true;
  };
  auto parse_count = [&](std::size_t& n, const std::string& section) {
    std::uint64_t v = 0;
    if (!parse_int(v, ("the number of " + section).c_str())) return false;
    if (v > (std::uint64_t(1) << 32) - 1) {
      message = "too many " + section;
      return false;
    }
    n = static_cast<std::size_t>(v);
    return true;
  };
  // Skips `n` records of `width` numbers each.
  auto skip_records = [&](std::size_t n, int width, const std::string& section) {
    double dummy;
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < width; ++k)
        if (!parse_real(dummy, ("a value of " + section).c_str())) return false;
    return true;
  };

  std::vector<std::array<std::uint64_t, 3>> raw_triangles;
  std::vector<std::int64_t> triangle_refs;
  std::vector<std::array<std::uint64_t, 4>> raw_tets;
  bool have_vertices = false;
  int dimension = 3;

  static const std::map<std::string, int> skipped = {
      {"Edges", 3},
      {"Corners", 1},
      {"RequiredVertices", 1},
      {"Ridges", 1},
      {"RequiredEdges", 1},
      {"RequiredTriangles", 1},
      {"Quadrilaterals", 5},
      {"NormalAtVertices", 2},
      {"TangentAtVertices", 2},
      {"NormalAtTriangleVertices", 3},
      {"TangentAtEdges", 3},
  };
  static const char* const unsupported[] = {"Hexahedra", "Hexaedra", "Prisms", "Pyramids"};

  for (;;) {
    const auto t = tok.next();
    if (t.second == 0) break;  // "End" is optional
    const std::string key = token_string(t);
    if (key == "End") break;
    if (key == "MeshVersionFormatted") {
      int version = 0;
      if (!parse_int(version, "the mesh version")) return fail(message);
      if (version < 0 || version > 4)
        return fail("unsupported MeshVersionFormatted " + std::to_string(version));
    } else if (key == "Dimension") {
      if (!parse_int(dimension, "the dimension")) return fail(message);
      if (dimension != 3) return fail("only Dimension 3 is supported, not " + std::to_string(dimension));
    } else if (key == "Vertices") {
      std::size_t n;
      if (!parse_count(n, "vertices")) return fail(message);
      mesh.points.reserve(mesh.points.size() + n);
      for (std::size_t i = 0; i < n; ++i) {
        double x, y, z;
        std::int64_t ref;
        if (!parse_real(x, "a vertex coordinate") || !parse_real(y, "a vertex coordinate") ||
            !parse_real(z, "a vertex coordinate") || !parse_int(ref, "a vertex reference"))
          return fail(message);
        mesh.points.emplace_back(x, y, z);
      }
      have_vertices = true;
    } else if (key == "Tetrahedra") {
      std::size_t n;
      if (!parse_count(n, "tetrahedra")) return fail(message);
      raw_tets.reserve(raw_tets.size() + n);
      mesh.materials.reserve(mesh.materials.size() + n);
      for (std::size_t i = 0; i < n; ++i) {
        std::array<std::uint64_t, 4> v;
        std::int32_t ref;
        for (auto& x : v)
          if (!parse_int(x, "a tetrahedron vertex index")) return fail(message);
        if (!parse_int(ref, "a tetrahedron reference (32-bit integer)")) return fail(message);
        // Checked here when possible, to name the line.
        if (have_vertices)
          for (auto x : v)
            if (x < 1 || x > mesh.points.size())
              return fail("tetrahedron " + std::to_string(raw_tets.size() + 1) + ": vertex index " +
                          std::to_string(x) + " out of range [1, " + std::to_string(mesh.points.size()) +
                          "]");
        raw_tets.push_back(v);
        mesh.materials.push_back(ref);
      }
    } else if (key == "Triangles") {
      std::size_t n;
      if (!parse_count(n, "triangles")) return fail(message);
      for (std::size_t i = 0; i < n; ++i) {
        std::array<std::uint64_t, 3> v;
        std::int64_t ref;
        for (auto& x : v)
          if (!parse_int(x, "a triangle vertex index")) return fail(message);
        if (!parse_int(ref, "a triangle reference")) return fail(message);
        if (have_vertices) {
          for (auto x : v)
            if (x < 1 || x > mesh.points.size())
              return fail("triangle " + std::to_string(raw_triangles.size() + 1) + ": vertex index " +
                          std::to_string(x) + " out of range [1, " + std::to_string(mesh.points.size()) +
                          "]");
          if (v[0] == v[1] || v[0] == v[2] || v[1] == v[2])
            return fail("triangle " + std::to_string(raw_triangles.size() + 1) + " repeats a vertex index");
        }
        raw_triangles.push_back(v);
        triangle_refs.push_back(ref);
      }
    } else if (key == "Normals" || key == "Tangents") {
      std::size_t n;
      if (!parse_count(n, key) || !skip_records(n, dimension, key)) return fail(message);
    } else if (skipped.count(key)) {
      std::size_t n;
      if (!parse_count(n, key) || !skip_records(n, skipped.at(key), key)) return fail(message);
    } else if (std::find(std::begin(unsupported), std::end(unsupported), key) != std::end(unsupported)) {
      return fail("unsupported element section '" + key + "' (only tetrahedral meshes can be read)");
    } else {
      return fail("unknown keyword '" + key + "'");
    }
  }
  if (!have_vertices) return fail("no Vertices section");

  const std::size_t nv = mesh.points.size();
  mesh.tetrahedra.reserve(raw_tets.size());
  for (std::size_t i = 0; i < raw_tets.size(); ++i) {
    typename Mesh::Tetrahedron T;
    for (int k = 0; k < 4; ++k) {
      if (raw_tets[i][k] < 1 || raw_tets[i][k] > nv)
        return fail_after_parse("tetrahedron " + std::to_string(i + 1) + ": vertex index " +
                                std::to_string(raw_tets[i][k]) + " out of range [1, " + std::to_string(nv) +
                                "]");
      T[k] = static_cast<Index>(raw_tets[i][k] - 1);
    }
    mesh.tetrahedra.push_back(T);
  }
  std::vector<typename Mesh::Triangle> triangles(raw_triangles.size());
  for (std::size_t i = 0; i < raw_triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (raw_triangles[i][k] < 1 || raw_triangles[i][k] > nv)
        return fail_after_parse("triangle " + std::to_string(i + 1) + ": vertex index " +
                                std::to_string(raw_triangles[i][k]) + " out of range [1, " +
                                std::to_string(nv) + "]");
      triangles[i][k] = static_cast<Index>(raw_triangles[i][k] - 1);
    }
    const auto& f = triangles[i];
    if (f[0] == f[1] || f[0] == f[2] || f[1] == f[2])
      return fail_after_parse("triangle " + std::to_string(i + 1) + " repeats a vertex index");
  }

  // Material pairs from the adjacent tetrahedra; duplicates dropped.
  constexpr typename Mesh::Material outside = Mesh::outside_material;
  std::vector<char> keep(triangles.size(), 0);
  std::vector<typename Mesh::Material_pair> pairs(triangles.size(), {outside, outside});
  auto tet_ok = [&](std::size_t t) {
    const auto& T = mesh.tetrahedra[t];
    return T[0] != T[1] && T[0] != T[2] && T[0] != T[3] && T[1] != T[2] && T[1] != T[3] && T[2] != T[3];
  };
  const auto& patch_table = tok.patches();
  Lattice_cleaving_3::internal::for_each_face_group(
      nv, mesh.tetrahedra, triangles, [&](std::size_t t) { return !tet_ok(t); },
      [](std::size_t) { return false; },
      [&](const Lattice_cleaving_3::internal::Face_entry* g, std::size_t n) {
        std::size_t tets = 0;
        while (tets < n && !g[tets].is_triangle()) ++tets;
        if (tets == n) return;                // no triangle on this face
        const std::size_t i = g[tets].index;  // first listed copy
        keep[i] = 1;
        if (tets == 0) {
          const auto it = patch_table.find(static_cast<int>(triangle_refs[i]));
          if (it != patch_table.end()) pairs[i] = it->second;
          return;
        }
        typename Mesh::Material into = outside, from = outside;
        bool have_into = false, have_from = false;
        for (std::size_t j = 0; j < tets; ++j) {
          const std::size_t t = g[j].index;
          const bool points_into = Lattice_cleaving_3::internal::triangle_normal_points_into(
              triangles[i], mesh.tetrahedra[t], g[j].local);
          if (points_into && !have_into) {
            into = mesh.materials[t];
            have_into = true;
          } else if (!points_into && !have_from) {
            from = mesh.materials[t];
            have_from = true;
          }
        }
        pairs[i] = {from, into};
      });
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (!keep[i]) continue;
    mesh.triangles.push_back(triangles[i]);
    mesh.triangle_materials.push_back(pairs[i]);
  }
  return true;
}

/// Same as above, without the error message.
template <class K>
bool read_MEDIT(std::istream& is, Cleaved_mesh_3<K>& mesh) {
  return read_MEDIT(is, mesh, nullptr);
}

}  // namespace IO
}  // namespace CGAL

#endif  // CGAL_IO_WRITE_CLEAVED_MESH_3_H
