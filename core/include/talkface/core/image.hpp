#pragma once
/// \file image.hpp
/// ImageRgba8: a plain RGBA8 pixel buffer, rows top to bottom, no padding. The core never
/// decodes files; images arrive as pixel buffers.

#include <cstdint>
#include <vector>

namespace talkface::core {

/// Owned RGBA8 pixels, row-major, top row first, stride = 4 * width bytes.
struct ImageRgba8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< 4 * width * height bytes: R, G, B, A

  ImageRgba8() = default;
  ImageRgba8(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h) * 4, 0) {}
  bool empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* at(int x, int y) {
    return pixels.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4;
  }
  const std::uint8_t* at(int x, int y) const {
    return pixels.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4;
  }
};

}  // namespace talkface::core
