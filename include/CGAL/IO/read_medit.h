// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Medit input of CGAL::Cleaved_mesh_3: read_MEDIT() reads ASCII .mesh files
// (ours, CGAL Mesh_3's, other writers') and binary .meshb files (libMeshb /
// GMF versions 1 to 4). The file layout and the reference numbers are
// documented in doc/user_manual.md, section "Medit files".

#ifndef CGAL_IO_READ_MEDIT_H
#define CGAL_IO_READ_MEDIT_H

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

/// The sections of a binary medit file (.meshb, libMeshb/GMF versions 1 to
/// 4, either byte order) that read_MEDIT() keeps, in file order; other
/// keywords are skipped through their next-keyword offset. Returns an
/// empty string on success, else the problem.
struct Meshb_content {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::uint64_t, 4>> tets;
  std::vector<std::int32_t> tet_refs;
  std::vector<std::array<std::uint64_t, 3>> triangles;
  std::vector<std::int64_t> triangle_refs;
  bool has_vertices = false;
};

inline bool is_meshb(const std::string& data) {
  if (data.size() < 8) return false;
  std::uint32_t code;
  std::memcpy(&code, data.data(), 4);
  return code == 1 || code == 16777216;
}

inline std::string parse_meshb(const std::string& data, Meshb_content& out) {
  std::size_t at = 0;
  std::uint32_t first;
  std::memcpy(&first, data.data(), 4);
  const bool swap = first != 1;
  auto raw = [&](void* v, std::size_t n) {
    if (at + n > data.size()) return false;
    std::memcpy(v, data.data() + at, n);
    if (swap) std::reverse(static_cast<unsigned char*>(v), static_cast<unsigned char*>(v) + n);
    at += n;
    return true;
  };
  auto offset_text = [&] { return " (byte " + std::to_string(at) + ")"; };
  std::int32_t code = 0, version = 0;
  raw(&code, 4);
  if (!raw(&version, 4) || version < 1 || version > 4)
    return "unsupported .meshb version " + std::to_string(version) + " (1 to 4 are read)";
  const std::size_t real_size = version == 1 ? 4 : 8, int_size = version == 4 ? 8 : 4;
  const std::size_t pos_size = version >= 3 ? 8 : 4;
  auto get_int = [&](std::int64_t& v) {
    if (int_size == 8) return raw(&v, 8);
    std::int32_t i;
    if (!raw(&i, 4)) return false;
    v = i;
    return true;
  };
  auto get_real = [&](double& v) {
    if (real_size == 8) return raw(&v, 8);
    float f;
    if (!raw(&f, 4)) return false;
    v = f;
    return true;
  };
  auto get_count = [&](std::uint64_t& n, std::size_t record, const char* what) -> std::string {
    std::int64_t c;
    if (!get_int(c)) return std::string("truncated ") + what + " header" + offset_text();
    if (c < 0 || c > std::int64_t((std::uint64_t(1) << 32) - 1))
      return "bad number of " + std::string(what) + " " + std::to_string(c) + offset_text();
    if (std::uint64_t(c) * record > data.size() - at)
      return std::string("truncated ") + what + ": " + std::to_string(c) + " entries announced" +
             offset_text();
    n = std::uint64_t(c);
    return {};
  };
  int dimension = 3;
  for (;;) {
    if (at == data.size()) break;  // End is optional
    std::int32_t keyword;
    if (!raw(&keyword, 4)) return "truncated keyword" + offset_text();
    if (keyword == 54) break;  // End
    std::int64_t next = 0;
    if (pos_size == 8) {
      if (!raw(&next, 8)) return "truncated keyword header" + offset_text();
    } else {
      std::int32_t n32;
      if (!raw(&n32, 4)) return "truncated keyword header" + offset_text();
      next = n32;
    }
    std::string problem;
    std::uint64_t n = 0;
    if (keyword == 3) {  // Dimension
      std::int32_t d;
      if (!raw(&d, 4)) return "truncated Dimension" + offset_text();
      dimension = d;
      if (dimension != 3) return "only Dimension 3 is supported, not " + std::to_string(dimension);
    } else if (keyword == 4) {  // Vertices
      if (!(problem = get_count(n, 3 * real_size + int_size, "vertices")).empty()) return problem;
      out.has_vertices = true;
      out.points.reserve(out.points.size() + n);
      for (std::uint64_t i = 0; i < n; ++i) {
        // The count was checked against the bytes left: these reads succeed.
        std::array<double, 3> p = {0, 0, 0};
        std::int64_t ref = 0;
        get_real(p[0]), get_real(p[1]), get_real(p[2]), get_int(ref);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
          return "vertex " + std::to_string(out.points.size() + 1) + " has a non-finite coordinate";
        out.points.push_back(p);
      }
    } else if (keyword == 8 || keyword == 6) {  // Tetrahedra, Triangles
      const bool tet = keyword == 8;
      if (!(problem = get_count(n, (tet ? 5 : 4) * int_size, tet ? "tetrahedra" : "triangles")).empty())
        return problem;
      for (std::uint64_t i = 0; i < n; ++i) {
        std::int64_t v[4] = {0, 0, 0, 0}, ref = 0;
        for (int k = 0; k < (tet ? 4 : 3); ++k) {
          get_int(v[k]);
          if (v[k] < 1)
            return std::string(tet ? "tetrahedron " : "triangle ") +
                   std::to_string((tet ? out.tets.size() : out.triangles.size()) + 1) + ": vertex index " +
                   std::to_string(v[k]) + " out of range";
        }
        get_int(ref);
        if (tet) {
          if (ref < std::numeric_limits<std::int32_t>::min() ||
              ref > std::numeric_limits<std::int32_t>::max())
            return "tetrahedron " + std::to_string(out.tets.size() + 1) + ": reference " +
                   std::to_string(ref) + " is not a 32-bit integer";
          out.tets.push_back(
              {std::uint64_t(v[0]), std::uint64_t(v[1]), std::uint64_t(v[2]), std::uint64_t(v[3])});
          out.tet_refs.push_back(std::int32_t(ref));
        } else {
          out.triangles.push_back({std::uint64_t(v[0]), std::uint64_t(v[1]), std::uint64_t(v[2])});
          out.triangle_refs.push_back(ref);
        }
      }
    } else if (keyword == 9 || keyword == 10 || keyword == 49) {
      return std::string("unsupported element section '") +
             (keyword == 9    ? "Prisms"
              : keyword == 10 ? "Hexahedra"
                              : "Pyramids") +
             "' (only tetrahedral meshes can be read)";
    } else {
      // Any other keyword (edges, corners, required entities, normals,
      // quadrilaterals, solutions, ...): skipped through its offset.
      if (next <= std::int64_t(at) || std::uint64_t(next) > data.size())
        return "keyword " + std::to_string(keyword) + " cannot be skipped: next-keyword offset " +
               std::to_string(next) + offset_text();
      at = std::size_t(next);
      continue;
    }
    if (next != 0 && std::uint64_t(next) != at)
      return "keyword " + std::to_string(keyword) + " ends at byte " + std::to_string(at) +
             " but its next-keyword offset is " + std::to_string(next);
  }
  return {};
}

}  // namespace internal
}  // namespace Lattice_cleaving_3

namespace IO {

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
/// Binary medit files (`.meshb`, libMeshb/GMF versions 1 to 4, either byte
/// order, as write_MESHB() writes them) are recognised by their first word
/// and read the same way: `Vertices`, `Tetrahedra` and `Triangles` kept,
/// prisms, hexahedra and pyramids an error, every other keyword skipped
/// through its next-keyword offset; there are no patch comments.
///
/// Returns false on a syntax or range error; `*error` (if given) then holds
/// a message with the line number (binary: the byte offset), and `mesh` is
/// empty.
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
  const bool binary = Lattice_cleaving_3::internal::is_meshb(text);
  Lattice_cleaving_3::internal::Meshb_content meshb;
  std::string binary_problem;
  if (binary) {
    binary_problem = Lattice_cleaving_3::internal::parse_meshb(text, meshb);
    text.clear();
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

  if (binary) {
    if (!binary_problem.empty()) {
      if (error) *error = "medit binary: " + binary_problem;
      mesh.clear();
      return false;
    }
    mesh.points.reserve(meshb.points.size());
    for (const auto& p : meshb.points) mesh.points.emplace_back(p[0], p[1], p[2]);
    have_vertices = meshb.has_vertices;
    raw_tets = std::move(meshb.tets);
    mesh.materials = std::move(meshb.tet_refs);
    raw_triangles = std::move(meshb.triangles);
    triangle_refs = std::move(meshb.triangle_refs);
  }
  while (!binary) {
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

#endif  // CGAL_IO_READ_MEDIT_H
