#include "talkface/core/warp/head_rig.hpp"

#include "talkface/core/warp/displacement_bank.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace talkface::core {
namespace {

constexpr float kMargin = 0.15f, kBand = 0.35f, kPivotBelowChin = 0.2f, kBorderBand = 0.2f;
// The neck's half width, of the distance between the jaw points.
constexpr float kNeckHalfWidth = 0.3f;

float smoothstep(float e0, float e1, float x) {
  if (x <= e0) return 0;
  if (x >= e1) return 1;
  const float t = (x - e0) / (e1 - e0);
  return t * t * (3 - 2 * t);
}

float seg_dist(Vec2 p, Vec2 a, Vec2 b) {
  const float vx = b.x - a.x, vy = b.y - a.y, l2 = vx * vx + vy * vy;
  const float t = l2 > 0 ? std::clamp(((p.x - a.x) * vx + (p.y - a.y) * vy) / l2, 0.0f, 1.0f) : 0;
  return std::hypot(p.x - (a.x + t * vx), p.y - (a.y + t * vy));
}

// Distance from p to the outline polygon, 0 inside (even-odd rule).
float outline_dist(const std::array<Vec2, 8>& poly, Vec2 p) {
  bool inside = false;
  float d = 1e30f;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
      inside = !inside;
    d = std::min(d, seg_dist(p, a, b));
  }
  return inside ? 0.0f : d;
}

float rect_dist(const RectF& r, Vec2 p) {
  const float dx = std::max({r.x0 - p.x, 0.0f, p.x - r.x1});
  const float dy = std::max({r.y0 - p.y, 0.0f, p.y - r.y1});
  return std::hypot(dx, dy);
}

float border_dist(const HeadRegion& h, Vec2 p) {
  return std::min({p.x, p.y, float(h.width) - p.x, float(h.image_height) - p.y});
}

}  // namespace

std::optional<HeadRegion> head_region(const FaceModel& face) {
  if (face.keys.empty()) return std::nullopt;
  static constexpr std::array<FeaturePoint, 8> kOutline{
      FeaturePoint::Forehead,  FeaturePoint::TempleRight, FeaturePoint::CheekRight,
      FeaturePoint::JawRight,  FeaturePoint::Chin,        FeaturePoint::JawLeft,
      FeaturePoint::CheekLeft, FeaturePoint::TempleLeft};
  HeadRegion h;
  h.width = face.width();
  h.image_height = face.height();
  for (std::size_t i = 0; i < kOutline.size(); ++i) {
    Vec2 m;
    for (const FaceKey& k : face.keys) {
      m.x += k.points[std::size_t(kOutline[i])].x;
      m.y += k.points[std::size_t(kOutline[i])].y;
    }
    h.outline[i] = {m.x / float(face.keys.size()), m.y / float(face.keys.size())};
  }
  const Vec2 forehead = h.outline[0], chin = h.outline[4];
  const Vec2 jaw_r = h.outline[3], jaw_l = h.outline[5];
  h.height = chin.y - forehead.y;
  if (!(h.height > 0) || !(jaw_r.x > jaw_l.x)) return std::nullopt;
  const float neck_half = kNeckHalfWidth * (jaw_r.x - jaw_l.x);
  h.neck = {chin.x - neck_half, std::min(jaw_l.y, jaw_r.y), chin.x + neck_half,
            float(h.image_height) + h.height};
  h.pivot = {chin.x, std::min(chin.y + kPivotBelowChin * h.height, float(h.image_height))};
  h.margin = kMargin * h.height;
  h.band = kBand * h.height;
  // The outline must keep weight 1: the border's fall ends before the nearest outline point.
  float nearest = kBorderBand * h.height;
  for (const Vec2 p : h.outline) nearest = std::min(nearest, 0.9f * border_dist(h, p));
  if (!(nearest > 1.0f)) return std::nullopt;
  h.border_band = nearest;
  return h;
}

float head_weight(const HeadRegion& h, Vec2 p) {
  const float d = std::min(outline_dist(h.outline, p), rect_dist(h.neck, p));
  const float s = 1.0f - smoothstep(h.margin, h.margin + h.band, d);
  return s * smoothstep(0.0f, h.border_band, border_dist(h, p));
}

void set_head_weights(const HeadRegion& head, FaceMesh& mesh) {
  mesh.head_weights.resize(mesh.nodes.size());
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n)
    mesh.head_weights[n] = mesh.locks[n] != kLockNone ? 0.0f : head_weight(head, mesh.nodes[n]);
  // The nodes next to the border stay too: the triangles that reach the border from the mouth
  // grid's ring or the head rings are long slivers (the default face's bottom frame, 27 px
  // high and 120 px long, that a jaw drop already squeezes to 3 % of its area), which a head
  // move of a third of the shift folds. With them still, the fall lies in the finer cells
  // inside. A node whose weight is 1 keeps it (the outline stays rigid).
  std::vector<bool> next_to_border(mesh.nodes.size(), false);
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e)
      if (mesh.locks[t[std::size_t(e)]] != kLockNone)
        for (int o = 0; o < 3; ++o) next_to_border[t[std::size_t(o)]] = true;
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n)
    if (next_to_border[n] && mesh.head_weights[n] < 1.0f) mesh.head_weights[n] = 0.0f;
  mesh.head_pivot = head.pivot;
  mesh.head_height = head.height;
}

void apply_head(const HeadTransform& t, std::span<const float> weights,
                std::span<const std::int16_t> in, std::span<std::int16_t> out) {
  const std::size_t n = std::min({weights.size(), in.size() / 2, out.size() / 2});
  const float bx = t.bx * kQ4One, by = t.by * kQ4One;  // b in Q12.4
  for (std::size_t i = 0; i < n; ++i) {
    const float x = in[2 * i], y = in[2 * i + 1], w = weights[i];
    const float qx = t.m00 * x + t.m01 * y + bx, qy = t.m10 * x + t.m11 * y + by;
    const float vx = std::round(x + w * (qx - x)), vy = std::round(y + w * (qy - y));
    out[2 * i] = static_cast<std::int16_t>(std::clamp(vx, -32768.0f, 32767.0f));
    out[2 * i + 1] = static_cast<std::int16_t>(std::clamp(vy, -32768.0f, 32767.0f));
  }
}

}  // namespace talkface::core
