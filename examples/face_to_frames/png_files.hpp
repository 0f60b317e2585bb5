#pragma once
// PNG files to and from talkface's RGBA8 pixel buffers, with libpng's simplified API.
#include <string>

#include "talkface/core/image.hpp"

/// Reads any PNG as RGBA8; false with `error` set when it cannot.
bool read_png(const std::string& path, talkface::core::ImageRgba8& out, std::string& error);
/// Writes RGBA8 pixels as a PNG; false with `error` set when it cannot.
bool write_png(const std::string& path, const talkface::core::ImageRgba8& image,
               std::string& error);
