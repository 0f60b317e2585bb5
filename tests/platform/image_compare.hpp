#pragma once
// PSNR and region measures for the GL tests.

#include <cmath>
#include <limits>

#include "talkface/core/image.hpp"

namespace talkface::test {

/// PSNR in dB over RGB of two images of one size, optionally inside a rectangle
/// [x0, x1) x [y0, y1); +inf when equal.
inline double psnr(const core::ImageRgba8& a, const core::ImageRgba8& b, int x0 = 0, int y0 = 0, int x1 = -1,
                   int y1 = -1) {
  if (x1 < 0) x1 = a.width;
  if (y1 < 0) y1 = a.height;
  double se = 0;
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(a.at(x, y)[c]) - double(b.at(x, y)[c]);
        se += d * d;
        ++n;
      }
  if (se == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / (se / double(n)));
}

/// Pixels darker than `luma_below` inside a rectangle: the area of a dark mouth opening (the
/// lips, skin and background of the test faces are all lighter).
inline int dark_area(const core::ImageRgba8& img, int x0, int y0, int x1, int y1, double luma_below = 70) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = img.at(x, y);
      n += 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2] < luma_below ? 1 : 0;
    }
  return n;
}

}  // namespace talkface::test
