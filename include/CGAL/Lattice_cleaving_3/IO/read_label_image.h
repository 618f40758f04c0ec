// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Native readers for 3D label images (and scalar fields) in NRRD (.nrrd,
// .nhdr), NIfTI-1 (.nii, .nii.gz), INRIMAGE-4 (.inr, .inr.gz), MetaImage
// (.mha, .mhd + .raw/.zraw) and VTK legacy structured points (.vtk).
// Header-only; needs zlib (-lz) for gzip/zlib-compressed data.
//
// Conventions (see doc/label_images.md):
//  - `labels[i + dims[0] * (j + dims[1] * k)]` is voxel (i,j,k): x fastest,
//    the file's own index order (no reordering, no flips).
//  - voxel (i,j,k) is centred at origin + (i*spacing[0], j*spacing[1], k*spacing[2]).
//  - spacing = length of the NRRD space directions (or "spacings"), NIfTI
//    pixdim[1..3], INR VX/VY/VZ, MetaImage ElementSpacing, VTK SPACING;
//    origin = NRRD "space origin", NIfTI sform translation (or qform
//    offset), INR 0 (or TX/TY/TZ when present), MetaImage Offset, VTK ORIGIN.
//  - rotations, axis flips and shears of the direction matrices are ignored;
//    when a file has any, `warning` says so.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_READ_LABEL_IMAGE_H
#define CGAL_LATTICE_CLEAVING_3_IO_READ_LABEL_IMAGE_H

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <CGAL/Lattice_cleaving_3/IO/Label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/text_utilities.h>

#ifndef LC3_MAX_IMAGE_VOXELS
/// Largest number of voxels a reader accepts (header sanity limit): 2^31.
#define LC3_MAX_IMAGE_VOXELS (std::size_t(1) << 31)
#endif

namespace CGAL {
namespace Lattice_cleaving_3 {

namespace internal {
namespace image_io {

enum class Voxel_kind { U8, I8, U16, I16, U32, I32, U64, I64, F32, F64 };

inline std::size_t voxel_bytes(Voxel_kind t) {
  switch (t) {
    case Voxel_kind::U8:
    case Voxel_kind::I8:
      return 1;
    case Voxel_kind::U16:
    case Voxel_kind::I16:
      return 2;
    case Voxel_kind::U32:
    case Voxel_kind::I32:
    case Voxel_kind::F32:
      return 4;
    default:
      return 8;
  }
}

inline const char* voxel_name(Voxel_kind t) {
  switch (t) {
    case Voxel_kind::U8:
      return "uint8";
    case Voxel_kind::I8:
      return "int8";
    case Voxel_kind::U16:
      return "uint16";
    case Voxel_kind::I16:
      return "int16";
    case Voxel_kind::U32:
      return "uint32";
    case Voxel_kind::I32:
      return "int32";
    case Voxel_kind::U64:
      return "uint64";
    case Voxel_kind::I64:
      return "int64";
    case Voxel_kind::F32:
      return "float";
    default:
      return "double";
  }
}

inline bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char c;
  std::memcpy(&c, &one, 1);
  return c == 1;
}

/// What every format reader produces: geometry + raw voxel bytes in host byte order.
struct Raw_volume {
  std::array<std::size_t, 3> dims{{0, 0, 0}};
  std::array<double, 3> spacing{{1.0, 1.0, 1.0}};
  std::array<double, 3> origin{{0.0, 0.0, 0.0}};
  Voxel_kind type = Voxel_kind::U8;
  std::vector<unsigned char> bytes;
  double slope = 1.0, inter = 0.0;  // value = slope * stored + inter (NIfTI)
  std::string warning;
};

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

inline void add_warning(std::string& w, const std::string& s) {
  if (!w.empty()) w += "; ";
  w += s;
}

using IO::internal::ends_with;
using IO::internal::lower;
using IO::internal::trim;

inline std::vector<unsigned char> read_file(const std::string& path) {
  {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (st.type() == std::filesystem::file_type::not_found)
      fail(path, "no such file (missing or unreadable)");
    if (st.type() == std::filesystem::file_type::directory)
      fail(path, "unreadable: this is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::ifstream probe(path);
    fail(path, probe ? "cannot open the file for reading" : "no such file (missing or unreadable)");
  }
  in.seekg(0, std::ios::end);
  const std::streamoff n = in.tellg();
  if (n < 0) fail(path, "unreadable (cannot determine the file size; is it a directory?)");
  in.seekg(0, std::ios::beg);
  std::vector<unsigned char> buf(static_cast<std::size_t>(n));
  if (n > 0 && !in.read(reinterpret_cast<char*>(buf.data()), n)) fail(path, "unreadable (read error)");
  return buf;
}

inline bool is_gzip(const unsigned char* p, std::size_t n) { return n >= 2 && p[0] == 0x1f && p[1] == 0x8b; }

/// Inflates gzip or zlib data, stopping once `cap` bytes are produced.
/// Throws on corrupt data, and on a stream that ends (or whose input ends)
/// before `cap` bytes when `need_cap` is true.
inline std::vector<unsigned char> inflate_data(const unsigned char* src, std::size_t n, std::size_t cap,
                                               const std::string& path, bool need_cap) {
  std::vector<unsigned char> out;
  if (cap == 0) return out;
  z_stream zs;
  std::memset(&zs, 0, sizeof(zs));
  if (inflateInit2(&zs, 15 + 32) != Z_OK) fail(path, "zlib initialisation failed");
  std::size_t consumed = 0;
  bool ended = false;
  const std::size_t chunk = std::size_t(1) << 20;
  try {
    while (out.size() < cap) {
      if (zs.avail_in == 0 && consumed < n) {
        const std::size_t take = std::min<std::size_t>(n - consumed, std::size_t(1) << 30);
        zs.next_in = const_cast<Bytef*>(src + consumed);
        zs.avail_in = static_cast<uInt>(take);
        consumed += take;
      }
      const std::size_t old = out.size();
      const std::size_t grow = std::min(cap - old, chunk);
      out.resize(old + grow);
      zs.next_out = out.data() + old;
      zs.avail_out = static_cast<uInt>(grow);
      const int r = inflate(&zs, Z_NO_FLUSH);
      out.resize(old + (grow - zs.avail_out));
      if (r == Z_STREAM_END) {
        // Concatenated gzip members: continue with the next one if any.
        const unsigned char* rest = zs.avail_in ? zs.next_in : src + consumed;
        const std::size_t left = zs.avail_in ? std::size_t(zs.avail_in) : n - consumed;
        if (is_gzip(rest, left)) {
          inflateReset(&zs);
          continue;
        }
        ended = true;
        break;
      }
      if (r == Z_NEED_DICT || r == Z_DATA_ERROR || r == Z_MEM_ERROR || r == Z_STREAM_ERROR) {
        std::string msg = zs.msg ? zs.msg : "invalid data";
        fail(path, "corrupt gzip data (zlib: " + msg + ")");
      }
      if (r == Z_BUF_ERROR && zs.avail_in == 0 && consumed >= n) {
        if (need_cap) {
          std::ostringstream s;
          s << "truncated gzip data: the compressed stream ends early (expected " << cap
            << " decompressed bytes, got " << out.size() << ")";
          fail(path, s.str());
        }
        break;
      }
    }
  } catch (...) {
    inflateEnd(&zs);
    throw;
  }
  inflateEnd(&zs);
  if (need_cap && out.size() < cap) {
    std::ostringstream s;
    s << "truncated data: expected " << cap << " bytes, got " << out.size()
      << (ended ? " (gzip stream ended early)" : "");
    fail(path, s.str());
  }
  return out;
}

/// Physical memory of the machine in bytes (sysconf), 0 if unknown.
inline double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

/// dims product with overflow, sanity and physical-memory checks; returns
/// the byte count.
inline std::size_t checked_bytes(const std::string& path, const std::array<std::size_t, 3>& d, Voxel_kind t) {
  for (int a = 0; a < 3; ++a)
    if (d[std::size_t(a)] == 0) fail(path, "zero image dimension (dims must be positive)");
  std::size_t v = 1;
  for (int a = 0; a < 3; ++a) {
    if (d[std::size_t(a)] > std::numeric_limits<std::size_t>::max() / v)
      fail(path, "image dimensions overflow (the voxel count does not fit in size_t)");
    v *= d[std::size_t(a)];
  }
  if (v > LC3_MAX_IMAGE_VOXELS) {
    std::ostringstream s;
    s << "image too large for memory: " << d[0] << "x" << d[1] << "x" << d[2] << " = " << v
      << " voxels exceeds the limit of " << std::size_t(LC3_MAX_IMAGE_VOXELS) << " (LC3_MAX_IMAGE_VOXELS)";
    fail(path, s.str());
  }
  // Refuse before allocating: the decoded voxels plus their 4-byte
  // conversion (labels or floats) must fit in the machine's physical memory.
  const double need = double(v) * double(voxel_bytes(t) + 4);
  const double have = physical_memory_bytes();
  if (have > 0 && need > have) {
    std::ostringstream s;
    s.precision(3);
    s << "image too large for memory: " << d[0] << "x" << d[1] << "x" << d[2] << " voxels of "
      << voxel_name(t) << " need " << need / 1e9 << " GB (decoded data + labels), the machine has "
      << have / 1e9 << " GB of physical memory";
    fail(path, s.str());
  }
  return v * voxel_bytes(t);
}

inline void swap_bytes(std::vector<unsigned char>& b, std::size_t w) {
  if (w <= 1) return;
  for (std::size_t i = 0; i + w <= b.size(); i += w)
    std::reverse(b.begin() + std::ptrdiff_t(i), b.begin() + std::ptrdiff_t(i + w));
}

/// The double nearest to the shortest decimal representation of `v`
/// (which rounds back to `v`); non-finite values unchanged.
inline double float_as_decimal(float v) {
  if (!std::isfinite(v)) return double(v);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  double d = double(v);
  std::from_chars(buf, r.ptr, d);
  return d;
}

inline bool parse_double(const std::string& s, double& out) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  const char* b = t.c_str();
  char* e = nullptr;
  errno = 0;
  out = std::strtod(b, &e);
  return e != b && *e == '\0' && errno != ERANGE;
}

inline bool parse_size(const std::string& s, std::size_t& out) {
  const std::string t = trim(s);
  if (t.empty() || !std::isdigit(static_cast<unsigned char>(t[0]))) return false;
  char* e = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(t.c_str(), &e, 10);
  if (*e != '\0' || errno == ERANGE || v > std::numeric_limits<std::size_t>::max()) return false;
  out = std::size_t(v);
  return true;
}

inline std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> r;
  std::istringstream in(s);
  std::string w;
  while (in >> w) r.push_back(w);
  return r;
}

/// Parses "(a,b,c)" vectors (or "none") of an NRRD field.
inline std::vector<std::vector<double>> parse_vectors(const std::string& path, const std::string& field,
                                                      const std::string& s) {
  std::vector<std::vector<double>> r;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i >= s.size()) break;
    if (s[i] == '(') {
      const std::size_t e = s.find(')', i);
      if (e == std::string::npos) fail(path, "malformed NRRD field '" + field + "': missing ')'");
      std::vector<double> v;
      std::string inner = s.substr(i + 1, e - i - 1);
      std::size_t p = 0;
      while (true) {
        const std::size_t c = inner.find(',', p);
        double x;
        if (!parse_double(inner.substr(p, c == std::string::npos ? std::string::npos : c - p), x))
          fail(path, "malformed NRRD field '" + field + "': bad number in '" + inner + "'");
        v.push_back(x);
        if (c == std::string::npos) break;
        p = c + 1;
      }
      r.push_back(v);
      i = e + 1;
    } else {
      std::size_t e = i;
      while (e < s.size() && !std::isspace(static_cast<unsigned char>(s[e]))) ++e;
      if (lower(s.substr(i, e - i)) != "none")
        fail(path, "malformed NRRD field '" + field + "': expected '(x,y,z)' or 'none'");
      r.emplace_back();
      i = e;
    }
  }
  return r;
}

inline bool nrrd_type(const std::string& t0, Voxel_kind& k) {
  std::string t = lower(trim(t0));
  if (t == "uchar" || t == "unsigned char" || t == "uint8" || t == "uint8_t")
    k = Voxel_kind::U8;
  else if (t == "signed char" || t == "int8" || t == "int8_t")
    k = Voxel_kind::I8;
  else if (t == "short" || t == "short int" || t == "signed short" || t == "signed short int" ||
           t == "int16" || t == "int16_t")
    k = Voxel_kind::I16;
  else if (t == "ushort" || t == "unsigned short" || t == "unsigned short int" || t == "uint16" ||
           t == "uint16_t")
    k = Voxel_kind::U16;
  else if (t == "int" || t == "signed int" || t == "int32" || t == "int32_t")
    k = Voxel_kind::I32;
  else if (t == "uint" || t == "unsigned int" || t == "uint32" || t == "uint32_t")
    k = Voxel_kind::U32;
  else if (t == "longlong" || t == "long long" || t == "long long int" || t == "signed long long" ||
           t == "signed long long int" || t == "int64" || t == "int64_t")
    k = Voxel_kind::I64;
  else if (t == "ulonglong" || t == "unsigned long long" || t == "unsigned long long int" || t == "uint64" ||
           t == "uint64_t")
    k = Voxel_kind::U64;
  else if (t == "float")
    k = Voxel_kind::F32;
  else if (t == "double")
    k = Voxel_kind::F64;
  else
    return false;
  return true;
}

inline std::string directory_of(const std::string& path) {
  const std::size_t s = path.find_last_of('/');
  return s == std::string::npos ? std::string() : path.substr(0, s + 1);
}

/// Parses ASCII-encoded voxel values into host-order bytes of type t.
inline std::vector<unsigned char> parse_ascii(const std::string& path, const unsigned char* p, std::size_t n,
                                              std::size_t count, Voxel_kind t) {
  std::vector<unsigned char> out(count * voxel_bytes(t));
  std::string text(reinterpret_cast<const char*>(p), n);
  const char* c = text.c_str();
  for (std::size_t i = 0; i < count; ++i) {
    while (*c && (std::isspace(static_cast<unsigned char>(*c)) || *c == ',')) ++c;
    if (!*c) {
      std::ostringstream s;
      s << "truncated data: expected " << count << " ASCII values, got " << i;
      fail(path, s.str());
    }
    char* e = nullptr;
    const double v = std::strtod(c, &e);
    if (e == c) fail(path, "malformed ASCII voxel data");
    c = e;
    // Out-of-range float-to-integer conversions are undefined behaviour.
    if (t != Voxel_kind::F32 && t != Voxel_kind::F64) {
      double lo = 0, hi = 0;
      switch (t) {
        case Voxel_kind::U8:
          hi = 255;
          break;
        case Voxel_kind::I8:
          lo = -128;
          hi = 127;
          break;
        case Voxel_kind::U16:
          hi = 65535;
          break;
        case Voxel_kind::I16:
          lo = -32768;
          hi = 32767;
          break;
        case Voxel_kind::U32:
          hi = 4294967295.0;
          break;
        case Voxel_kind::I32:
          lo = -2147483648.0;
          hi = 2147483647.0;
          break;
        case Voxel_kind::U64:
          hi = 18446744073709549568.0;
          break;
        default:
          lo = -9223372036854775808.0;
          hi = 9223372036854774784.0;
          break;
      }
      if (!(v >= lo && v <= hi)) {
        std::ostringstream s;
        s << "ASCII voxel value " << v << " (value " << i << ") out of range for " << voxel_name(t);
        fail(path, s.str());
      }
    } else if (t == Voxel_kind::F32 && std::isfinite(v) &&
               std::abs(v) > double(std::numeric_limits<float>::max())) {
      std::ostringstream s;
      s << "ASCII voxel value " << v << " (value " << i << ") out of range for float";
      fail(path, s.str());
    }
    unsigned char* dst = out.data() + i * voxel_bytes(t);
    switch (t) {
      case Voxel_kind::U8: {
        std::uint8_t x = std::uint8_t(v);
        std::memcpy(dst, &x, 1);
        break;
      }
      case Voxel_kind::I8: {
        std::int8_t x = std::int8_t(v);
        std::memcpy(dst, &x, 1);
        break;
      }
      case Voxel_kind::U16: {
        std::uint16_t x = std::uint16_t(v);
        std::memcpy(dst, &x, 2);
        break;
      }
      case Voxel_kind::I16: {
        std::int16_t x = std::int16_t(v);
        std::memcpy(dst, &x, 2);
        break;
      }
      case Voxel_kind::U32: {
        std::uint32_t x = std::uint32_t(v);
        std::memcpy(dst, &x, 4);
        break;
      }
      case Voxel_kind::I32: {
        std::int32_t x = std::int32_t(v);
        std::memcpy(dst, &x, 4);
        break;
      }
      case Voxel_kind::U64: {
        std::uint64_t x = std::uint64_t(v);
        std::memcpy(dst, &x, 8);
        break;
      }
      case Voxel_kind::I64: {
        std::int64_t x = std::int64_t(v);
        std::memcpy(dst, &x, 8);
        break;
      }
      case Voxel_kind::F32: {
        float x = float(v);
        std::memcpy(dst, &x, 4);
        break;
      }
      case Voxel_kind::F64: {
        std::memcpy(dst, &v, 8);
        break;
      }
    }
  }
  return out;
}

/// Reads the text line starting at byte pos of a file buffer (without the
/// end of line, "\r\n" or "\n") and moves pos past it; false at the end.
inline bool read_header_line(const std::vector<unsigned char>& file, std::size_t& pos, std::string& line) {
  if (pos >= file.size()) return false;
  std::size_t e = pos;
  while (e < file.size() && file[e] != '\n') ++e;
  line.assign(reinterpret_cast<const char*>(file.data()) + pos, e - pos);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  pos = e < file.size() ? e + 1 : e;
  return true;
}

/// The nbytes of voxel data at offset of a single-file image (the whole
/// file gzip-compressed when gz), or a "truncated data" error.
inline std::vector<unsigned char> single_file_payload(const std::vector<unsigned char>& file, bool gz,
                                                      std::size_t offset, std::size_t nbytes,
                                                      const std::string& path) {
  std::vector<unsigned char> inflated;
  if (gz) inflated = inflate_data(file.data(), file.size(), offset + nbytes, path, false);
  const std::vector<unsigned char>& all = gz ? inflated : file;
  if (all.size() < offset + nbytes) {
    std::ostringstream s;
    s << "truncated data: expected " << nbytes << " bytes, got "
      << (all.size() > offset ? all.size() - offset : 0);
    fail(path, s.str());
  }
  return std::vector<unsigned char>(all.begin() + std::ptrdiff_t(offset),
                                    all.begin() + std::ptrdiff_t(offset + nbytes));
}

// ----------------------------------------------------------------- NRRD
inline Raw_volume read_nrrd(const std::string& path, const std::vector<unsigned char>& file) {
  Raw_volume vol;
  std::size_t pos = 0;
  auto next_line = [&](std::string& line) { return read_header_line(file, pos, line); };
  std::string line;
  if (!next_line(line) || line.size() < 7 || line.compare(0, 4, "NRRD") != 0)
    fail(path, "not a NRRD file (missing 'NRRD000X' magic line)");
  bool have_type = false, have_sizes = false, have_dim = false, big_endian = false, have_endian = false;
  int dimension = 0;
  std::vector<std::size_t> sizes;
  std::vector<std::vector<double>> directions;
  std::vector<double> spacings, origin;
  std::string encoding = "raw", data_file;
  long long line_skip = 0, byte_skip = 0;
  bool header_ended = false;
  std::string type_name;
  while (next_line(line)) {
    if (line.empty()) {
      header_ended = true;
      break;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string::npos) continue;  // key/value pairs
    const std::size_t c = line.find(": ");
    if (c == std::string::npos) {
      if (line.find(':') != std::string::npos && trim(line.substr(line.find(':') + 1)).empty()) continue;
      fail(path, "malformed NRRD header line '" + line.substr(0, 80) + "' (expected 'field: value')");
    }
    const std::string key = lower(trim(line.substr(0, c)));
    const std::string value = trim(line.substr(c + 2));
    if (key == "type") {
      type_name = value;
      if (!nrrd_type(value, vol.type)) fail(path, "unsupported NRRD voxel type '" + value + "'");
      have_type = true;
    } else if (key == "dimension") {
      std::size_t d;
      if (!parse_size(value, d) || d > 16) fail(path, "malformed NRRD dimension '" + value + "'");
      dimension = int(d);
      have_dim = true;
    } else if (key == "sizes") {
      sizes.clear();
      for (const std::string& w : split_ws(value)) {
        std::size_t s;
        if (!parse_size(w, s)) fail(path, "malformed NRRD sizes '" + value + "'");
        sizes.push_back(s);
      }
      have_sizes = true;
    } else if (key == "endian") {
      const std::string v = lower(value);
      if (v == "big")
        big_endian = true;
      else if (v != "little")
        fail(path, "malformed NRRD endian '" + value + "'");
      have_endian = true;
    } else if (key == "encoding") {
      encoding = lower(value);
    } else if (key == "space directions") {
      directions = parse_vectors(path, key, value);
    } else if (key == "space origin") {
      auto v = parse_vectors(path, key, value);
      if (v.size() != 1 || v[0].size() != 3) fail(path, "NRRD 'space origin' must be one 3-vector");
      origin = v[0];
    } else if (key == "spacings") {
      spacings.clear();
      for (const std::string& w : split_ws(value)) {
        double x;
        if (lower(w) == "nan")
          x = std::numeric_limits<double>::quiet_NaN();
        else if (!parse_double(w, x))
          fail(path, "malformed NRRD spacings '" + value + "'");
        spacings.push_back(x);
      }
    } else if (key == "data file" || key == "datafile") {
      data_file = value;
    } else if (key == "line skip" || key == "lineskip") {
      std::size_t s;
      if (!parse_size(value, s)) fail(path, "malformed NRRD line skip '" + value + "'");
      line_skip = (long long)s;
    } else if (key == "byte skip" || key == "byteskip") {
      if (trim(value) == "-1")
        byte_skip = -1;
      else {
        std::size_t s;
        if (!parse_size(value, s)) fail(path, "malformed NRRD byte skip '" + value + "'");
        byte_skip = (long long)s;
      }
    }
    // other fields (space, kinds, centers, units, ...) are not needed
  }
  if (!have_type) fail(path, "NRRD header has no 'type' field");
  if (!have_dim) fail(path, "NRRD header has no 'dimension' field");
  if (!have_sizes) fail(path, "NRRD header has no 'sizes' field");
  if (dimension != 3) {
    std::ostringstream s;
    s << "bad dimension count: NRRD dimension is " << dimension << ", a 3D image (dimension 3) is required";
    fail(path, s.str());
  }
  if (sizes.size() != 3) fail(path, "NRRD 'sizes' must list 3 sizes for dimension 3");
  for (int a = 0; a < 3; ++a) vol.dims[std::size_t(a)] = sizes[std::size_t(a)];
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  const std::size_t w = voxel_bytes(vol.type);
  if (w > 1 && !have_endian && encoding != "ascii" && encoding != "text" && encoding != "txt")
    fail(path, "NRRD header has no 'endian' field (required for multi-byte voxel types)");

  // Geometry.
  if (!directions.empty()) {
    if (directions.size() != 3) fail(path, "NRRD 'space directions' must list 3 vectors");
    bool rotated = false;
    for (int a = 0; a < 3; ++a) {
      const auto& d = directions[std::size_t(a)];
      if (d.empty()) fail(path, "NRRD 'space directions' is 'none' for a spatial axis");
      double n2 = 0;
      for (std::size_t b = 0; b < d.size(); ++b) {
        n2 += d[b] * d[b];
        if (int(b) != a && d[b] != 0.0) rotated = true;
        if (int(b) == a && d[b] < 0.0) rotated = true;
      }
      vol.spacing[std::size_t(a)] = std::sqrt(n2);
    }
    if (rotated)
      add_warning(vol.warning,
                  "NRRD space directions are not a positive diagonal: rotation/flips ignored, voxel index "
                  "order kept, spacing = direction lengths");
  } else if (!spacings.empty()) {
    if (spacings.size() != 3) fail(path, "NRRD 'spacings' must list 3 values");
    for (int a = 0; a < 3; ++a) {
      const double s = spacings[std::size_t(a)];
      vol.spacing[std::size_t(a)] = std::isfinite(s) ? std::abs(s) : 1.0;
      if (!std::isfinite(s)) add_warning(vol.warning, "NRRD spacing is nan: 1 assumed");
    }
    if (spacings[0] < 0 || spacings[1] < 0 || spacings[2] < 0)
      add_warning(vol.warning, "negative NRRD spacings: absolute value used (axis flip ignored)");
  }
  for (int a = 0; a < 3; ++a)
    if (!(vol.spacing[std::size_t(a)] > 0.0) || !std::isfinite(vol.spacing[std::size_t(a)]))
      fail(path, "NRRD voxel spacing is zero or not finite");
  if (!origin.empty())
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = origin[std::size_t(a)];

  // Data.
  std::vector<unsigned char> detached;
  const std::vector<unsigned char>* src = &file;
  std::size_t off = pos;
  std::string data_name = path;
  if (!data_file.empty()) {
    if (data_file.find('%') != std::string::npos || data_file.compare(0, 4, "LIST") == 0)
      fail(path, "NRRD multi-file data ('data file' with a format or LIST) is not supported");
    data_name = (data_file[0] == '/') ? data_file : directory_of(path) + data_file;
    detached = read_file(data_name);
    src = &detached;
    off = 0;
  } else if (!header_ended) {
    fail(path, "NRRD header has no data (no blank line after the header and no 'data file' field)");
  }
  for (long long l = 0; l < line_skip; ++l) {
    while (off < src->size() && (*src)[off] != '\n') ++off;
    if (off < src->size()) ++off;
  }
  const unsigned char* p = src->data() + std::min(off, src->size());
  std::size_t avail = src->size() - std::min(off, src->size());
  if (encoding == "raw") {
    if (byte_skip == -1) {
      if (avail < nbytes) {
        std::ostringstream s;
        s << "truncated data: expected " << nbytes << " bytes, got " << avail;
        fail(data_name, s.str());
      }
      p += avail - nbytes;
      avail = nbytes;
    } else {
      const std::size_t bs = std::min<std::size_t>(std::size_t(byte_skip), avail);
      p += bs;
      avail -= bs;
    }
    if (avail < nbytes) {
      std::ostringstream s;
      s << "truncated data: expected " << nbytes << " bytes, got " << avail;
      fail(data_name, s.str());
    }
    vol.bytes.assign(p, p + nbytes);
  } else if (encoding == "gzip" || encoding == "gz") {
    if (byte_skip < 0) fail(path, "NRRD byte skip -1 is only allowed with raw encoding");
    const std::size_t skip = std::size_t(byte_skip);
    vol.bytes = inflate_data(p, avail, nbytes + skip, data_name, true);
    vol.bytes.erase(vol.bytes.begin(), vol.bytes.begin() + std::ptrdiff_t(skip));
  } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
    vol.bytes = parse_ascii(data_name, p, avail, nbytes / w, vol.type);
    return vol;  // already host order
  } else {
    fail(path, "unsupported NRRD encoding '" + encoding + "' (supported: raw, gzip, ascii)");
  }
  if (w > 1 && big_endian == host_is_little_endian()) swap_bytes(vol.bytes, w);
  return vol;
}

// ----------------------------------------------------------------- NIfTI-1
inline Raw_volume read_nifti(const std::string& path, const std::vector<unsigned char>& file) {
  const bool gz = is_gzip(file.data(), file.size());
  std::vector<unsigned char> hdr_buf;
  if (gz) hdr_buf = inflate_data(file.data(), file.size(), 348, path, false);
  const std::vector<unsigned char>& h = gz ? hdr_buf : file;
  if (h.size() < 348) {
    std::ostringstream s;
    s << "truncated NIfTI header: expected 348 bytes, got " << h.size();
    fail(path, s.str());
  }
  std::int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, h.data(), 4);
  bool swap = false;
  if (sizeof_hdr != 348) {
    std::int32_t sw =
        std::int32_t((std::uint32_t(sizeof_hdr) >> 24) | ((std::uint32_t(sizeof_hdr) >> 8) & 0xff00u) |
                     ((std::uint32_t(sizeof_hdr) << 8) & 0xff0000u) | (std::uint32_t(sizeof_hdr) << 24));
    if (sw != 348) fail(path, "not a NIfTI-1 file (sizeof_hdr is not 348)");
    swap = true;
  }
  auto rd = [&](std::size_t off, std::size_t n, void* out) {
    unsigned char b[8];
    std::memcpy(b, h.data() + off, n);
    if (swap) std::reverse(b, b + n);
    std::memcpy(out, b, n);
  };
  auto i16 = [&](std::size_t off) {
    std::int16_t v;
    rd(off, 2, &v);
    return v;
  };
  auto f32 = [&](std::size_t off) {
    float v;
    rd(off, 4, &v);
    return double(v);
  };
  // Geometry fields are float32 in NIfTI-1: read them as the shortest
  // decimal that rounds to the stored float (0.2f -> 0.2, not
  // 0.20000000298), i.e. the value the writer most likely meant, so that a
  // NIfTI file and a NRRD copy (decimal text) give the same geometry.
  auto f32_decimal = [&](std::size_t off) {
    float v;
    rd(off, 4, &v);
    return float_as_decimal(v);
  };
  const std::string magic(reinterpret_cast<const char*>(h.data()) + 344, 3);
  if (magic == "ni1")
    fail(path, "NIfTI-1 header/image pairs (.hdr/.img) are not supported; use a single .nii file");
  if (magic != "n+1") fail(path, "not a single-file NIfTI-1 image (magic is not 'n+1')");
  Raw_volume vol;
  const int ndim = i16(40);
  if (ndim < 1 || ndim > 7) fail(path, "bad dimension count: NIfTI dim[0] is " + std::to_string(ndim));
  std::int16_t dim[8];
  for (int a = 0; a < 8; ++a) dim[a] = i16(40 + 2 * std::size_t(a));
  if (ndim < 3)
    fail(path, "bad dimension count: NIfTI image has " + std::to_string(ndim) + " dimensions, 3 required");
  for (int a = 4; a <= ndim; ++a)
    if (dim[a] != 1)
      fail(path, "bad dimension count: NIfTI image has " + std::to_string(ndim) + " dimensions with dim[" +
                     std::to_string(a) + "] = " + std::to_string(dim[a]) +
                     " (time series / vector images are not label images)");
  for (int a = 0; a < 3; ++a) {
    if (dim[a + 1] <= 0)
      fail(path, "zero image dimension (NIfTI dim[" + std::to_string(a + 1) +
                     "] = " + std::to_string(dim[a + 1]) + ")");
    vol.dims[std::size_t(a)] = std::size_t(dim[a + 1]);
  }
  const int datatype = i16(70);
  switch (datatype) {
    case 2:
      vol.type = Voxel_kind::U8;
      break;
    case 4:
      vol.type = Voxel_kind::I16;
      break;
    case 8:
      vol.type = Voxel_kind::I32;
      break;
    case 16:
      vol.type = Voxel_kind::F32;
      break;
    case 64:
      vol.type = Voxel_kind::F64;
      break;
    case 256:
      vol.type = Voxel_kind::I8;
      break;
    case 512:
      vol.type = Voxel_kind::U16;
      break;
    case 768:
      vol.type = Voxel_kind::U32;
      break;
    case 1024:
      vol.type = Voxel_kind::I64;
      break;
    case 1280:
      vol.type = Voxel_kind::U64;
      break;
    default:
      fail(path,
           "unsupported NIfTI datatype " + std::to_string(datatype) +
               " (supported: uint8, int8, int16, uint16, int32, uint32, int64, uint64, float32, float64)");
  }
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  for (int a = 0; a < 3; ++a) {
    const double s = f32_decimal(80 + 4 * std::size_t(a));
    if (std::isfinite(s) && s != 0.0) {
      vol.spacing[std::size_t(a)] = std::abs(s);
      if (s < 0) add_warning(vol.warning, "negative NIfTI pixdim: absolute value used");
    } else {
      vol.spacing[std::size_t(a)] = 1.0;
      add_warning(vol.warning, "NIfTI pixdim is zero or not finite: spacing 1 assumed");
    }
  }
  const double vox_offset_f = f32(108);
  if (!(vox_offset_f >= 0.0) || vox_offset_f > 1e12) fail(path, "malformed NIfTI vox_offset");
  const std::size_t vox_offset = std::max<std::size_t>(352, std::size_t(vox_offset_f));
  const double slope = f32(112), inter = f32(116);
  if (std::isfinite(slope) && slope != 0.0 && std::isfinite(inter) && (slope != 1.0 || inter != 0.0)) {
    vol.slope = slope;
    vol.inter = inter;
  }
  const int qform_code = i16(252), sform_code = i16(254);
  if (sform_code > 0) {
    double m[3][4];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) m[r][c] = f32_decimal(280 + 16 * std::size_t(r) + 4 * std::size_t(c));
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = m[a][3];
    bool rot = false;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if ((r != c && m[r][c] != 0.0) || (r == c && m[r][c] <= 0.0)) rot = true;
    if (rot)
      add_warning(
          vol.warning,
          "NIfTI sform has a rotation or axis flip: ignored (voxel index order kept, spacing = pixdim, "
          "origin = sform translation)");
  } else if (qform_code > 0) {
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = f32_decimal(268 + 4 * std::size_t(a));
    const double b = f32(256), c = f32(260), d = f32(264), qfac = f32(76);
    if (b != 0.0 || c != 0.0 || d != 0.0 || qfac < 0.0)
      add_warning(
          vol.warning,
          "NIfTI qform has a rotation or axis flip: ignored (voxel index order kept, spacing = pixdim, "
          "origin = qform offset)");
  }
  if (vox_offset > std::numeric_limits<std::size_t>::max() - nbytes) fail(path, "malformed NIfTI vox_offset");
  vol.bytes = single_file_payload(file, gz, vox_offset, nbytes, path);
  if (swap) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

// ----------------------------------------------------------------- INRIMAGE-4
inline Raw_volume read_inr(const std::string& path, const std::vector<unsigned char>& file) {
  const bool gz = is_gzip(file.data(), file.size());
  std::vector<unsigned char> head_buf;
  if (gz) head_buf = inflate_data(file.data(), file.size(), 1 << 16, path, false);
  const std::vector<unsigned char>& hb = gz ? head_buf : file;
  const std::string text(reinterpret_cast<const char*>(hb.data()), std::min<std::size_t>(hb.size(), 1 << 16));
  if (text.compare(0, 12, "#INRIMAGE-4#") != 0)
    fail(path, "not an INRIMAGE-4 file (missing '#INRIMAGE-4#{' magic)");
  const std::size_t end = text.find("##}");
  if (end == std::string::npos) fail(path, "malformed INR header (no '##}' terminator)");
  const std::size_t header_size = ((end + 4 + 255) / 256) * 256;
  Raw_volume vol;
  std::size_t xd = 0, yd = 0, zd = 0, vd = 1, bits = 0;
  std::string type, cpu = "decm";
  bool hx = false, hy = false, hz = false;
  std::istringstream in(text.substr(0, end));
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(line.substr(0, eq)), val = trim(line.substr(eq + 1));
    auto need_size = [&](std::size_t& out) {
      if (!parse_size(val, out)) fail(path, "malformed INR header field " + key + "='" + val + "'");
    };
    auto need_double = [&](int a) {
      double x;
      if (!parse_double(val, x)) fail(path, "malformed INR header field " + key + "='" + val + "'");
      if (key[0] == 'V')
        vol.spacing[std::size_t(a)] = x;
      else
        vol.origin[std::size_t(a)] = x;
    };
    if (key == "XDIM") {
      need_size(xd);
      hx = true;
    } else if (key == "YDIM") {
      need_size(yd);
      hy = true;
    } else if (key == "ZDIM") {
      need_size(zd);
      hz = true;
    } else if (key == "VDIM")
      need_size(vd);
    else if (key == "TYPE")
      type = val;
    else if (key == "PIXSIZE") {
      const std::size_t sp = val.find(' ');
      if (!parse_size(val.substr(0, sp), bits))
        fail(path, "malformed INR header field PIXSIZE='" + val + "'");
    } else if (key == "VX")
      need_double(0);
    else if (key == "VY")
      need_double(1);
    else if (key == "VZ")
      need_double(2);
    else if (key == "TX")
      need_double(0);
    else if (key == "TY")
      need_double(1);
    else if (key == "TZ")
      need_double(2);
    else if (key == "CPU")
      cpu = lower(val);
  }
  if (!hx || !hy || !hz) fail(path, "malformed INR header: XDIM, YDIM and ZDIM are required");
  if (vd != 1)
    fail(path, "bad dimension count: INR VDIM is " + std::to_string(vd) + " (vector images unsupported)");
  if (type == "unsigned fixed") {
    if (bits == 8)
      vol.type = Voxel_kind::U8;
    else if (bits == 16)
      vol.type = Voxel_kind::U16;
    else if (bits == 32)
      vol.type = Voxel_kind::U32;
    else
      fail(path, "unsupported INR voxel type: unsigned fixed " + std::to_string(bits) + " bits");
  } else if (type == "signed fixed") {
    if (bits == 8)
      vol.type = Voxel_kind::I8;
    else if (bits == 16)
      vol.type = Voxel_kind::I16;
    else if (bits == 32)
      vol.type = Voxel_kind::I32;
    else
      fail(path, "unsupported INR voxel type: signed fixed " + std::to_string(bits) + " bits");
  } else if (type == "float") {
    if (bits == 32)
      vol.type = Voxel_kind::F32;
    else if (bits == 64)
      vol.type = Voxel_kind::F64;
    else
      fail(path, "unsupported INR voxel type: float " + std::to_string(bits) + " bits");
  } else {
    fail(path, "unsupported INR voxel type '" + type + "'");
  }
  vol.dims = {{xd, yd, zd}};
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  for (int a = 0; a < 3; ++a)
    if (!(vol.spacing[std::size_t(a)] > 0.0) || !std::isfinite(vol.spacing[std::size_t(a)]))
      fail(path, "INR voxel size (VX/VY/VZ) is zero, negative or not finite");
  bool big;
  if (cpu == "decm" || cpu == "alpha" || cpu == "pc")
    big = false;
  else if (cpu == "sun" || cpu == "sgi")
    big = true;
  else
    fail(path, "unknown INR CPU '" + cpu + "' (byte order)");
  vol.bytes = single_file_payload(file, gz, header_size, nbytes, path);
  if (big == host_is_little_endian()) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

// ----------------------------------------------------------------- MetaImage
inline bool metaimage_type(const std::string& t, Voxel_kind& k) {
  if (t == "MET_UCHAR")
    k = Voxel_kind::U8;
  else if (t == "MET_CHAR")
    k = Voxel_kind::I8;
  else if (t == "MET_USHORT")
    k = Voxel_kind::U16;
  else if (t == "MET_SHORT")
    k = Voxel_kind::I16;
  else if (t == "MET_UINT")
    k = Voxel_kind::U32;
  else if (t == "MET_INT")
    k = Voxel_kind::I32;
  else if (t == "MET_ULONG_LONG")
    k = Voxel_kind::U64;
  else if (t == "MET_LONG_LONG")
    k = Voxel_kind::I64;
  else if (t == "MET_FLOAT")
    k = Voxel_kind::F32;
  else if (t == "MET_DOUBLE")
    k = Voxel_kind::F64;
  else
    return false;
  return true;
}

inline bool metaimage_bool(const std::string& path, const std::string& key, const std::string& v) {
  const std::string l = lower(v);
  if (l == "true" || l == "1" || l == "yes") return true;
  if (l == "false" || l == "0" || l == "no") return false;
  fail(path, "malformed MetaImage field " + key + " = '" + v.substr(0, 40) + "' (expected True or False)");
}

/// MetaImage (ITK/VTK .mha with the data appended after the header, or .mhd
/// pointing to a .raw/.zraw file): `Key = Value` lines up to ElementDataFile.
inline Raw_volume read_metaimage(const std::string& path, const std::vector<unsigned char>& file) {
  Raw_volume vol;
  std::size_t pos = 0;
  bool have_ndims = false, have_dims = false, have_type = false, binary = true, msb = false,
       compressed = false;
  bool have_spacing = false;
  long long header_size = 0;
  std::size_t ndims = 0, channels = 1;
  std::string data_file;
  std::vector<double> spacing, element_size, offset;
  int lines = 0;
  while (pos < file.size()) {
    std::size_t e = pos;
    while (e < file.size() && file[e] != '\n') ++e;
    std::string line(reinterpret_cast<const char*>(file.data()) + pos, e - pos);
    pos = e < file.size() ? e + 1 : e;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    ++lines;
    if (trim(line).empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) {
      if (lines == 1) fail(path, "not a MetaImage file (the first line is not 'Key = Value')");
      fail(path, "malformed MetaImage header line '" + line.substr(0, 80) + "' (expected 'Key = Value')");
    }
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    const std::string k = lower(key);
    auto numbers = [&](std::vector<double>& out) {
      out.clear();
      for (const std::string& w : split_ws(value)) {
        double x;
        if (!parse_double(w, x) || !std::isfinite(x))
          fail(path, "malformed MetaImage field " + key + " = '" + value.substr(0, 60) + "'");
        out.push_back(x);
      }
    };
    if (k == "objecttype") {
      if (lower(value) != "image")
        fail(path, "MetaImage ObjectType is '" + value.substr(0, 40) + "', not Image");
    } else if (k == "ndims") {
      if (!parse_size(value, ndims))
        fail(path, "malformed MetaImage field NDims = '" + value.substr(0, 40) + "'");
      have_ndims = true;
    } else if (k == "dimsize") {
      std::vector<std::size_t> d;
      for (const std::string& w : split_ws(value)) {
        std::size_t x;
        if (!parse_size(w, x))
          fail(path, "malformed MetaImage field DimSize = '" + value.substr(0, 60) + "'");
        d.push_back(x);
      }
      if (d.size() != 3)
        fail(path, "bad dimension count: MetaImage DimSize lists " + std::to_string(d.size()) +
                       " sizes, a 3D image needs 3");
      for (int a = 0; a < 3; ++a) vol.dims[std::size_t(a)] = d[std::size_t(a)];
      have_dims = true;
    } else if (k == "elementtype") {
      if (!metaimage_type(value, vol.type))
        fail(path, "unsupported MetaImage ElementType '" + value.substr(0, 40) +
                       "' (supported: MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, "
                       "MET_LONG_LONG, MET_ULONG_LONG, MET_FLOAT, MET_DOUBLE)");
      have_type = true;
    } else if (k == "elementnumberofchannels") {
      if (!parse_size(value, channels)) fail(path, "malformed MetaImage ElementNumberOfChannels");
    } else if (k == "elementspacing") {
      numbers(spacing);
      have_spacing = true;
    } else if (k == "elementsize") {
      numbers(element_size);
    } else if (k == "offset" || k == "position" || k == "origin") {
      numbers(offset);
    } else if (k == "transformmatrix" || k == "rotation" || k == "orientation") {
      std::vector<double> m;
      numbers(m);
      if (m.size() == 9) {
        bool identity = true;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            if (m[std::size_t(3 * r + c)] != (r == c ? 1.0 : 0.0)) identity = false;
        if (!identity)
          add_warning(vol.warning,
                      "MetaImage TransformMatrix is not the identity: rotation/flips ignored, "
                      "voxel index order kept");
      }
    } else if (k == "binarydata") {
      binary = metaimage_bool(path, key, value);
    } else if (k == "binarydatabyteordermsb" || k == "elementbyteordermsb") {
      msb = metaimage_bool(path, key, value);
    } else if (k == "compresseddata") {
      compressed = metaimage_bool(path, key, value);
    } else if (k == "headersize") {
      if (value == "-1")
        header_size = -1;
      else {
        std::size_t h;
        if (!parse_size(value, h))
          fail(path, "malformed MetaImage HeaderSize = '" + value.substr(0, 40) + "'");
        header_size = (long long)std::min<std::size_t>(h, std::size_t(1) << 40);
      }
    } else if (k == "elementdatafile") {
      data_file = value;
      break;  // the data (LOCAL) starts on the next line
    }
    // Other fields (Comment, AnatomicalOrientation, CenterOfRotation, ...) are not needed.
  }
  if (data_file.empty())
    fail(path, "MetaImage header has no ElementDataFile field (it must be the last field)");
  if (!have_ndims) fail(path, "MetaImage header has no NDims field");
  if (ndims != 3)
    fail(path, "bad dimension count: MetaImage NDims is " + std::to_string(ndims) + ", 3 required");
  if (!have_dims) fail(path, "MetaImage header has no DimSize field");
  if (!have_type) fail(path, "MetaImage header has no ElementType field");
  if (channels != 1)
    fail(path,
         "MetaImage ElementNumberOfChannels is " + std::to_string(channels) + " (vector images unsupported)");
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  const std::vector<double>& sp = have_spacing ? spacing : element_size;
  if (!sp.empty()) {
    if (sp.size() != 3) fail(path, "MetaImage ElementSpacing must list 3 values");
    for (int a = 0; a < 3; ++a) {
      const double x = sp[std::size_t(a)];
      if (!(x != 0.0)) fail(path, "MetaImage voxel spacing is zero");
      vol.spacing[std::size_t(a)] = std::abs(x);
      if (x < 0) add_warning(vol.warning, "negative MetaImage ElementSpacing: absolute value used");
    }
  }
  if (!offset.empty()) {
    if (offset.size() != 3) fail(path, "MetaImage Offset must list 3 values");
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = offset[std::size_t(a)];
  }

  std::vector<unsigned char> detached;
  const unsigned char* p = file.data() + pos;
  std::size_t avail = file.size() - pos;
  std::string data_name = path;
  if (lower(data_file) != "local") {
    if (data_file.find('%') != std::string::npos || lower(data_file).compare(0, 4, "list") == 0 ||
        split_ws(data_file).size() > 1)
      fail(path, "MetaImage multi-file data (ElementDataFile LIST or a file pattern) is not supported");
    data_name = (data_file[0] == '/') ? data_file : directory_of(path) + data_file;
    detached = read_file(data_name);
    p = detached.data();
    avail = detached.size();
    if (header_size == -1) {
      if (compressed) fail(path, "MetaImage HeaderSize = -1 is not allowed with CompressedData");
      if (avail < nbytes) {
        std::ostringstream s;
        s << "truncated data: expected " << nbytes << " bytes, got " << avail;
        fail(data_name, s.str());
      }
      p += avail - nbytes;
      avail = nbytes;
    } else {
      const std::size_t skip = std::min<std::size_t>(std::size_t(header_size), avail);
      p += skip;
      avail -= skip;
    }
  }
  if (!binary) {
    if (compressed) fail(path, "MetaImage CompressedData with BinaryData = False is not supported");
    vol.bytes = parse_ascii(data_name, p, avail, nbytes / voxel_bytes(vol.type), vol.type);
    return vol;
  }
  if (compressed) {
    vol.bytes = inflate_data(p, avail, nbytes, data_name, true);
  } else {
    if (avail < nbytes) {
      std::ostringstream s;
      s << "truncated data: expected " << nbytes << " bytes, got " << avail;
      fail(data_name, s.str());
    }
    vol.bytes.assign(p, p + nbytes);
  }
  if (msb == host_is_little_endian()) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

// ----------------------------------------------------------------- VTK legacy
inline bool vtk_type(const std::string& t0, Voxel_kind& k) {
  const std::string t = lower(t0);
  if (t == "unsigned_char" || t == "vtktypeuint8")
    k = Voxel_kind::U8;
  else if (t == "char" || t == "signed_char" || t == "vtktypeint8")
    k = Voxel_kind::I8;
  else if (t == "unsigned_short" || t == "vtktypeuint16")
    k = Voxel_kind::U16;
  else if (t == "short" || t == "vtktypeint16")
    k = Voxel_kind::I16;
  else if (t == "unsigned_int" || t == "vtktypeuint32")
    k = Voxel_kind::U32;
  else if (t == "int" || t == "vtktypeint32")
    k = Voxel_kind::I32;
  else if (t == "vtktypeuint64")
    k = Voxel_kind::U64;
  else if (t == "vtktypeint64" || t == "vtkidtype")
    k = Voxel_kind::I64;
  else if (t == "float" || t == "vtktypefloat32")
    k = Voxel_kind::F32;
  else if (t == "double" || t == "vtktypefloat64")
    k = Voxel_kind::F64;
  else
    return false;
  return true;
}

/// VTK legacy file (.vtk) with DATASET STRUCTURED_POINTS and one scalar
/// array of POINT_DATA, ASCII or BINARY (big-endian, as VTK writes it).
inline Raw_volume read_vtk_legacy(const std::string& path, const std::vector<unsigned char>& file) {
  Raw_volume vol;
  std::size_t pos = 0;
  auto next_line = [&](std::string& line) { return read_header_line(file, pos, line); };
  std::string line;
  if (!next_line(line) || lower(line).compare(0, 14, "# vtk datafile") != 0)
    fail(path, "not a VTK legacy file (missing '# vtk DataFile Version' line)");
  if (!next_line(line)) fail(path, "truncated VTK header (no title line)");
  if (!next_line(line)) fail(path, "truncated VTK header (no ASCII/BINARY line)");
  const std::string mode = lower(trim(line));
  if (mode != "ascii" && mode != "binary")
    fail(path, "malformed VTK header: third line is '" + line.substr(0, 40) + "', expected ASCII or BINARY");
  const bool binary = mode == "binary";
  bool have_dataset = false, have_dims = false, have_scalars = false;
  std::size_t point_data = 0;
  bool have_point_data = false;
  std::vector<std::size_t> dims;
  while (next_line(line)) {
    const std::vector<std::string> w = split_ws(line);
    if (w.empty()) continue;
    const std::string key = lower(w[0]);
    auto three_numbers = [&](std::array<double, 3>& out) {
      double x[3];
      if (w.size() != 4 || !parse_double(w[1], x[0]) || !parse_double(w[2], x[1]) ||
          !parse_double(w[3], x[2]) || !std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        fail(path, "malformed VTK " + w[0] + " line '" + line.substr(0, 60) + "' (expected 3 numbers)");
      for (int a = 0; a < 3; ++a) out[std::size_t(a)] = x[a];
    };
    if (key == "dataset") {
      if (w.size() < 2 || lower(w[1]) != "structured_points")
        fail(path, "unsupported VTK dataset '" + (w.size() > 1 ? w[1] : std::string()) +
                       "' (only STRUCTURED_POINTS images are read)");
      have_dataset = true;
    } else if (key == "dimensions") {
      dims.clear();
      for (std::size_t i = 1; i < w.size(); ++i) {
        std::size_t x;
        if (!parse_size(w[i], x)) fail(path, "malformed VTK DIMENSIONS line '" + line.substr(0, 60) + "'");
        dims.push_back(x);
      }
      if (dims.size() != 3) fail(path, "malformed VTK DIMENSIONS line (expected 3 sizes)");
      have_dims = true;
    } else if (key == "spacing" || key == "aspect_ratio") {
      three_numbers(vol.spacing);
    } else if (key == "origin") {
      three_numbers(vol.origin);
    } else if (key == "point_data") {
      if (w.size() != 2 || !parse_size(w[1], point_data))
        fail(path, "malformed VTK POINT_DATA line '" + line.substr(0, 60) + "'");
      have_point_data = true;
    } else if (key == "cell_data") {
      if (!have_point_data)
        fail(path, "VTK CELL_DATA is not supported (the image values must be POINT_DATA, one per voxel)");
      break;  // cell data after the point data: not needed
    } else if (key == "scalars") {
      if (!have_point_data) fail(path, "VTK SCALARS before POINT_DATA");
      if (w.size() < 3) fail(path, "malformed VTK SCALARS line '" + line.substr(0, 60) + "'");
      if (!vtk_type(w[2], vol.type))
        fail(path, "unsupported VTK scalar type '" + w[2].substr(0, 40) +
                       "' (supported: unsigned_char, char, unsigned_short, short, unsigned_int, int, float, "
                       "double, vtktype(u)int8/16/32/64)");
      std::size_t comps = 1;
      if (w.size() >= 4 && (!parse_size(w[3], comps) || comps != 1))
        fail(path, "VTK SCALARS with " + w[3].substr(0, 20) + " components (only 1 is supported)");
      have_scalars = true;
      // Optional LOOKUP_TABLE line, then the data.
      const std::size_t save = pos;
      std::string next;
      if (next_line(next)) {
        const std::vector<std::string> nw = split_ws(next);
        if (nw.empty() || lower(nw[0]) != "lookup_table") pos = save;
      }
      break;
    } else if (key == "color_scalars" || key == "vectors" || key == "normals" || key == "tensors" ||
               key == "field" || key == "texture_coordinates") {
      fail(path, "unsupported VTK attribute '" + w[0] + "' (the image must be one SCALARS array)");
    } else {
      fail(path, "unknown VTK keyword '" + w[0].substr(0, 40) + "'");
    }
  }
  if (!have_dataset) fail(path, "VTK file has no DATASET STRUCTURED_POINTS line");
  if (!have_dims) fail(path, "VTK file has no DIMENSIONS line");
  if (!have_scalars) fail(path, "VTK file has no SCALARS point data");
  for (int a = 0; a < 3; ++a) vol.dims[std::size_t(a)] = dims[std::size_t(a)];
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  const std::size_t n = nbytes / voxel_bytes(vol.type);
  if (point_data != n) {
    std::ostringstream s;
    s << "VTK POINT_DATA is " << point_data << " but DIMENSIONS " << dims[0] << " " << dims[1] << " "
      << dims[2] << " need " << n << " values";
    fail(path, s.str());
  }
  for (int a = 0; a < 3; ++a) {
    const double x = vol.spacing[std::size_t(a)];
    if (!(x != 0.0)) fail(path, "VTK voxel spacing is zero");
    if (x < 0) add_warning(vol.warning, "negative VTK SPACING: absolute value used");
    vol.spacing[std::size_t(a)] = std::abs(x);
  }
  const unsigned char* p = file.data() + pos;
  const std::size_t avail = file.size() - pos;
  if (!binary) {
    vol.bytes = parse_ascii(path, p, avail, n, vol.type);
    return vol;
  }
  if (avail < nbytes) {
    std::ostringstream s;
    s << "truncated data: expected " << nbytes << " bytes, got " << avail;
    fail(path, s.str());
  }
  vol.bytes.assign(p, p + nbytes);
  if (host_is_little_endian()) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

// ----------------------------------------------------------------- dispatch
inline Raw_volume read_raw_volume(const std::string& path) {
  const std::vector<unsigned char> file = read_file(path);
  const std::string name = lower(path);
  if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return read_nrrd(path, file);
  if (ends_with(name, ".nii") || ends_with(name, ".nii.gz")) return read_nifti(path, file);
  if (ends_with(name, ".inr") || ends_with(name, ".inr.gz")) return read_inr(path, file);
  if (ends_with(name, ".mha") || ends_with(name, ".mhd")) return read_metaimage(path, file);
  if (ends_with(name, ".vtk")) return read_vtk_legacy(path, file);
  // Unknown extension: sniff the content.
  if (file.size() >= 4 && std::memcmp(file.data(), "NRRD", 4) == 0) return read_nrrd(path, file);
  if (file.size() >= 14 &&
      lower(std::string(reinterpret_cast<const char*>(file.data()), 14)) == "# vtk datafile")
    return read_vtk_legacy(path, file);
  {
    const std::string start(reinterpret_cast<const char*>(file.data()),
                            std::min<std::size_t>(file.size(), 64));
    const std::string first = lower(trim(start.substr(0, start.find('='))));
    if (start.find('=') != std::string::npos &&
        (first == "objecttype" || first == "ndims" || first == "comment" || first == "objectsubtype"))
      return read_metaimage(path, file);
  }
  std::vector<unsigned char> head;
  const std::vector<unsigned char>* h = &file;
  if (is_gzip(file.data(), file.size())) {
    try {
      head = inflate_data(file.data(), file.size(), 352, path, false);
    } catch (const std::runtime_error&) {
      head.clear();
    }
    h = &head;
  }
  if (h->size() >= 12 && std::memcmp(h->data(), "#INRIMAGE-4#", 12) == 0) return read_inr(path, file);
  if (h->size() >= 348 && std::memcmp(h->data() + 344, "n+1", 3) == 0) return read_nifti(path, file);
  fail(path,
       "unknown image format (supported: NRRD .nrrd/.nhdr, NIfTI-1 .nii/.nii.gz, INRIMAGE-4 .inr/.inr.gz, "
       "MetaImage .mha/.mhd, VTK legacy structured points .vtk; "
       "other formats can be read with CGAL::Image_3 and converted with label_image_from_Image_3)");
}

template <class T>
inline T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

inline double value_at(const Raw_volume& v, std::size_t i) {
  const unsigned char* p = v.bytes.data() + i * voxel_bytes(v.type);
  switch (v.type) {
    case Voxel_kind::U8:
      return double(*p);
    case Voxel_kind::I8:
      return double(load<std::int8_t>(p));
    case Voxel_kind::U16:
      return double(load<std::uint16_t>(p));
    case Voxel_kind::I16:
      return double(load<std::int16_t>(p));
    case Voxel_kind::U32:
      return double(load<std::uint32_t>(p));
    case Voxel_kind::I32:
      return double(load<std::int32_t>(p));
    case Voxel_kind::U64:
      return double(load<std::uint64_t>(p));
    case Voxel_kind::I64:
      return double(load<std::int64_t>(p));
    case Voxel_kind::F32:
      return double(load<float>(p));
    default:
      return load<double>(p);
  }
}

}  // namespace image_io
}  // namespace internal

/// Reads a 3D label image. Formats: NRRD (.nrrd attached / .nhdr detached
/// header; raw, gzip or ascii encoding; little or big endian), NIfTI-1
/// (.nii, .nii.gz), INRIMAGE-4 (.inr, .inr.gz), MetaImage (.mha, .mhd;
/// raw or zlib, either byte order, binary or ASCII), VTK legacy
/// STRUCTURED_POINTS (.vtk; ASCII or big-endian BINARY). Voxel types: 8/16/32-bit
/// signed or unsigned integers (64-bit if the values fit in int32), and
/// float/double only when every value is an integer. Throws
/// std::runtime_error naming the file and the problem.
inline Label_image read_label_image(const std::string& path) {
  using namespace internal::image_io;
  Raw_volume v = read_raw_volume(path);
  Label_image img;
  img.dims = v.dims;
  img.spacing = v.spacing;
  img.origin = v.origin;
  img.voxel_type = voxel_name(v.type);
  img.warning = v.warning;
  const std::size_t n = v.dims[0] * v.dims[1] * v.dims[2];
  img.labels.resize(n);
  const bool scaled = v.slope != 1.0 || v.inter != 0.0;
  if (!scaled && v.type == Voxel_kind::U8) {
    for (std::size_t i = 0; i < n; ++i) img.labels[i] = std::int32_t(v.bytes[i]);
    return img;
  }
  const bool is_float = v.type == Voxel_kind::F32 || v.type == Voxel_kind::F64;
  for (std::size_t i = 0; i < n; ++i) {
    double x = value_at(v, i);
    if (scaled) x = v.slope * x + v.inter;
    if (!(x == std::floor(x)) || !std::isfinite(x)) {
      if (is_float)
        fail(path, std::string("voxel type ") + voxel_name(v.type) +
                       " with non-integer values: this looks like an indicator field, not a label image "
                       "(read it with read_scalar_image)");
      fail(path,
           "scl_slope/scl_inter scaling gives non-integer values: this looks like an indicator field "
           "(e.g. a probability map), not a label image (read it with read_scalar_image)");
    }
    if (x < double(std::numeric_limits<std::int32_t>::min()) ||
        x > double(std::numeric_limits<std::int32_t>::max()))
      fail(path, "label value " + std::to_string(x) + " does not fit in int32");
    img.labels[i] = std::int32_t(x);
  }
  return img;
}

/// Reads a 3D scalar field (any supported voxel type, converted to float,
/// NIfTI scaling applied), e.g. one indicator function of a multi-field input.
inline Scalar_image read_scalar_image(const std::string& path) {
  using namespace internal::image_io;
  Raw_volume v = read_raw_volume(path);
  Scalar_image img;
  img.dims = v.dims;
  img.spacing = v.spacing;
  img.origin = v.origin;
  img.voxel_type = voxel_name(v.type);
  img.warning = v.warning;
  const std::size_t n = v.dims[0] * v.dims[1] * v.dims[2];
  img.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x = value_at(v, i);
    if (v.slope != 1.0 || v.inter != 0.0) x = v.slope * x + v.inter;
    img.values[i] = float(x);
  }
  return img;
}

}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_READ_LABEL_IMAGE_H
