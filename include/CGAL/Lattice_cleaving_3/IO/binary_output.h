// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Building blocks of the binary mesh writers (medit .meshb, VTU appended
// data, Gmsh 4.1 binary): a buffered writer of native-endian numbers that
// counts its bytes, and the zlib blocks of VTK's vtkZLibDataCompressor,
// compressed or stored. See doc/io_formats.md.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_BINARY_OUTPUT_H
#define CGAL_LATTICE_CLEAVING_3_IO_BINARY_OUTPUT_H

#include <zlib.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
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
  explicit Binary_writer(std::ostream& os)
      : os_(os), buffer_(capacity), exceptions_(std::uncaught_exceptions()) {}
  Binary_writer(const Binary_writer&) = delete;
  Binary_writer& operator=(const Binary_writer&) = delete;
  // Flushes, unless an exception is being propagated (see Medit_writer).
  ~Binary_writer() noexcept(false) {
    if (std::uncaught_exceptions() == exceptions_) flush();
  }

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
  int exceptions_;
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

/// Writes one data array as the blocks of vtkZLibDataCompressor without
/// compressing them: every block is a zlib stream of stored deflate blocks
/// (RFC 1950/1951: header 78 01, stored blocks of at most 65535 bytes, the
/// Adler-32 of the data), which every zlib reader inflates. The compressed
/// size of every block follows from its length (encoded_size()), so the
/// header is written first and the data streamed through a 1 MiB buffer,
/// at about the cost of a copy. Used for arrays that zlib would shrink
/// too slowly to be worth it (the index arrays of VTU_encoding::zlib_fast).
class Stored_zlib_block_writer {
 public:
  /// Writes the header of an array of `bytes` bytes to `out`.
  Stored_zlib_block_writer(Binary_writer& out, std::uint64_t bytes,
                           std::size_t block_size = std::size_t(1) << 20)
      : out_(out), bytes_(bytes), block_size_(std::max<std::size_t>(block_size, 8)), block_(block_size_) {
    const std::uint64_t blocks = (bytes_ + block_size_ - 1) / block_size_;
    const std::uint64_t last = bytes_ % block_size_;
    out_.put(blocks);
    out_.put(std::uint64_t(block_size_));
    out_.put(last);
    for (std::uint64_t b = 0; b < blocks; ++b)
      out_.put(stream_size(b + 1 < blocks || last == 0 ? block_size_ : std::size_t(last)));
  }
  Stored_zlib_block_writer(const Stored_zlib_block_writer&) = delete;
  Stored_zlib_block_writer& operator=(const Stored_zlib_block_writer&) = delete;

  /// Bytes of the zlib stream of stored blocks holding `n` bytes.
  static std::uint64_t stream_size(std::size_t n) {
    const std::uint64_t pieces = n == 0 ? 1 : (std::uint64_t(n) + max_stored - 1) / max_stored;
    return 2 + 5 * pieces + n + 4;
  }
  /// Bytes of the header and blocks of an array of `bytes` bytes.
  static std::uint64_t encoded_size(std::uint64_t bytes, std::size_t block_size = std::size_t(1) << 20) {
    block_size = std::max<std::size_t>(block_size, 8);
    const std::uint64_t blocks = (bytes + block_size - 1) / block_size;
    const std::uint64_t last = bytes % block_size;
    std::uint64_t total = 8 * (3 + blocks);
    if (blocks > 0)
      total += (blocks - 1) * stream_size(block_size) + stream_size(last == 0 ? block_size : last);
    return total;
  }

  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic<T>::value, "numbers only");
    if (fill_ + sizeof(T) <= block_size_) {
      std::memcpy(block_.data() + fill_, &v, sizeof(T));
      fill_ += sizeof(T);
      if (fill_ == block_size_) emit();
    } else {
      bytes(&v, sizeof(T));
    }
  }
  void bytes(const void* data, std::size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    while (n > 0) {
      const std::size_t k = std::min(n, block_size_ - fill_);
      std::memcpy(block_.data() + fill_, p, k);
      fill_ += k;
      p += k;
      n -= k;
      if (fill_ == block_size_) emit();
    }
  }
  /// Writes the last block; throws std::logic_error if the bytes given
  /// differ from those announced.
  void finish() {
    if (fill_ > 0) emit();
    if (given_ != bytes_) throw std::logic_error("stored zlib array: size differs from its header");
  }

 private:
  static constexpr std::size_t max_stored = 65535;
  void emit() {
    given_ += fill_;
    out_.put(std::uint8_t(0x78));  // deflate, 32 KiB window
    out_.put(std::uint8_t(0x01));  // no dictionary, fastest; (0x7801 % 31 == 0)
    std::size_t at = 0;
    do {
      const std::size_t k = std::min(fill_ - at, max_stored);
      const bool final_piece = at + k == fill_;
      const std::uint16_t len = std::uint16_t(k), nlen = std::uint16_t(~len);
      const unsigned char head[5] = {
          static_cast<unsigned char>(final_piece ? 1 : 0), static_cast<unsigned char>(len & 0xff),
          static_cast<unsigned char>(len >> 8), static_cast<unsigned char>(nlen & 0xff),
          static_cast<unsigned char>(nlen >> 8)};
      out_.bytes(head, 5);
      out_.bytes(block_.data() + at, k);
      at += k;
    } while (at < fill_);
    const uLong a = adler32(adler32(0L, Z_NULL, 0), block_.data(), static_cast<uInt>(fill_));
    const unsigned char tail[4] = {static_cast<unsigned char>(a >> 24), static_cast<unsigned char>(a >> 16),
                                   static_cast<unsigned char>(a >> 8), static_cast<unsigned char>(a)};
    out_.bytes(tail, 4);
    fill_ = 0;
  }

  Binary_writer& out_;
  std::uint64_t bytes_;
  std::size_t block_size_;
  std::vector<unsigned char> block_;
  std::size_t fill_ = 0;
  std::uint64_t given_ = 0;
};

}  // namespace internal
}  // namespace IO
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_BINARY_OUTPUT_H
