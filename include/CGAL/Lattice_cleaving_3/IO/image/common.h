// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// What the image readers share: voxel kinds, the raw volume every reader
// returns, file reading, gzip/zlib inflation, the size and memory checks,
// byte swapping, number and header-line parsing, ASCII voxel data. One
// reader per format in this directory; read_label_image.h (one level up)
// includes them all and chooses by extension. Conventions: doc/label_images.md.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_IMAGE_COMMON_H
#define CGAL_LATTICE_CLEAVING_3_IO_IMAGE_COMMON_H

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

/// Fails with "truncated data: expected `expected` bytes, got `got`".
[[noreturn]] inline void fail_truncated(const std::string& path, std::size_t expected, std::size_t got) {
  std::ostringstream s;
  s << "truncated data: expected " << expected << " bytes, got " << got;
  fail(path, s.str());
}

/// The raw bytes of a volume: `nbytes` bytes at `p` (of `avail`), or a
/// "truncated data" error naming `path`.
inline std::vector<unsigned char> raw_bytes(const std::string& path, const unsigned char* p,
                                            std::size_t avail, std::size_t nbytes) {
  if (avail < nbytes) fail_truncated(path, nbytes, avail);
  return std::vector<unsigned char>(p, p + nbytes);
}

/// Skips the bytes that precede the data of a data file: NRRD `byte skip`,
/// MetaImage `HeaderSize`. `skip == -1` (both formats) means that the data
/// are the last `nbytes` bytes of the file (fails "truncated data", naming
/// `path`, if there are fewer); otherwise `skip` bytes (at most all) are
/// skipped. Moves `p` and shrinks `avail`.
inline void skip_to_data(const std::string& path, long long skip, std::size_t nbytes, const unsigned char*& p,
                         std::size_t& avail) {
  if (skip == -1) {
    if (avail < nbytes) fail_truncated(path, nbytes, avail);
    p += avail - nbytes;
    avail = nbytes;
  } else {
    const std::size_t bytes = std::min<std::size_t>(std::size_t(std::max(skip, 0LL)), avail);
    p += bytes;
    avail -= bytes;
  }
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
  // Each value takes a character and a separator: a header that claims more
  // values than n bytes can hold is refused before the output is allocated
  // (a fuzzed header asked for gigabytes of ASCII data it did not have).
  if (count > n / 2 + 1) {
    std::ostringstream s;
    s << "truncated data: expected " << count << " ASCII values, but the data has only " << n
      << " bytes (at most " << n / 2 + 1 << " values)";
    fail(path, s.str());
  }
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

/// Splits a header line `key SEPARATOR value` at the first separator (NRRD
/// ": ", MetaImage "="), both sides trimmed; false if the line has none.
inline bool split_header_field(const std::string& line, const std::string& separator, std::string& key,
                               std::string& value) {
  const std::size_t at = line.find(separator);
  if (at == std::string::npos) return false;
  key = trim(line.substr(0, at));
  value = trim(line.substr(at + separator.size()));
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
  if (all.size() < offset + nbytes)
    fail_truncated(path, nbytes, all.size() > offset ? all.size() - offset : 0);
  return std::vector<unsigned char>(all.begin() + std::ptrdiff_t(offset),
                                    all.begin() + std::ptrdiff_t(offset + nbytes));
}

}  // namespace image_io
}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_IMAGE_COMMON_H
