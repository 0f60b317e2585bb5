#pragma once
/// \file file_io.hpp
/// Whole-file reads and atomic whole-file writes, with errors that name the file and the reason
/// (strerror). Used at load time only, never on the per-frame path.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "talkface/core/result.hpp"

namespace talkface::platform {

/// Reads a whole file with one read loop. Fails with "PATH: REASON".
core::Result<std::vector<std::uint8_t>> read_file(const std::string& path);

/// Reads a whole file as text (no decoding).
core::Result<std::string> read_text_file(const std::string& path);

/// Writes a file atomically: into PATH.tmp, fsync, then rename over PATH, so that a crash or a
/// full disk never leaves a half-written file where a good one was.
core::Status write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace talkface::platform
