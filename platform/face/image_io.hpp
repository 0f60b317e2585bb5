#pragma once
/// \file image_io.hpp
/// Reading key images (PNG through libpng, JPEG through libjpeg-turbo) into core::ImageRgba8 and
/// writing PNGs (contact sheets, the generated default face). Failures come back as Result with
/// a message that names the file and the reason; a truncated or corrupt file is an error, never
/// a crash and never a half-grey image.

#include <cstdint>
#include <span>
#include <string>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::face {

/// Largest width or height accepted, so that a corrupt header cannot ask for gigabytes.
inline constexpr int kMaxImageSide = 16384;

/// Decodes a PNG or JPEG held in memory (the format is told by its signature, not by a file
/// name). `name` only labels error messages. The result is RGBA8 with alpha 255 for JPEG.
core::Result<core::ImageRgba8> decode_image(std::span<const std::uint8_t> bytes,
                                            const std::string& name);

/// Reads and decodes the image file at `path` (PNG or JPEG).
core::Result<core::ImageRgba8> read_image(const std::string& path);

/// Writes `image` as an 8-bit RGBA PNG. Overwrites an existing file.
core::Status write_png(const std::string& path, const core::ImageRgba8& image);

/// Writes `image` as a baseline JPEG (alpha dropped), quality 1..100. For tests and for faces
/// whose keys are photographs.
core::Status write_jpeg(const std::string& path, const core::ImageRgba8& image, int quality = 92);

}  // namespace talkface::platform::face
