#pragma once
// A small synthetic face for the GL tests, made in code so that they run before and without the
// generated default face: a shaded head on a gradient, eyes, and a mouth whose lips and dark
// opening follow the feature points of each key, anti-aliased. Keys: CM (closed), AA (jaw
// open by `open` px), UW (narrow, rounded), EH (half open).

#include <algorithm>
#include <cmath>
#include <string>

#include "talkface/core/warp/face_model.hpp"

namespace talkface::test {

struct MouthShape {
  const char* name;
  float open;   // lower lip drop, px at 256 size
  float half_width;
};

inline core::FeaturePoints synthetic_points(int size, const MouthShape& m) {
  const float k = float(size) / 256.0f;
  core::FeaturePoints p{};
  using F = core::FeaturePoint;
  const auto set = [&](F f, float x, float y) { p[int(f)] = {x * k, y * k}; };
  const float hw = m.half_width, o = m.open;
  set(F::MouthLeft, 128 - hw, 180 + o * 0.3f);
  set(F::MouthRight, 128 + hw, 180 + o * 0.3f);
  set(F::UpperLipTop, 128, 172);
  set(F::UpperLipBottom, 128, 178);
  set(F::LowerLipTop, 128, 182 + o);
  set(F::LowerLipBottom, 128, 189 + o);
  set(F::LowerLipLeft, 128 - hw * 0.55f, 187 + o * 0.85f);
  set(F::LowerLipRight, 128 + hw * 0.55f, 187 + o * 0.85f);
  set(F::Forehead, 128, 40);
  set(F::TempleRight, 190, 75);
  set(F::CheekRight, 200, 140);
  set(F::JawRight, 185, 200 + o * 0.4f);
  set(F::Chin, 128, 228 + o * 0.8f);
  set(F::JawLeft, 71, 200 + o * 0.4f);
  set(F::CheekLeft, 56, 140);
  set(F::TempleLeft, 66, 75);
  set(F::NoseTip, 128, 135);
  return p;
}

// Smooth coverage of an ellipse edge: 1 inside, 0 outside, ~1 px ramp.
inline float ellipse_cover(float x, float y, float cx, float cy, float rx, float ry) {
  if (rx <= 0 || ry <= 0) return 0;
  const float d = std::sqrt(((x - cx) * (x - cx)) / (rx * rx) + ((y - cy) * (y - cy)) / (ry * ry));
  const float px = (d - 1.0f) * std::min(rx, ry);  // about the distance to the edge in px
  return std::clamp(0.5f - px, 0.0f, 1.0f);
}

inline core::ImageRgba8 synthetic_image(int size, const core::FeaturePoints& p) {
  core::ImageRgba8 img(size, size);
  using F = core::FeaturePoint;
  const float mx = (p[int(F::MouthLeft)].x + p[int(F::MouthRight)].x) * 0.5f;
  const float mrx = (p[int(F::MouthRight)].x - p[int(F::MouthLeft)].x) * 0.5f;
  const float lip_top = p[int(F::UpperLipTop)].y, lip_bot = p[int(F::LowerLipBottom)].y;
  const float in_top = p[int(F::UpperLipBottom)].y, in_bot = p[int(F::LowerLipTop)].y;
  const float chin = p[int(F::Chin)].y, fore = p[int(F::Forehead)].y;
  const float head_cx = p[int(F::NoseTip)].x, head_cy = (chin + fore) * 0.5f;
  const float head_rx = (p[int(F::CheekRight)].x - p[int(F::CheekLeft)].x) * 0.5f, head_ry = (chin - fore) * 0.5f;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float fx = float(x) + 0.5f, fy = float(y) + 0.5f;
      float r = 60 + 80 * fy / float(size), g = 80 + 40 * fx / float(size), b = 120;
      const auto over = [&](float a, float cr, float cg, float cb) {
        r += (cr - r) * a, g += (cg - g) * a, b += (cb - b) * a;
      };
      const float shade = 1.0f - 0.35f * std::hypot((fx - head_cx) / head_rx, (fy - head_cy) / head_ry);
      over(ellipse_cover(fx, fy, head_cx, head_cy, head_rx, head_ry), 230 * shade, 180 * shade, 150 * shade);
      for (float ex : {-0.4f, 0.4f}) {
        over(ellipse_cover(fx, fy, head_cx + ex * head_rx, fore + 0.35f * (chin - fore), 0.16f * head_rx, 0.06f * (chin - fore)), 250, 250, 245);
        over(ellipse_cover(fx, fy, head_cx + ex * head_rx, fore + 0.35f * (chin - fore), 0.06f * head_rx, 0.05f * (chin - fore)), 60, 90, 50);
      }
      over(ellipse_cover(fx, fy, mx, (lip_top + lip_bot) * 0.5f, mrx, (lip_bot - lip_top) * 0.5f), 190, 70, 80);
      over(ellipse_cover(fx, fy, mx, (in_top + in_bot) * 0.5f, mrx * 0.8f, (in_bot - in_top) * 0.5f), 45, 15, 20);
      std::uint8_t* q = img.at(x, y);
      q[0] = std::uint8_t(std::lround(std::clamp(r, 0.0f, 255.0f)));
      q[1] = std::uint8_t(std::lround(std::clamp(g, 0.0f, 255.0f)));
      q[2] = std::uint8_t(std::lround(std::clamp(b, 0.0f, 255.0f)));
      q[3] = 255;
    }
  return img;
}

inline core::FaceModel synthetic_face(int size = 256) {
  static const MouthShape shapes[] = {{"CM", 0, 24}, {"AA", 22, 26}, {"UW", 8, 12}, {"EH", 11, 28}};
  core::FaceModel face;
  face.name = "synthetic";
  for (const MouthShape& m : shapes) {
    core::FaceKey k;
    k.name = m.name;
    k.points = synthetic_points(size, m);
    k.image = synthetic_image(size, k.points);
    face.keys.push_back(std::move(k));
  }
  return face;
}

}  // namespace talkface::test
