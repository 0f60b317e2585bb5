#include "makeface/key_image.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace talkface::platform::makeface {
namespace {

using FP = core::FeaturePoint;

const core::Vec2& at(const core::FeaturePoints& p, FP f) { return p[std::size_t(f)]; }

struct Box {
  double x0, y0, x1, y1;
};

Box bounds(std::span<const core::Vec2> pts) {
  Box b{1e30, 1e30, -1e30, -1e30};
  for (const core::Vec2& v : pts) {
    b.x0 = std::min(b.x0, double(v.x));
    b.y0 = std::min(b.y0, double(v.y));
    b.x1 = std::max(b.x1, double(v.x));
    b.y1 = std::max(b.y1, double(v.y));
  }
  return b;
}

double luma(const std::uint8_t* px) { return 0.299 * px[0] + 0.587 * px[1] + 0.114 * px[2]; }

}  // namespace

core::Result<CropBox> parse_crop(std::string_view text, int frame_w, int frame_h) {
  int v[4];
  std::string_view rest = text;
  for (int i = 0; i < 4; ++i) {
    const char* end = rest.data() + rest.size();
    const auto [p, ec] = std::from_chars(rest.data(), end, v[i]);
    const bool sep_ok = i == 3 ? p == end : (p != end && *p == ',');
    if (ec != std::errc{} || !sep_ok || v[i] < 0)
      return core::Error{"--crop '" + std::string(text) +
                         "': expected X,Y,W,H in pixels (four non-negative integers)"};
    rest = std::string_view(p + (i == 3 ? 0 : 1), std::size_t(end - p - (i == 3 ? 0 : 1)));
  }
  const CropBox box{v[0], v[1], v[2], v[3]};
  if (box.width < 16 || box.height < 16)
    return core::Error{"--crop '" + std::string(text) + "': the box is smaller than 16x16"};
  if (box.x + box.width > frame_w || box.y + box.height > frame_h)
    return core::Error{"--crop '" + std::string(text) + "': the box reaches outside the " +
                       std::to_string(frame_w) + "x" + std::to_string(frame_h) + " frame"};
  return box;
}

CropBox default_crop(std::span<const core::FeaturePoints> points, int frame_w, int frame_h,
                     double aspect, double margin) {
  std::vector<core::Vec2> all;
  all.reserve(points.size() * core::kFeaturePointCount);
  for (const auto& p : points) all.insert(all.end(), p.begin(), p.end());
  if (all.empty()) return {0, 0, frame_w, frame_h};
  const Box b = bounds(all);
  const double grow = margin * (b.y1 - b.y0);
  double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  double h = (b.y1 - b.y0) + 2 * grow, w = (b.x1 - b.x0) + 2 * grow;
  if (w / h < aspect)
    w = h * aspect;
  else
    h = w / aspect;
  // Too big for the frame: shrink, keeping the aspect.
  const double fit = std::min({1.0, frame_w / w, frame_h / h});
  w *= fit;
  h *= fit;
  cx = std::clamp(cx, 0.5 * w, frame_w - 0.5 * w);
  cy = std::clamp(cy, 0.5 * h, frame_h - 0.5 * h);
  CropBox box{int(std::lround(cx - 0.5 * w)), int(std::lround(cy - 0.5 * h)), int(std::lround(w)),
              int(std::lround(h))};
  box.x = std::clamp(box.x, 0, frame_w - 1);
  box.y = std::clamp(box.y, 0, frame_h - 1);
  box.width = std::min(box.width, frame_w - box.x);
  box.height = std::min(box.height, frame_h - box.y);
  return box;
}

KeyImage crop_key(const core::ImageRgba8& frame, const core::FeaturePoints& points,
                  const CropBox& box, int out_w, int out_h) {
  KeyImage k;
  k.image = core::ImageRgba8(out_w, out_h);
  const cv::Mat src(frame.height, frame.width, CV_8UC4,
                    const_cast<std::uint8_t*>(frame.pixels.data()));
  const cv::Mat roi = src(cv::Rect(box.x, box.y, box.width, box.height));
  cv::Mat dst(out_h, out_w, CV_8UC4, k.image.pixels.data());
  if (box.width == out_w && box.height == out_h) {
    roi.copyTo(dst);
  } else {
    const bool down = out_w < box.width;
    cv::resize(roi, dst, dst.size(), 0, 0, down ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  // Pixel corners at integers in both images (face.json's convention), so the scale is exact.
  const double sx = double(out_w) / box.width, sy = double(out_h) / box.height;
  for (std::size_t i = 0; i < points.size(); ++i)
    k.points[i] = {float((double(points[i].x) - box.x) * sx),
                   float((double(points[i].y) - box.y) * sy)};
  return k;
}

double face_luma(const core::ImageRgba8& image, const core::FeaturePoints& points) {
  // Between the temples, from the hairline down to the nose tip: forehead, eyes and cheeks,
  // which the light changes and the speech does not (an open mouth is dark, the jaw moves).
  const double x0f = std::min(at(points, FP::TempleLeft).x, at(points, FP::CheekLeft).x);
  const double x1f = std::max(at(points, FP::TempleRight).x, at(points, FP::CheekRight).x);
  const int x0 = std::clamp(int(x0f), 0, image.width), x1 = std::clamp(int(x1f), 0, image.width);
  const int y0 = std::clamp(int(at(points, FP::Forehead).y), 0, image.height);
  const int y1 = std::clamp(int(at(points, FP::NoseTip).y), 0, image.height);
  double sum = 0;
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      sum += luma(image.at(x, y));
      ++n;
    }
  return n ? sum / double(n) : 0.0;
}

double match_brightness(core::ImageRgba8& image, const core::FeaturePoints& points,
                        double target_luma) {
  const double now = face_luma(image, points);
  if (now <= 0 || target_luma <= 0) return 1.0;
  const double gain = target_luma / now;
  if (std::abs(gain - 1.0) <= 0.002) return 1.0;
  for (std::size_t i = 0; i < image.pixels.size(); i += 4)
    for (std::size_t c = 0; c < 3; ++c)
      image.pixels[i + c] =
          std::uint8_t(std::clamp(std::lround(image.pixels[i + c] * gain), 0L, 255L));
  return gain;
}

CropBox eye_region(const core::FeaturePoints& p, int frame_w, int frame_h) {
  const double left = at(p, FP::TempleLeft).x, right = at(p, FP::TempleRight).x;
  const double temple_y = 0.5 * (at(p, FP::TempleLeft).y + at(p, FP::TempleRight).y);
  const double height = at(p, FP::Chin).y - at(p, FP::Forehead).y;
  const double inset = 0.08 * (right - left);
  const int x0 = std::clamp(int(std::lround(left + inset)), 0, frame_w - 1);
  const int x1 = std::clamp(int(std::lround(right - inset)), x0 + 1, frame_w);
  const int y0 = std::clamp(int(std::lround(temple_y - 0.05 * height)), 0, frame_h - 1);
  const int y1 =
      std::clamp(int(std::lround(0.5 * (temple_y + at(p, FP::NoseTip).y))), y0 + 1, frame_h);
  return {x0, y0, x1 - x0, y1 - y0};
}

namespace {

// The similarity (scale, rotation, shift) that takes the labelled frame's skull points to this
// frame's, by least squares: a + b·x − c·y, d + c·x + b·y (Umeyama without the scale's
// constraint, four points).
struct Similarity {
  double b = 1, c = 0, tx = 0, ty = 0;
};

Similarity skull_motion(const core::FeaturePoints& labels, const core::FeaturePoints& points) {
  const FP rigid[] = {FP::Forehead, FP::TempleLeft, FP::TempleRight, FP::NoseTip};
  double lx = 0, ly = 0, px = 0, py = 0;
  for (FP f : rigid) {
    lx += at(labels, f).x, ly += at(labels, f).y;
    px += at(points, f).x, py += at(points, f).y;
  }
  lx /= 4, ly /= 4, px /= 4, py /= 4;
  double sxx = 0, sxy = 0, norm = 0;
  for (FP f : rigid) {
    const double ax = at(labels, f).x - lx, ay = at(labels, f).y - ly;
    const double bx = at(points, f).x - px, by = at(points, f).y - py;
    sxx += ax * bx + ay * by;
    sxy += ax * by - ay * bx;
    norm += ax * ax + ay * ay;
  }
  Similarity s;
  if (norm > 0) s.b = sxx / norm, s.c = sxy / norm;
  s.tx = px - (s.b * lx - s.c * ly);
  s.ty = py - (s.c * lx + s.b * ly);
  return s;
}

// The mean absolute difference of region `r` of `frame` from the labelled frame at the same
// place of the face: each pixel's place in the labelled frame by the inverse of `m`, sampled
// bilinearly.
double region_difference(const track::GrayFrame& frame, const CropBox& r,
                         const track::GrayFrame& labelled, const Similarity& m) {
  const double det = m.b * m.b + m.c * m.c;
  if (det <= 0) return 0;
  double sum = 0;
  std::size_t n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      // Pixel centres at +0.5 in both images.
      const double dx = x + 0.5 - m.tx, dy = y + 0.5 - m.ty;
      const double u = (m.b * dx + m.c * dy) / det - 0.5, v = (-m.c * dx + m.b * dy) / det - 0.5;
      const int u0 = int(std::floor(u)), v0 = int(std::floor(v));
      if (u0 < 0 || v0 < 0 || u0 + 1 >= labelled.width || v0 + 1 >= labelled.height) continue;
      const double fu = u - u0, fv = v - v0;
      const auto L = [&](int xx, int yy) {
        return double(
            labelled.pixels[std::size_t(yy) * std::size_t(labelled.width) + std::size_t(xx)]);
      };
      const double l = (1 - fv) * ((1 - fu) * L(u0, v0) + fu * L(u0 + 1, v0)) +
                       fv * ((1 - fu) * L(u0, v0 + 1) + fu * L(u0 + 1, v0 + 1));
      sum += std::abs(frame.pixels[std::size_t(y) * std::size_t(frame.width) + std::size_t(x)] - l);
      ++n;
    }
  return n ? sum / double(n) : 0.0;
}

}  // namespace

double eye_change(const track::GrayFrame& frame, const core::FeaturePoints& points,
                  const track::GrayFrame& labelled, const core::FeaturePoints& labels) {
  const CropBox eyes = eye_region(points, frame.width, frame.height);
  // The cheeks and the nose below the eyes, as wide: what is left of the head's motion after
  // the registration (and the light's change) over a region a blink leaves alone.
  const int below = std::min(eyes.y + eyes.height, frame.height - 1);
  const CropBox cheeks{
      eyes.x, below, eyes.width,
      std::clamp(int(std::lround(at(points, FP::NoseTip).y)) - below, 1, frame.height - below)};
  const Similarity m = skull_motion(labels, points);
  return std::max(0.0, region_difference(frame, eyes, labelled, m) -
                           region_difference(frame, cheeks, labelled, m));
}

}  // namespace talkface::platform::makeface
