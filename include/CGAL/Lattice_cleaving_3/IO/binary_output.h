// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Building blocks of the binary mesh writers (medit .meshb, VTU appended
// data, Gmsh 4.1 binary): a buffered writer of native-endian numbers that
// counts its bytes, and the zlib block compression of VTK's
// vtkZLibDataCompressor. See doc/io_formats.md.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_BINARY_OUTPUT_H
#define CGAL_LATTICE_CLEAVING_3_IO_BINARY_OUTPUT_H

#include <zlib.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace IO {
namespace internal {

/// True on a little-endian host. The binary writers write the host's byte
/// order and say which it is (medit/Gmsh: an integer 1 that readers use to
/// detect it; VTK: the `byte_order` attribute).
inline bool host_is_little_endian() {
  const std::uint32_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Buffered output of raw numbers (host byte order) and text to a stream;
/// counts the bytes it was given (position()), so that writers can check the
/// offsets they announced.
class Binary_writer {
 public:
  explicit Binary_writer(std::ostream& os) : os_(os), buffer_(capacity) {}
  Binary_writer(const Binary_writer&) = delete;
  Binary_writer& operator=(const Binary_writer&) = delete;
  ~Binary_writer() { flush(); }

  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic<T>::value, "numbers only");
    if (fill_ + sizeof(T) > capacity) flush();
    std::memcpy(buffer_.data() + fill_, &v, sizeof(T));
    fill_ += sizeof(T);
  }
  void bytes(const void* data, std::size_t n) {
    if (n >= capacity / 2) {
      flush();
      os_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
      written_ += n;
    } else {
      if (fill_ + n > capacity) flush();
      std::memcpy(buffer_.data() + fill_, data, n);
      fill_ += n;
    }
  }
  void text(const std::string& s) { bytes(s.data(), s.size()); }
  /// Bytes given so far.
  std::uint64_t position() const { return written_ + fill_; }
  void flush() {
    if (fill_ > 0) os_.write(buffer_.data(), static_cast<std::streamsize>(fill_));
    written_ += fill_;
    fill_ = 0;
  }

 private:
  static constexpr std::size_t capacity = std::size_t(1) << 20;
  std::ostream& os_;
  std::vector<char> buffer_;
  std::size_t fill_ = 0;
  std::uint64_t written_ = 0;
};

/// Collects the bytes of one data array and compresses them the way VTK's
/// vtkZLibDataCompressor does: independent zlib streams of `block_size`
/// uncompressed bytes each (the last one possibly shorter). finish() returns
/// the header (UInt64 words: number of blocks, block size, size of the last
/// block if partial else 0, then the compressed size of every block) followed
/// by the compressed blocks, ready to be appended to a VTU file with
/// `header_type="UInt64"` and `compressor="vtkZLibDataCompressor"`.
///
/// With `threads > 1`, batches of `threads` full blocks are compressed in
/// parallel; the blocks being independent, the bytes do not depend on the
/// number of threads.
class Zlib_block_compressor {
 public:
  explicit Zlib_block_compressor(int level = 1, std::size_t block_size = std::size_t(1) << 20,
                                 unsigned threads = 1)
      : level_(level),
        block_size_(std::max<std::size_t>(block_size, 8)),
        threads_(std::max(threads, 1u)),
        blocks_(threads_, std::vector<unsigned char>(block_size_)),
        filled_(threads_, 0),
        compressed_(threads_) {}

  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic<T>::value, "numbers only");
    if (fill_ + sizeof(T) <= block_size_) {
      std::memcpy(blocks_[current_].data() + fill_, &v, sizeof(T));
      fill_ += sizeof(T);
      if (fill_ == block_size_) next_block();
    } else {
      bytes(&v, sizeof(T));
    }
  }
  void bytes(const void* data, std::size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    while (n > 0) {
      const std::size_t k = std::min(n, block_size_ - fill_);
      std::memcpy(blocks_[current_].data() + fill_, p, k);
      fill_ += k;
      p += k;
      n -= k;
      if (fill_ == block_size_) next_block();
    }
  }

  /// Header and compressed blocks; the compressor is empty afterwards.
  std::vector<unsigned char> finish() {
    if (fill_ > 0) next_block();
    compress_batch();
    std::vector<unsigned char> out;
    const std::size_t words = 3 + sizes_.size();
    out.resize(words * 8 + data_.size());
    const std::uint64_t last_partial = last_size_ == block_size_ ? 0 : last_size_;
    std::uint64_t header[3] = {sizes_.size(), block_size_, last_partial};
    std::memcpy(out.data(), header, sizeof(header));
    for (std::size_t i = 0; i < sizes_.size(); ++i) {
      const std::uint64_t s = sizes_[i];
      std::memcpy(out.data() + 8 * (3 + i), &s, 8);
    }
    if (!data_.empty()) std::memcpy(out.data() + words * 8, data_.data(), data_.size());
    data_.clear();
    sizes_.clear();
    last_size_ = 0;
    return out;
  }

 private:
  void next_block() {
    filled_[current_] = fill_;
    last_size_ = fill_;
    fill_ = 0;
    if (++current_ == threads_) compress_batch();
  }
  // Compresses blocks_[i] into compressed_[i]; zlib's return code.
  int compress_one(std::size_t i) {
    uLongf bound = compressBound(static_cast<uLong>(filled_[i]));
    compressed_[i].resize(bound);
    const int rc =
        compress2(compressed_[i].data(), &bound, blocks_[i].data(), static_cast<uLong>(filled_[i]), level_);
    compressed_[i].resize(bound);
    return rc;
  }
  void compress_batch() {
    const std::size_t n = current_;
    current_ = 0;
    if (n == 0) return;
    std::vector<int> rc(n, Z_OK);
    if (n == 1) {
      rc[0] = compress_one(0);
    } else {
      std::vector<std::thread> workers;
      workers.reserve(n - 1);
      for (std::size_t i = 1; i < n; ++i) workers.emplace_back([this, i, &rc] { rc[i] = compress_one(i); });
      rc[0] = compress_one(0);
      for (auto& w : workers) w.join();
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (rc[i] != Z_OK) throw std::runtime_error("zlib compression failed (" + std::to_string(rc[i]) + ")");
      data_.insert(data_.end(), compressed_[i].begin(), compressed_[i].end());
      sizes_.push_back(compressed_[i].size());
    }
  }

  int level_;
  std::size_t block_size_;
  std::size_t threads_;
  std::vector<std::vector<unsigned char>> blocks_;  // the batch being filled
  std::vector<std::size_t> filled_;                 // their sizes
  std::vector<std::vector<unsigned char>> compressed_;
  std::size_t current_ = 0;  // block being filled
  std::size_t fill_ = 0;     // its size so far
  std::size_t last_size_ = 0;
  std::vector<unsigned char> data_;
  std::vector<std::uint64_t> sizes_;
};

}  // namespace internal
}  // namespace IO
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_BINARY_OUTPUT_H
