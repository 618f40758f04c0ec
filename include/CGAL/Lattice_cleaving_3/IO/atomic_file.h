// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// write_file_atomically(): a file appears complete or not at all, so an
// interrupted or failed run never leaves a truncated mesh behind that a
// later step would take for a result. Temporaries are registered in a
// table that a signal handler can read, so that
// remove_temporary_files_on_signals() also covers SIGINT, SIGTERM and
// SIGHUP (a program opts in; a library never installs handlers by itself).

#ifndef CGAL_LATTICE_CLEAVING_3_IO_ATOMIC_FILE_H
#define CGAL_LATTICE_CLEAVING_3_IO_ATOMIC_FILE_H

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <random>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace IO {

namespace internal {

inline std::string error_text(int err) { return err != 0 ? std::strerror(err) : std::string("I/O error"); }

// ---------------------------------------------------------------- registry
// A fixed table, constant-initialised (no allocation, no lock), because a
// signal handler may read it at any moment: it only calls unlink(), which
// is async-signal-safe, on the slots marked in use.

constexpr int temporary_slots = 64;
constexpr std::size_t temporary_path_capacity = 4096;

struct Temporary_slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 in use
  char path[temporary_path_capacity] = {};
};

inline Temporary_slot registered_temporaries[temporary_slots];

/// Marks `path` for removal by the signal handler; returns the slot or -1
/// when the table is full or the path too long (then it is not covered).
inline int register_temporary(const std::string& path) {
  if (path.size() >= temporary_path_capacity) return -1;
  for (int i = 0; i < temporary_slots; ++i) {
    int expected = 0;
    Temporary_slot& s = registered_temporaries[i];
    if (!s.state.compare_exchange_strong(expected, 1, std::memory_order_acquire)) continue;
    std::memcpy(s.path, path.c_str(), path.size() + 1);
    s.state.store(2, std::memory_order_release);
    return i;
  }
  return -1;
}

inline void unregister_temporary(int slot) {
  if (slot >= 0) registered_temporaries[slot].state.store(0, std::memory_order_release);
}

// The handlers that were there before ours, restored before re-raising.
inline const int cleanup_signals[3] = {SIGINT, SIGTERM, SIGHUP};
inline struct sigaction previous_actions[3];

inline void remove_temporaries_and_reraise(int sig) {
  const int saved_errno = errno;
  for (Temporary_slot& s : registered_temporaries)
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
  for (int i = 0; i < 3; ++i)
    if (cleanup_signals[i] == sig) ::sigaction(sig, &previous_actions[i], nullptr);
  errno = saved_errno;
  // Blocked until this handler returns; then the previous disposition
  // (normally: terminate with this signal, so the exit status tells).
  ::raise(sig);
}

/// Creates a new, empty file `path + ".tmp-XXXXXX"` with O_EXCL (so two
/// writers never share a temporary) and the usual 0666 & ~umask
/// permissions (mkstemp would make it 0600, and the renamed result would
/// keep that). Registered before it exists, so no signal can leave it behind.
inline std::pair<std::string, int> create_registered_temporary(const std::string& path) {
  static const char digits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::random_device device;
  std::mt19937_64 rng((std::uint64_t(device()) << 32) ^ device() ^ std::uint64_t(::getpid()));
  int err = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = path + ".tmp-";
    for (int i = 0; i < 6; ++i) name += digits[rng() % 36];
    const int slot = register_temporary(name);
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return {name, slot};
    }
    err = errno;
    unregister_temporary(slot);
    if (err != EEXIST) break;
  }
  throw std::system_error(err, std::generic_category(),
                          "cannot create a temporary file next to '" + path + "'");
}

/// An output stream buffer on a file descriptor that keeps the first
/// system error (errno), so that a failed write can say why (disk full,
/// quota, file too large, I/O error) instead of just "failed".
class Fd_streambuf : public std::streambuf {
 public:
  explicit Fd_streambuf(int fd) : fd_(fd), buffer_(std::size_t(1) << 20) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  Fd_streambuf(const Fd_streambuf&) = delete;
  Fd_streambuf& operator=(const Fd_streambuf&) = delete;
  /// errno of the first failed write, 0 if none.
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    // Large blocks (binary arrays) go straight to the file.
    if (n >= std::streamsize(buffer_.size() / 2)) {
      if (!drain() || !write_all(s, std::size_t(n))) return 0;
      return n;
    }
    return std::streambuf::xsputn(s, n);
  }

 private:
  bool drain() {
    const std::size_t n = std::size_t(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return write_all(buffer_.data(), n);
  }
  bool write_all(const char* p, std::size_t n) {
    if (error_ != 0) return false;
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      p += w;
      n -= std::size_t(w);
      written_ += std::uint64_t(w);
    }
    start_writeback();
    return true;
  }
  // Asks the kernel to start writing every full 32 MiB that was written
  // (Linux: sync_file_range without waiting), so that the disk works while
  // the writer encodes the rest and the fsync() of commit() only waits for
  // the tail. Without it a file written faster than the kernel's own
  // writeback starts (binary formats: hundreds of MB per second) is all
  // dirty when fsync() begins, and writing it is not overlapped at all.
  // Advisory: a failure here changes nothing (fsync() reports errors).
  void start_writeback() {
#if defined(__linux__) && defined(SYNC_FILE_RANGE_WRITE)
    constexpr std::uint64_t chunk = std::uint64_t(32) << 20;
    if (written_ - started_ < chunk) return;
    const std::uint64_t end = written_ - written_ % chunk;
    ::sync_file_range(fd_, off_t(started_), off_t(end - started_), SYNC_FILE_RANGE_WRITE);
    started_ = end;
#endif
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
  std::uint64_t written_ = 0;  // bytes written to fd_
  std::uint64_t started_ = 0;  // bytes whose writeback was started
};

}  // namespace internal

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the
/// temporaries of write_file_atomically() and Temporary_file being written,
/// restore the previous disposition and re-raise the signal, so that the
/// process still ends the way its parent expects (status: killed by the
/// signal). A signal that is ignored (e.g. SIGHUP under nohup) stays ignored.
/// For programs; call once, early, from the main thread.
inline void remove_temporary_files_on_signals() {
  for (int i = 0; i < 3; ++i) {
    struct sigaction old {};
    if (::sigaction(internal::cleanup_signals[i], nullptr, &old) != 0) continue;
    if (old.sa_handler == SIG_IGN) continue;
    internal::previous_actions[i] = old;
    struct sigaction ours {};
    ours.sa_handler = internal::remove_temporaries_and_reraise;
    sigemptyset(&ours.sa_mask);
    for (int s : internal::cleanup_signals) sigaddset(&ours.sa_mask, s);  // one handler at a time
    ours.sa_flags = SA_RESTART;
    ::sigaction(internal::cleanup_signals[i], &ours, nullptr);
  }
}

/// A temporary file `destination + ".tmp-XXXXXX"` next to its destination:
/// removed when the object dies (or by the signal handlers above) unless
/// commit() renamed it over the destination.
class Temporary_file {
 public:
  /// Throws `std::system_error` (errno, and a message naming the file) if
  /// the file cannot be created: this also tests that `destination` can be
  /// written.
  explicit Temporary_file(std::string destination) : destination_(std::move(destination)) {
    auto created = internal::create_registered_temporary(destination_);
    path_ = std::move(created.first);
    slot_ = created.second;
  }
  Temporary_file(const Temporary_file&) = delete;
  Temporary_file& operator=(const Temporary_file&) = delete;
  ~Temporary_file() { discard(); }

  const std::string& path() const { return path_; }
  const std::string& destination() const { return destination_; }

  /// Removes the temporary now.
  void discard() {
    if (path_.empty()) return;
    ::unlink(path_.c_str());
    internal::unregister_temporary(slot_);
    path_.clear();
  }

  /// Flushes the data to disk, then renames the temporary over the
  /// destination (atomic on POSIX file systems). On failure the temporary is
  /// removed and `std::runtime_error` names the system error.
  void commit() {
    // Data on disk before the rename, so that after a crash the name never
    // points to a file with missing blocks.
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail("cannot reopen the temporary file for", errno);
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) fail("cannot flush to disk", err);
    if (std::rename(path_.c_str(), destination_.c_str()) != 0)
      fail("cannot rename the temporary file to", errno);
    internal::unregister_temporary(slot_);
    path_.clear();
  }

  [[noreturn]] void fail(const std::string& what, int err) {
    discard();
    throw std::runtime_error(what + " '" + destination_ + "': " + internal::error_text(err));
  }

 private:
  std::string destination_;
  std::string path_;
  int slot_ = -1;
};

/// Writes a file through `writer(std::ostream&)` so that `path` either keeps
/// its old content or gets the complete new one: the data goes to
/// `path + ".tmp-XXXXXX"` in the same directory, is flushed to disk, and the
/// temporary is renamed over `path`.
///
/// Throws `std::runtime_error` naming the file and the system error (e.g.
/// "No space left on device") if the temporary cannot be created, written
/// or renamed; other exceptions thrown by `writer` propagate. In every
/// failure case the temporary is removed. The stream is binary, in the
/// classic locale; `writer` sets any other formatting it needs.
template <class Writer>
void write_file_atomically(const std::string& path, Writer&& writer) {
  Temporary_file tmp(path);
  const int fd = ::open(tmp.path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) tmp.fail("cannot open the temporary file for", errno);
  int err = 0;
  {
    internal::Fd_streambuf buffer(fd);
    std::ostream out(&buffer);
    try {
      writer(out);
    } catch (...) {
      // A write error explains the writer's failure better than its own words.
      if (buffer.error() == 0) {
        ::close(fd);
        throw;
      }
    }
    out.flush();
    err = buffer.error();
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) tmp.fail("cannot write", err);
  tmp.commit();
}

}  // namespace IO
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_ATOMIC_FILE_H
