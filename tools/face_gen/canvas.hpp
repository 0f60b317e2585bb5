#pragma once
/// \file canvas.hpp
/// Canvas: a small anti-aliased rasteriser for the generated default face. Shapes are given as
/// signed distances (negative inside, in output pixels) and painted into a supersampled float
/// RGB buffer; resolve() box-filters it down to RGBA8. Deterministic: no threads, no randomness.

#include <algorithm>
#include <cmath>
#include <vector>

#include "talkface/core/image.hpp"

namespace talkface::tools::face_gen {

struct Rgb {
  float r = 0, g = 0, b = 0;
};
inline Rgb operator*(Rgb c, float k) { return {c.r * k, c.g * k, c.b * k}; }
inline Rgb operator+(Rgb a, Rgb b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
inline Rgb mix(Rgb a, Rgb b, float t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }
/// 0xRRGGBB to Rgb in [0, 1].
inline Rgb hex(unsigned v) { return {float((v >> 16) & 255) / 255.f, float((v >> 8) & 255) / 255.f, float(v & 255) / 255.f}; }

struct P2 {
  float x = 0, y = 0;
};
inline P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
inline P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
inline P2 operator*(P2 a, float k) { return {a.x * k, a.y * k}; }
inline float dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
inline float length(P2 a) { return std::sqrt(dot(a, a)); }

/// Axis-aligned box in output pixels.
struct Box {
  float x0, y0, x1, y1;
};

inline float clamp01(float v) { return std::clamp(v, 0.f, 1.f); }
inline float smoothstep(float e0, float e1, float x) {
  const float t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3 - 2 * t);
}

/// Signed distance to an ellipse centred at c with radii r (Quilez's approximation: exact on
/// the axes, within a few percent elsewhere, which is all anti-aliasing needs).
inline float sd_ellipse(P2 p, P2 c, P2 r) {
  const P2 q = p - c;
  const float k0 = std::sqrt((q.x / r.x) * (q.x / r.x) + (q.y / r.y) * (q.y / r.y));
  const float k1 = std::sqrt((q.x / (r.x * r.x)) * (q.x / (r.x * r.x)) + (q.y / (r.y * r.y)) * (q.y / (r.y * r.y)));
  if (k1 < 1e-6f) return -std::min(r.x, r.y);
  return k0 * (k0 - 1) / k1;
}
inline float sd_circle(P2 p, P2 c, float r) { return length(p - c) - r; }
/// Distance to the segment a-b minus a radius (a capsule).
inline float sd_capsule(P2 p, P2 a, P2 b, float r) {
  const P2 pa = p - a, ba = b - a;
  const float h = clamp01(dot(pa, ba) / dot(ba, ba));
  return length(pa - ba * h) - r;
}
/// Polynomial smooth minimum (union with a fillet of size k).
inline float smin(float a, float b, float k) {
  const float h = clamp01(0.5f + 0.5f * (b - a) / k);
  return b + (a - b) * h - k * h * (1 - h);
}

/// Supersampled float RGB canvas. Coordinates are output pixels, y down.
class Canvas {
 public:
  Canvas(int width, int height, int supersample, Rgb fill);

  int width() const { return w_; }
  int height() const { return h_; }
  /// One sample's size in output pixels: the width of a hard edge.
  float sample() const { return 1.f / float(ss_); }

  /// Coverage of a hard-edged shape at signed distance d (output pixels).
  float edge(float d) const { return clamp01(0.5f - d * float(ss_)); }

  /// Paints over `box`: at each sample centre p, cov(p) in [0, 1] blends col(p) over what is
  /// there. Samples outside the canvas are skipped.
  template <class Cov, class Col>
  void paint(Box box, Cov&& cov, Col&& col) {
    const float s = float(ss_);
    const int x0 = std::max(0, int(std::floor(box.x0 * s))), x1 = std::min(w_ * ss_, int(std::ceil(box.x1 * s)));
    const int y0 = std::max(0, int(std::floor(box.y0 * s))), y1 = std::min(h_ * ss_, int(std::ceil(box.y1 * s)));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const P2 p{(float(x) + 0.5f) / s, (float(y) + 0.5f) / s};
        const float a = cov(p);
        if (a <= 0) continue;
        Rgb& dst = buf_[std::size_t(y) * std::size_t(w_ * ss_) + std::size_t(x)];
        dst = mix(dst, col(p), std::min(a, 1.f));
      }
  }

  /// Box-filters the samples down to RGBA8 (alpha 255).
  core::ImageRgba8 resolve() const;

 private:
  int w_, h_, ss_;
  std::vector<Rgb> buf_;
};

}  // namespace talkface::tools::face_gen
