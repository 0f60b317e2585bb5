#include "canvas.hpp"

namespace talkface::tools::face_gen {

Canvas::Canvas(int width, int height, int supersample, Rgb fill)
    : w_(width), h_(height), ss_(supersample),
      buf_(std::size_t(width) * std::size_t(height) * std::size_t(supersample * supersample), fill) {}

core::ImageRgba8 Canvas::resolve() const {
  core::ImageRgba8 out(w_, h_);
  const float inv = 1.f / float(ss_ * ss_);
  const std::size_t stride = std::size_t(w_ * ss_);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      Rgb acc;
      for (int sy = 0; sy < ss_; ++sy)
        for (int sx = 0; sx < ss_; ++sx) acc = acc + buf_[std::size_t(y * ss_ + sy) * stride + std::size_t(x * ss_ + sx)];
      acc = acc * inv;
      std::uint8_t* px = out.at(x, y);
      px[0] = std::uint8_t(std::lround(clamp01(acc.r) * 255.f));
      px[1] = std::uint8_t(std::lround(clamp01(acc.g) * 255.f));
      px[2] = std::uint8_t(std::lround(clamp01(acc.b) * 255.f));
      px[3] = 255;
    }
  return out;
}

}  // namespace talkface::tools::face_gen
