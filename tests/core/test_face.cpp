#include "test_face.hpp"

// GCC 12 reports a -Wrestrict false positive inside std::string assignment (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>

namespace talkface::test {
namespace {

using core::FeaturePoint;
using core::Vec2;

constexpr std::array<TestMouthShape, 4> kBasic{{
    {"CM", 0, 0, 0, 0, 0, 0},
    {"AA", 38, 45, -5, 0, 3, -2},
    {"OW", 16, 18, 0, 22, -4, 1},
    {"IY", 5, 6, 12, 0, 2, 3},
}};

Vec2& at(core::FeaturePoints& p, FeaturePoint f) { return p[static_cast<int>(f)]; }

std::uint32_t hash(int x, int y) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(y) * 668265263u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return h ^ (h >> 16);
}

struct Rgb {
  float r, g, b;
};

// A canvas at twice the size, downsampled 2x2 at the end: cheap anti-aliasing.
struct Canvas {
  int w, h;
  std::vector<Rgb> px;
  void fill(const std::vector<Vec2>& poly, const std::function<Rgb(float, float)>& color) {
    std::vector<float> xs;
    for (int y = 0; y < h; ++y) {
      const float sy = static_cast<float>(y) + 0.5f;
      xs.clear();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        if ((a.y <= sy) != (b.y <= sy)) xs.push_back(a.x + (sy - a.y) / (b.y - a.y) * (b.x - a.x));
      }
      std::sort(xs.begin(), xs.end());
      for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
        const int x0 = std::max(0, static_cast<int>(std::ceil(xs[i] - 0.5f)));
        const int x1 = std::min(w - 1, static_cast<int>(std::floor(xs[i + 1] - 0.5f)));
        for (int x = x0; x <= x1; ++x) px[std::size_t(y) * std::size_t(w) + std::size_t(x)] = color(static_cast<float>(x) + 0.5f, sy);
      }
    }
  }
};

// Closed Catmull-Rom curve through the points, `per` samples per segment.
std::vector<Vec2> smooth_closed(const std::vector<Vec2>& p, int per, float scale) {
  std::vector<Vec2> out;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p0 = p[(i + n - 1) % n], p1 = p[i], p2 = p[(i + 1) % n], p3 = p[(i + 2) % n];
    for (int k = 0; k < per; ++k) {
      const float t = static_cast<float>(k) / static_cast<float>(per), t2 = t * t, t3 = t2 * t;
      auto cr = [&](float a, float b, float c, float d) {
        return 0.5f * (2 * b + (-a + c) * t + (2 * a - 5 * b + 4 * c - d) * t2 + (-a + 3 * b - 3 * c + d) * t3);
      };
      out.push_back({cr(p0.x, p1.x, p2.x, p3.x) * scale, cr(p0.y, p1.y, p2.y, p3.y) * scale});
    }
  }
  return out;
}

std::vector<Vec2> ellipse(float cx, float cy, float rx, float ry, float scale) {
  std::vector<Vec2> out;
  for (int k = 0; k < 48; ++k) {
    const float a = 6.2831853f * static_cast<float>(k) / 48.0f;
    out.push_back({(cx + rx * std::cos(a)) * scale, (cy + ry * std::sin(a)) * scale});
  }
  return out;
}

}  // namespace

std::span<const TestMouthShape> basic_shapes() { return kBasic; }

std::vector<TestMouthShape> many_shapes(int n) {
  std::vector<TestMouthShape> out;
  static std::vector<std::string> names;  // keeps the generated names alive for const char*
  names.resize(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    if (i < 4) {
      out.push_back(kBasic[static_cast<std::size_t>(i)]);
      continue;
    }
    const std::uint32_t h = hash(i, 77);
    auto u = [&](int shift) { return static_cast<float>((h >> shift) & 255u) / 255.0f; };
    // (Appending instead of "K" + to_string avoids a GCC 12 -Wrestrict false positive.)
    std::string& name = names[static_cast<std::size_t>(i)];
    name = "K";
    name += std::to_string(i);
    const float open = 36.0f * u(0);
    out.push_back({names[static_cast<std::size_t>(i)].c_str(), open, open * 1.1f, 14.0f * u(8) - 6.0f,
                   u(16) > 0.6f ? 18.0f * u(20) : 0.0f, 8.0f * u(4) - 4.0f, 6.0f * u(12) - 3.0f});
  }
  return out;
}

core::FeaturePoints test_points(const TestMouthShape& s, int size) {
  core::FeaturePoints p{};
  auto set = [&](FeaturePoint f, float x, float y) { at(p, f) = {x, y}; };
  // The closed mouth at 512x512.
  set(FeaturePoint::Forehead, 256, 60);
  set(FeaturePoint::TempleRight, 370, 130);
  set(FeaturePoint::CheekRight, 395, 260);
  set(FeaturePoint::JawRight, 360, 390);
  set(FeaturePoint::Chin, 256, 455);
  set(FeaturePoint::JawLeft, 152, 390);
  set(FeaturePoint::CheekLeft, 117, 260);
  set(FeaturePoint::TempleLeft, 142, 130);
  set(FeaturePoint::NoseTip, 256, 285);
  set(FeaturePoint::MouthLeft, 211, 360);
  set(FeaturePoint::MouthRight, 301, 360);
  set(FeaturePoint::UpperLipTop, 256, 347);
  set(FeaturePoint::UpperLipBottom, 256, 358.5f);
  set(FeaturePoint::LowerLipTop, 256, 361.5f);
  set(FeaturePoint::LowerLipBottom, 256, 374);
  set(FeaturePoint::LowerLipLeft, 233, 370);
  set(FeaturePoint::LowerLipRight, 279, 370);
  // The lower lip rides on the jaw; the upper lip lifts a little.
  const float lower = 0.85f * s.open, upper = 0.15f * s.open;
  at(p, FeaturePoint::UpperLipBottom).y -= upper;
  at(p, FeaturePoint::UpperLipTop).y -= 0.8f * upper + 0.3f * s.round;
  at(p, FeaturePoint::LowerLipTop).y += lower;
  at(p, FeaturePoint::LowerLipBottom).y += 1.05f * lower + 0.3f * s.round;
  at(p, FeaturePoint::LowerLipLeft).y += 0.85f * lower;
  at(p, FeaturePoint::LowerLipRight).y += 0.85f * lower;
  at(p, FeaturePoint::LowerLipLeft).x += 0.5f * s.round - 0.5f * s.spread;
  at(p, FeaturePoint::LowerLipRight).x -= 0.5f * s.round - 0.5f * s.spread;
  at(p, FeaturePoint::MouthLeft).x += s.round - s.spread;
  at(p, FeaturePoint::MouthRight).x -= s.round - s.spread;
  at(p, FeaturePoint::MouthLeft).y += 0.25f * lower;
  at(p, FeaturePoint::MouthRight).y += 0.25f * lower;
  at(p, FeaturePoint::Chin).y += s.jaw;
  at(p, FeaturePoint::JawLeft).y += 0.55f * s.jaw;
  at(p, FeaturePoint::JawRight).y += 0.55f * s.jaw;
  at(p, FeaturePoint::JawLeft).x += 0.1f * s.jaw;
  at(p, FeaturePoint::JawRight).x -= 0.1f * s.jaw;
  const float k = static_cast<float>(size) / 512.0f;
  for (Vec2& v : p) v = {(v.x + s.head_dx) * k, (v.y + s.head_dy) * k};
  return p;
}

core::FaceModel make_test_face(int size, std::span<const TestMouthShape> shapes, bool draw) {
  core::FaceModel face;
  face.name = "test-face";
  for (const TestMouthShape& s : shapes) {
    core::FaceKey key;
    key.name = s.name;
    key.points = test_points(s, size);
    key.image = core::ImageRgba8(size, size);
    if (draw) {
      const core::FeaturePoints& p = key.points;
      auto P = [&](FeaturePoint f) { return p[static_cast<int>(f)]; };
      const float k = static_cast<float>(size) / 512.0f;
      const float inv = 1.0f / k;  // points are at `size`; polygons are built at 512 then scaled
      auto pt = [&](FeaturePoint f) { return Vec2{P(f).x * inv, P(f).y * inv}; };
      Canvas c{2 * size, 2 * size, std::vector<Rgb>(std::size_t(4) * std::size_t(size) * std::size_t(size))};
      const float hx = s.head_dx, hy = s.head_dy;
      const float sc = 2.0f * k;  // 512 layout -> canvas pixels
      auto noise = [&](float x, float y, float amp) {
        // Texture fixed to the head, so that it moves with the head shift.
        const int ix = static_cast<int>(std::floor(x / sc - hx)), iy = static_cast<int>(std::floor(y / sc - hy));
        return amp * (static_cast<float>(hash(ix, iy) & 255u) / 255.0f - 0.5f);
      };
      c.fill({{0, 0}, {static_cast<float>(c.w), 0}, {static_cast<float>(c.w), static_cast<float>(c.h)}, {0, static_cast<float>(c.h)}},
             [&](float x, float y) {
               const float t = y / static_cast<float>(c.h);
               const float n = noise(x, y, 10);
               return Rgb{60 + 40 * t + n, 80 + 30 * t + n, 110 + n};
             });
      const std::vector<Vec2> outline{pt(FeaturePoint::Forehead), pt(FeaturePoint::TempleRight),
                                      pt(FeaturePoint::CheekRight), pt(FeaturePoint::JawRight),
                                      pt(FeaturePoint::Chin), pt(FeaturePoint::JawLeft),
                                      pt(FeaturePoint::CheekLeft), pt(FeaturePoint::TempleLeft)};
      const float cx = (256 + hx) * sc, cy = (250 + hy) * sc;
      c.fill(smooth_closed(outline, 16, sc), [&](float x, float y) {
        const float d = std::hypot((x - cx) / (150 * sc), (y - cy) / (200 * sc));
        const float shade = 1.0f - 0.35f * d * d;
        const float n = noise(x, y, 14);
        return Rgb{225 * shade + n, 180 * shade + n, 150 * shade + n};
      });
      for (float side : {-1.0f, 1.0f}) {
        const float ex = 256 + hx + side * 55, ey = 225 + hy;
        c.fill(ellipse(ex, ey, 24, 11, sc), [](float, float) { return Rgb{245, 245, 240}; });
        c.fill(ellipse(ex, ey, 9, 9, sc), [](float, float) { return Rgb{60, 90, 50}; });
        c.fill(ellipse(ex, ey - 24, 28, 5, sc), [](float, float) { return Rgb{90, 60, 40}; });
      }
      const Vec2 nose = pt(FeaturePoint::NoseTip);
      c.fill({{(nose.x - 16) * sc, (nose.y + 4) * sc}, {nose.x * sc, (nose.y - 60) * sc},
              {(nose.x + 16) * sc, (nose.y + 4) * sc}},
             [&](float x, float y) { return Rgb{200 + noise(x, y, 8), 150, 125}; });
      c.fill(ellipse(nose.x - 8, nose.y, 4, 3, sc), [](float, float) { return Rgb{90, 50, 45}; });
      c.fill(ellipse(nose.x + 8, nose.y, 4, 3, sc), [](float, float) { return Rgb{90, 50, 45}; });
      const std::vector<Vec2> outer{pt(FeaturePoint::MouthLeft), pt(FeaturePoint::UpperLipTop),
                                    pt(FeaturePoint::MouthRight), pt(FeaturePoint::LowerLipRight),
                                    pt(FeaturePoint::LowerLipBottom), pt(FeaturePoint::LowerLipLeft)};
      c.fill(smooth_closed(outer, 12, sc), [&](float x, float y) {
        const float n = noise(x, y, 16);
        return Rgb{185 + n, 70 + n, 80 + n};
      });
      const std::vector<Vec2> inner{pt(FeaturePoint::MouthLeft), pt(FeaturePoint::UpperLipBottom),
                                    pt(FeaturePoint::MouthRight), pt(FeaturePoint::LowerLipTop)};
      const float teeth_end = (pt(FeaturePoint::UpperLipBottom).y + 0.3f * s.open) * sc;
      c.fill(smooth_closed(inner, 12, sc), [&](float x, float y) {
        if (y < teeth_end) return Rgb{235, 232, 220};
        return Rgb{50 + noise(x, y, 10), 15, 20};
      });
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          Rgb sum{0, 0, 0};
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const Rgb& v = c.px[std::size_t(2 * y + dy) * std::size_t(c.w) + std::size_t(2 * x + dx)];
              sum.r += v.r;
              sum.g += v.g;
              sum.b += v.b;
            }
          auto q = [](float v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v / 4), 0L, 255L)); };
          std::uint8_t* o = key.image.at(x, y);
          o[0] = q(sum.r);
          o[1] = q(sum.g);
          o[2] = q(sum.b);
          o[3] = 255;
        }
    }
    face.keys.push_back(std::move(key));
  }
  return face;
}

core::FaceModel make_basic_face(int size) { return make_test_face(size, basic_shapes()); }

bool write_ppm(const char* path, const core::ImageRgba8& image) {
  std::FILE* f = std::fopen(path, "wb");
  if (!f) return false;
  std::fprintf(f, "P6\n%d %d\n255\n", image.width, image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) std::fwrite(image.at(x, y), 1, 3, f);
  return std::fclose(f) == 0;
}

}  // namespace talkface::test
