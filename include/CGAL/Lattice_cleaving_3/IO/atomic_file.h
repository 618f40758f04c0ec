// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// write_file_atomically(): a file appears complete or not at all, so an
// interrupted or failed run never leaves a truncated mesh behind that a
// later step would take for a result.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_ATOMIC_FILE_H
#define CGAL_LATTICE_CLEAVING_3_IO_ATOMIC_FILE_H

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace IO {

namespace internal {

inline std::string error_text(int err) { return err != 0 ? std::strerror(err) : std::string("I/O error"); }

// Creates a new, empty file `path + ".tmp-XXXXXX"` with O_EXCL (so two
// writers never share a temporary) and the usual 0666 & ~umask permissions
// (mkstemp would make it 0600, and the renamed result would keep that).
inline std::string create_temporary_file(const std::string& path) {
  static const char digits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::random_device device;
  std::mt19937_64 rng((std::uint64_t(device()) << 32) ^ device() ^ std::uint64_t(::getpid()));
  int err = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = path + ".tmp-";
    for (int i = 0; i < 6; ++i) name += digits[rng() % 36];
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return name;
    }
    err = errno;
    if (err != EEXIST) break;
  }
  throw std::runtime_error("cannot create a temporary file next to '" + path + "': " + error_text(err));
}

}  // namespace internal

/// Writes a file through `writer(std::ostream&)` so that `path` either keeps
/// its old content or gets the complete new one: the data goes to
/// `path + ".tmp-XXXXXX"` in the same directory, is flushed to disk, and the
/// temporary is renamed over `path` (atomic on POSIX file systems).
///
/// Throws `std::runtime_error` naming the file and the system error if the
/// temporary cannot be created, written or renamed; exceptions thrown by
/// `writer` propagate. In every failure case the temporary is removed.
/// The stream is opened in binary mode; `writer` sets any formatting it needs.
template <class Writer>
void write_file_atomically(const std::string& path, Writer&& writer) {
  const std::string tmp = internal::create_temporary_file(path);
  auto fail = [&](const std::string& what, int err) {
    std::remove(tmp.c_str());
    throw std::runtime_error(what + " '" + path + "': " + internal::error_text(err));
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot open the temporary file for", errno);
    try {
      writer(static_cast<std::ostream&>(out));
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    errno = 0;
    out.flush();
    if (!out) fail("cannot write", errno);
    out.close();
    if (!out) fail("cannot write", errno);
  }
  // Data on disk before the rename, so that after a crash the name never
  // points to a file with missing blocks.
  {
    const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail("cannot reopen the temporary file for", errno);
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) fail("cannot flush to disk", err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename the temporary file to", errno);
}

}  // namespace IO
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_ATOMIC_FILE_H
