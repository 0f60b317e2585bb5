#pragma once
/// \file output_file.hpp
/// Writes a command's whole output file so that a failed or interrupted command leaves nothing
/// half-written: a regular file (or a new one) is written under PATH.tmp beside it and renamed
/// over PATH when complete (write_file_atomic); an output that is not a regular file
/// (/dev/null, a FIFO, a terminal) is written straight, never renamed over.

#include <string>
#include <string_view>

#include "talkface/core/result.hpp"

namespace talkface::platform {

/// Errors name the path and the reason ("x.wav.tmp: cannot create: Permission denied").
core::Status write_output_file(const std::string& path, std::string_view bytes);

}  // namespace talkface::platform
