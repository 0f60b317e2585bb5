#pragma once
/// \file png_writer.hpp
/// write_png: an RGBA8 image to a PNG file through libpng's simplified API. No timestamp or
/// other varying chunk is written, so equal images give equal files.

#include <string>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::video {

/// Writes `image` (RGBA, 8 bits a channel) to `path`, replacing it. The error names the path and
/// libpng's message.
core::Status write_png(const std::string& path, const core::ImageRgba8& image);

/// Reads a PNG into RGBA8 (any PNG colour type is converted). For tests and tools.
core::Result<core::ImageRgba8> read_png_rgba(const std::string& path);

}  // namespace talkface::platform::video
