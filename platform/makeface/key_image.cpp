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

double eye_change(const track::GrayFrame& frame, const core::FeaturePoints& points,
                  const track::GrayFrame& labelled, const core::FeaturePoints& labels) {
  const CropBox r = eye_region(points, frame.width, frame.height);
  // The head's shift from the labelled frame, from the points that move with the skull.
  const FP rigid[] = {FP::Forehead, FP::TempleLeft, FP::TempleRight, FP::NoseTip};
  double dx = 0, dy = 0;
  for (FP f : rigid) {
    dx += at(points, f).x - at(labels, f).x;
    dy += at(points, f).y - at(labels, f).y;
  }
  const int sx = int(std::lround(dx / 4)), sy = int(std::lround(dy / 4));
  double sum = 0;
  std::size_t n = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const int ly = y - sy;
    if (ly < 0 || ly >= labelled.height) continue;
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int lx = x - sx;
      if (lx < 0 || lx >= labelled.width) continue;
      const int a = frame.pixels[std::size_t(y) * std::size_t(frame.width) + std::size_t(x)];
      const int b =
          labelled.pixels[std::size_t(ly) * std::size_t(labelled.width) + std::size_t(lx)];
      sum += std::abs(a - b);
      ++n;
    }
  }
  return n ? sum / double(n) : 0.0;
}

}  // namespace talkface::platform::makeface
