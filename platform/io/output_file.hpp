#pragma once
/// \file output_file.hpp
/// Writes a command's whole output file so that a failed or interrupted command leaves nothing
/// half-written: a regular file (or a new one) is written under PATH.tmp beside it and renamed
/// over PATH when complete (write_file_atomic); an output that is not a regular file
/// (/dev/null, a FIFO, a terminal) is written straight, never renamed over. StagedOutput is the
/// same rule for an output written in a stream (Y4M frames, an encoded MP4).

#include <string>
#include <string_view>

#include "talkface/core/result.hpp"

namespace talkface::platform {

/// Errors name the path and the reason ("x.wav.tmp: cannot create: Permission denied").
core::Status write_output_file(const std::string& path, std::string_view bytes);

/// Where a streamed output is written until it is complete: `write_path()` is PATH.tmp beside a
/// regular (or new) PATH, or PATH itself when that is not a regular file. `commit()` puts the
/// finished temporary on disk (fsync) and renames it over PATH; destroyed uncommitted, the
/// temporary is removed, so an interrupted or failed command leaves PATH as it was.
class StagedOutput {
 public:
  explicit StagedOutput(std::string path = {});
  StagedOutput(StagedOutput&& o) noexcept;
  StagedOutput& operator=(StagedOutput&& o) noexcept;
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  ~StagedOutput();

  const std::string& path() const { return path_; }
  const std::string& write_path() const { return write_path_; }
  /// PATH is not a regular file (a FIFO, /dev/null, a terminal): written straight.
  bool straight() const { return !temporary_; }

  /// Call after the writer has closed write_path(). Idempotent.
  core::Status commit();

 private:
  void discard();

  std::string path_;
  std::string write_path_;
  bool temporary_ = false;  ///< write_path_ is ours to remove or rename
};

}  // namespace talkface::platform
