/// \file frame_rotation.cpp
/// Pixel by pixel, 32 bits at a time: a 1280x720 turn takes about a millisecond, small next to
/// decoding the frame, so no blocked transpose.

#include "decode/frame_rotation.hpp"

#include <cstdint>
#include <cstring>

namespace talkface::platform::decode {

core::ImageRgba8 rotate_clockwise(const core::ImageRgba8& image, int degrees) {
  const int quarter = ((degrees / 90) % 4 + 4) % 4;
  if (quarter == 0) return image;
  const int w = image.width, h = image.height;
  core::ImageRgba8 out = quarter == 2 ? core::ImageRgba8(w, h) : core::ImageRgba8(h, w);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      // The source pixel that lands on (x, y) of the turned picture.
      int sx, sy;
      if (quarter == 1) {
        sx = y, sy = h - 1 - x;
      } else if (quarter == 2) {
        sx = w - 1 - x, sy = h - 1 - y;
      } else {
        sx = w - 1 - y, sy = x;
      }
      std::memcpy(out.at(x, y), image.at(sx, sy), 4);
    }
  }
  return out;
}

}  // namespace talkface::platform::decode
