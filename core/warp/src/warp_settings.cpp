#include "talkface/core/warp/warp_settings.hpp"

#include <cmath>
#include <cstdio>

namespace talkface::core {
namespace {

constexpr std::array<std::string_view, 4> kCornerLabels{
    "corner_top_left", "corner_top_right", "corner_bottom_left", "corner_bottom_right"};

std::string fmt_float(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

std::string describe(const WarpSettings& s) {
  std::string out;
  switch (s.kernel) {
    case RbfKernel::GaussianPaper: out = "paper"; break;
    case RbfKernel::GaussianNearest: out = "gauss-nn k=" + fmt_float(s.width_scale); break;
    case RbfKernel::ThinPlate: out = "tps"; break;
  }
  if (s.affine || s.kernel == RbfKernel::ThinPlate) out += "+affine";
  out += s.units == RbfUnits::Pixels ? " px" : " norm";
  if (s.lambda != 0.01) out += " lambda=" + fmt_float(s.lambda);
  if (s.repair_folds) out += " +repair";
  return out;
}

std::array<Vec2, kControlPointCount> control_points(const FeaturePoints& points, int width,
                                                    int height) {
  std::array<Vec2, kControlPointCount> out{};
  for (int i = 0; i < kFeaturePointCount; ++i) out[i] = points[i];
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  out[kFeaturePointCount + 0] = {0, 0};
  out[kFeaturePointCount + 1] = {w, 0};
  out[kFeaturePointCount + 2] = {0, h};
  out[kFeaturePointCount + 3] = {w, h};
  return out;
}

std::string_view control_point_label(int i) {
  if (i < kFeaturePointCount) return feature_point_label(static_cast<FeaturePoint>(i));
  return kCornerLabels[static_cast<std::size_t>(i - kFeaturePointCount)];
}

Status validate_face(const FaceModel& face) {
  if (face.keys.empty()) return Error{"face '" + face.name + "': no keys"};
  const int w = face.width(), h = face.height();
  const FaceKey& first = face.keys.front();
  for (const FaceKey& k : face.keys) {
    if (k.image.width != w || k.image.height != h)
      return Error{"face '" + face.name + "': key '" + k.name + "' is " +
                   std::to_string(k.image.width) + "x" + std::to_string(k.image.height) +
                   " but key '" + first.name + "' is " + std::to_string(w) + "x" +
                   std::to_string(h) + "; all keys must have one size"};
    if (k.image.pixels.size() != std::size_t(w) * std::size_t(h) * 4)
      return Error{"key '" + k.name + "': pixel buffer does not hold " + std::to_string(w) + "x" +
                   std::to_string(h) + " RGBA8 pixels"};
  }
  // Q12.4 int16 holds positions below 2048 px (displacement_bank.hpp).
  if (w <= 0 || h <= 0 || w > 2047 || h > 2047)
    return Error{"face '" + face.name + "': image size " + std::to_string(w) + "x" +
                 std::to_string(h) + " is outside 1..2047 px"};
  for (const FaceKey& k : face.keys) {
    for (int i = 0; i < kFeaturePointCount; ++i) {
      const Vec2 p = k.points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x < 0 || p.y < 0 ||
          p.x > static_cast<float>(w) || p.y > static_cast<float>(h))
        return Error{"key '" + k.name + "': point " + std::string(control_point_label(i)) + " (" +
                     fmt_float(p.x) + ", " + fmt_float(p.y) + ") lies outside the " +
                     std::to_string(w) + "x" + std::to_string(h) + " image"};
    }
    const auto cp = control_points(k.points, w, h);
    for (int i = 0; i < kControlPointCount; ++i)
      for (int j = i + 1; j < kControlPointCount; ++j) {
        const float d = std::hypot(cp[i].x - cp[j].x, cp[i].y - cp[j].y);
        if (d < kMinPointSeparation)
          return Error{"key '" + k.name + "': points " + std::string(control_point_label(i)) +
                       " and " + std::string(control_point_label(j)) + " coincide (" +
                       fmt_float(d) + " px apart, at least " + fmt_float(kMinPointSeparation) +
                       " px needed)"};
      }
  }
  return {};
}

}  // namespace talkface::core
