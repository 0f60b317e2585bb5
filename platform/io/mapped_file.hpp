#pragma once
/// \file mapped_file.hpp
/// MappedFile: a whole file mapped read-only (PROT_READ, MAP_PRIVATE), unmapped on
/// destruction. For data that is searched in place (the lexicon, the letter-to-sound model):
/// pages are read from the page cache as they are touched, shared with every other process
/// mapping the file, and never copied into the heap. Load time only; the core sees the bytes
/// as a span and never these POSIX calls. Move-only; the bytes stay at the same address when
/// the owner moves, so views into them survive a move.

#include <sys/mman.h>

#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "talkface/core/result.hpp"

namespace talkface::platform {

class MappedFile {
 public:
  /// Maps `path` whole. Fails with "PATH: cannot open: REASON" (and the same for stat and
  /// map), as read_file does. An empty file maps to an empty span. The descriptor is closed
  /// once mapped: the mapping keeps the file alive.
  static core::Result<MappedFile> open(const std::string& path);

  MappedFile() = default;
  ~MappedFile() { reset(); }
  MappedFile(MappedFile&& o) noexcept
      : data_(std::exchange(o.data_, nullptr)), size_(std::exchange(o.size_, 0)) {}
  MappedFile& operator=(MappedFile&& o) noexcept {
    if (this != &o) {
      reset();
      data_ = std::exchange(o.data_, nullptr);
      size_ = std::exchange(o.size_, 0);
    }
    return *this;
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  /// The file's bytes, valid while this object (or the one it is moved into) lives.
  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

  /// Drops the pages read so far from this process (madvise MADV_DONTNEED): after a whole-file
  /// check they would otherwise stay resident although the searches need only a few. The bytes
  /// stay valid: a page touched again is read back from the page cache (the mapping is a
  /// read-only copy of the file, so nothing is lost).
  void release_pages() const {
    if (data_ != nullptr) ::madvise(const_cast<std::uint8_t*>(data_), size_, MADV_DONTNEED);
  }

 private:
  void reset() {
    if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
    data_ = nullptr;
    size_ = 0;
  }

  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace talkface::platform
