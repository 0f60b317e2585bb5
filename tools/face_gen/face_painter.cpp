#include "face_painter.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <utility>

#include "canvas.hpp"

namespace talkface::tools::face_gen {
namespace {

constexpr float kDesign = 512.f;  // the layout below is in pixels of a key 512 high, face-local x
                                  // 0..512 centred in the image however wide it is
constexpr float kPi = 3.14159265f;

// Layout (design pixels, face-local: before the head pose).
constexpr float kCx = 256;
constexpr P2 kPivot{256, 430};           // head roll centre: top of the neck, under the chin
constexpr P2 kCranium{256, 228}, kCraniumR{112, 140};
constexpr float kMouthY = 356;           // rest line of the lips
constexpr float kEyeY = 236, kEyeDx = 45, kEyeHalfW = 22.5f;
constexpr P2 kFaceWindow{256, 270}, kFaceWindowR{101, 154};  // hairline = top of this ellipse

// Palette.
const Rgb kSkin = hex(0xe2b195);
const Rgb kSkinShadow = hex(0xa66b5a);
const Rgb kHair = hex(0x3b2619);
const Rgb kLipUpper = hex(0xa8585a);
const Rgb kLipLower = hex(0xbd6a68);
const Rgb kMouthIn = hex(0x6a2126);
const Rgb kMouthDeep = hex(0x2a080b);
const Rgb kTeeth = hex(0xf0ebe0);
const Rgb kTongue = hex(0xc0575d);

/// Draws in face-local design coordinates through the head pose, into the supersampled canvas.
class Painter {
 public:
  Painter(Canvas& c, int width, int height, HeadPose pose)
      : c_(c),
        to_design_(kDesign / float(height)),
        to_px_(float(height) / kDesign),
        // Face-local x 0..512 sits in the middle of the image; the background and the shoulders
        // reach out to its sides.
        shift_x_(0.5f * (float(width) * kDesign / float(height) - kDesign)),
        pose_(pose) {
    const float a = pose.roll_deg * kPi / 180.f;
    cos_ = std::cos(a);
    sin_ = std::sin(a);
  }

  /// Face-local design point -> output pixel.
  P2 to_image(P2 q) const {
    const P2 d = q - kPivot;
    const P2 r{d.x * cos_ - d.y * sin_, d.x * sin_ + d.y * cos_};
    return (r + kPivot + P2{pose_.dx + shift_x_, pose_.dy}) * to_px_;
  }
  /// Output pixel -> face-local design point.
  P2 to_local(P2 p) const {
    const P2 d = p * to_design_ - P2{pose_.dx + shift_x_, pose_.dy} - kPivot;
    return P2{d.x * cos_ + d.y * sin_, -d.x * sin_ + d.y * cos_} + kPivot;
  }

  /// Hard edge at design distance d (anti-aliased over one sample).
  float hard(float d) const { return c_.edge(d * to_px_); }
  static float soft(float d, float feather) { return smoothstep(feather, -feather, d); }

  /// Paints a face-local layer; `box` bounds it in local design coordinates.
  template <class Cov, class Col>
  void local(Box box, Cov&& cov, Col&& col) {
    Box w{1e9f, 1e9f, -1e9f, -1e9f};
    for (P2 corner : {P2{box.x0, box.y0}, P2{box.x1, box.y0}, P2{box.x0, box.y1}, P2{box.x1, box.y1}}) {
      const P2 p = to_image(corner);
      w = {std::min(w.x0, p.x), std::min(w.y0, p.y), std::max(w.x1, p.x), std::max(w.y1, p.y)};
    }
    w = {w.x0 - 2, w.y0 - 2, w.x1 + 2, w.y1 + 2};
    c_.paint(w, [&](P2 p) { return cov(to_local(p)); }, [&](P2 p) { return col(to_local(p)); });
  }
  /// Paints a layer that does not move with the head (background, shoulders), in design
  /// coordinates with the face's x (so x < 0 and x > 512 on an image wider than high).
  template <class Cov, class Col>
  void world(Cov&& cov, Col&& col) {
    c_.paint({0, 0, float(c_.width()), float(c_.height())}, [&](P2 p) { return cov(to_world(p)); },
             [&](P2 p) { return col(to_world(p)); });
  }
  P2 to_world(P2 p) const { return p * to_design_ - P2{shift_x_, 0}; }
  /// Darkens (k < 1) or lightens (k > 1) what is there... approximated by painting a tint of
  /// the skin: soft shading on the face.
  template <class Cov>
  void shade(Box box, Cov&& cov, Rgb tint) {
    local(box, cov, [&](P2) { return tint; });
  }

 private:
  Canvas& c_;
  float to_design_, to_px_;
  float shift_x_;  ///< design pixels left of face-local x = 0
  HeadPose pose_;
  float cos_ = 1, sin_ = 0;
};

/// Fine skin texture, pores and blotches, as a factor near 1: value noise at two scales on a
/// deterministic lattice. Without it the shaded skin is too smooth for an optical-flow tracker
/// (make-face's round trip, docs/make-face.md, Tracking). It is taken where the rest face has the
/// point of skin (skin_texture's `rest`, from jaw_unmap), so below the mouth it rides on the jaw.
float lattice(int x, int y) {
  std::uint32_t h = std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u;
  h = (h ^ (h >> 13)) * 0x5bd1e995u;
  return float((h ^ (h >> 15)) & 0xffffu) / 65535.f;
}
float value_noise(P2 q) {
  const float fx = std::floor(q.x), fy = std::floor(q.y);
  const int x = int(fx), y = int(fy);
  const float tx = smoothstep(0, 1, q.x - fx), ty = smoothstep(0, 1, q.y - fy);
  const float a = lattice(x, y) + (lattice(x + 1, y) - lattice(x, y)) * tx;
  const float b = lattice(x, y + 1) + (lattice(x + 1, y + 1) - lattice(x, y + 1)) * tx;
  return a + (b - a) * ty;
}
/// The jaw's opening as a map of face-local points, `rest` to open: the jaw's ellipse (sd_head)
/// stretched from its rest shape to its open one, wholly below the mouth's corners and not at
/// all above the cheeks. The skin below the mouth, its outline included, is carried by it, as a
/// real jaw carries its skin: a point of the outline stays on the outline, so the jaw's feature
/// points are points of the skin that a tracker can follow (make-face, docs/make-face.md).
/// The jaw's ellipse, dropped by `jaw` design pixels: the outline's lower half (sd_head) and
/// the stretch that carries the skin.
struct JawEllipse {
  P2 centre, radii;
};
JawEllipse jaw_ellipse(float jaw) {
  return {{kCx, 330 + 0.5f * jaw}, {99 - 0.1f * jaw, 98 + 0.5f * jaw}};
}
float jaw_weight(float rest_y) { return smoothstep(kMouthY - 16.f, kMouthY + 20.f, rest_y); }
P2 jaw_stretch(P2 rest, float jaw) {
  const JawEllipse r = jaw_ellipse(0), e = jaw_ellipse(jaw);
  return {e.centre.x + (rest.x - r.centre.x) * e.radii.x / r.radii.x,
          e.centre.y + (rest.y - r.centre.y) * e.radii.y / r.radii.y};
}
P2 jaw_map(P2 rest, float jaw) { return rest + (jaw_stretch(rest, jaw) - rest) * jaw_weight(rest.y); }
/// Its inverse, by fixed-point iteration (the map moves a point by at most a few tens of pixels,
/// smoothly, so a handful of steps converge far below a pixel).
P2 jaw_unmap(P2 q, float jaw) {
  P2 rest = q;
  for (int i = 0; i < 8; ++i) rest = q - (jaw_map(rest, jaw) - rest);
  return rest;
}

/// `rest`: where the rest face has this point of skin (jaw_unmap of the face-local point).
float skin_texture(P2 rest) {
  return 1.f + 0.08f * (value_noise(rest * (1 / 2.5f)) - 0.5f) +
         0.03f * (value_noise(rest * (1 / 7.f)) - 0.5f);
}

/// The head outline: cranium and jaw blended; the jaw drops with the mouth.
float sd_head(P2 q, float jaw) {
  const float cranium = sd_ellipse(q, kCranium, kCraniumR);
  const JawEllipse e = jaw_ellipse(jaw);
  const float jaw_sd = sd_ellipse(q, e.centre, e.radii);
  return smin(cranium, jaw_sd, 40);
}

P2 gradient(const std::function<float(P2)>& f, P2 q) {
  const float e = 0.5f;
  P2 g{f({q.x + e, q.y}) - f({q.x - e, q.y}), f({q.x, q.y + e}) - f({q.x, q.y - e})};
  const float l = length(g);
  return l > 1e-6f ? g * (1.f / l) : P2{0, 0};
}

/// Where a ray from `from` in direction `dir` leaves the shape f (f < 0 inside), by bisection.
P2 boundary(const std::function<float(P2)>& f, P2 from, P2 dir, float max_t) {
  float lo = 0, hi = max_t;
  for (int i = 0; i < 60; ++i) {
    const float mid = 0.5f * (lo + hi);
    (f(from + dir * mid) < 0 ? lo : hi) = mid;
  }
  return from + dir * (0.5f * (lo + hi));
}

/// Signed distance to the band between curves top(u) <= v <= bottom(u) for |u| < half_w,
/// divided by the curves' slopes so that it is a distance, not a height.
template <class Top, class Bottom>
float sd_band(float u, float v, float half_w, Top&& top, Bottom&& bottom) {
  const float e = 0.25f;
  const float t = top(u), b = bottom(u);
  const float st = (top(u + e) - top(u - e)) / (2 * e), sb = (bottom(u + e) - bottom(u - e)) / (2 * e);
  const float d = std::max((t - v) / std::sqrt(1 + st * st), (v - b) / std::sqrt(1 + sb * sb));
  return std::max(d, std::abs(u) - half_w);
}

void paint_background(Painter& pt) {
  pt.world([](P2) { return 1.f; },
           [](P2 q) {
             const float t = q.y / kDesign;
             const float vignette = 1.f - 0.25f * smoothstep(150, 380, length(q - P2{256, 230}));
             return mix(hex(0x8fa3b5), hex(0x4e5d6e), t) * vignette;
           });
}

void paint_hair_back(Painter& pt) {
  pt.local({120, 50, 392, 345},
           [&](P2 q) {
             const float d = std::max(sd_ellipse(q, {256, 212}, {134, 150}), q.y - 318);
             return pt.hard(d);
           },
           [](P2 q) { return kHair * (0.75f + 0.1f * std::sin(q.x * 0.9f + q.y * 0.05f)); });
}

void paint_neck(Painter& pt, float jaw) {
  pt.local({190, 320, 322, 540},
           [&](P2 q) {
             const float d = std::max(std::abs(q.x - kCx) - 50.f - 0.06f * std::max(0.f, q.y - 440), 320 - q.y);
             return pt.hard(d);
           },
           [&](P2 q) {
             // In the shadow of the jaw near the chin, rounder (darker) at its sides.
             const float below = sd_head(q, jaw);
             const float shadow = 1.f - smoothstep(0, 30, below);
             const float side = smoothstep(25, 50, std::abs(q.x - kCx));
             Rgb c = mix(kSkin * 0.9f, kSkinShadow, 0.55f * shadow + 0.3f * side);
             return c * skin_texture(jaw_unmap(q + P2{0, 200}, 0));
           });
}

/// The shirt over the shoulders: below a line that leaves the neck gently (the trapezius) and
/// turns down over the shoulders, which reach out past where a square key would end. Signed
/// distance (divided by the slope, as sd_band does).
float sd_shoulders(P2 q) {
  auto top = [](float u) { return 453.f + 0.12f * u + 30.f * smoothstep(180, 360, u); };
  const float u = std::abs(q.x - kCx), e = 0.25f;
  const float slope = (top(u + e) - top(u - e)) / (2 * e);
  return (top(u) - q.y) / std::sqrt(1 + slope * slope);
}

void paint_shirt(Painter& pt) {
  pt.world(
      [&](P2 q) {
        const float neckline = sd_ellipse(q, {256, 452}, {66, 40});
        return pt.hard(std::max(sd_shoulders(q), -neckline));
      },
      [](P2 q) {
        const float light = 1.f - 0.3f * smoothstep(60, 330, std::abs(q.x - 236));
        const float fold = 0.04f * std::sin(q.x * 0.08f);
        return hex(0x2f5d6b) * (light + fold);
      });
  // Collar edge: a thin darker band along the neckline.
  pt.world(
      [&](P2 q) {
        const float ring = std::abs(sd_ellipse(q, {256, 452}, {70, 44})) - 3.f;
        return pt.hard(std::max(ring, sd_shoulders(q))) * 0.8f;
      },
      [](P2) { return hex(0x20404b); });
}

void paint_ears(Painter& pt, float jaw) {
  for (float side : {-1.f, 1.f}) {
    const P2 c{kCx + side * 110, 262};
    pt.local({c.x - 20, c.y - 36, c.x + 20, c.y + 36},
             [&](P2 q) { return pt.hard(sd_ellipse(q, c, {14, 31})); },
             [&](P2 q) {
               const float inner = 1.f - smoothstep(-9, -2, sd_ellipse(q, c + P2{side * 2, 0}, {8, 22}));
               return mix(kSkin * 0.93f, kSkinShadow, 0.25f + 0.35f * inner);
             });
  }
  (void)jaw;
}

void paint_head(Painter& pt, float jaw) {
  auto f = [jaw](P2 q) { return sd_head(q, jaw); };
  pt.local({130, 80, 382, 440 + jaw},
           [&](P2 q) { return pt.hard(f(q)); },
           [&](P2 q) {
             // A pseudo-normal from the outline: facing the viewer inside, turning outwards
             // towards the edge; lit from the upper left and the front.
             // Shaded where the rest face has this point of skin: the jaw carries its light
             // and shade with it, as a jaw that turns a little does.
             const P2 r = jaw_unmap(q, jaw);
             auto rest_head = [](P2 x) { return sd_head(x, 0); };
             const float d = rest_head(r);
             const P2 g = gradient(rest_head, r);
             const float in = clamp01(-d / 70.f);
             const float nz = std::sqrt(in * (2 - in));
             const float nxy = std::sqrt(std::max(0.f, 1 - nz * nz));
             const float nx = g.x * nxy, ny = g.y * nxy;
             const float diffuse = std::max(0.f, -0.45f * nx - 0.35f * ny + 0.82f * nz);
             const float light = 0.62f + 0.42f * diffuse;
             return mix(kSkinShadow, kSkin, clamp01(light)) * (0.92f + 0.1f * light) * skin_texture(r);
           });
}

void paint_cheeks_and_sockets(Painter& pt) {
  for (float side : {-1.f, 1.f}) {
    const P2 cheek{kCx + side * 62, 318};
    pt.shade({cheek.x - 40, cheek.y - 30, cheek.x + 40, cheek.y + 30},
             [&](P2 q) { return 0.16f * Painter::soft(sd_ellipse(q, cheek, {24, 14}), 14); }, hex(0xd98272));
    const P2 socket{kCx + side * kEyeDx, kEyeY - 5};
    pt.shade({socket.x - 45, socket.y - 30, socket.x + 45, socket.y + 30},
             [&](P2 q) { return 0.28f * Painter::soft(sd_ellipse(q, socket, {26, 13}), 10); }, kSkinShadow);
  }
}

void paint_eye(Painter& pt, float side, bool closed) {
  const float ex = kCx + side * kEyeDx, ey = kEyeY;
  // u grows towards the outer corner on both sides, so the shapes mirror.
  auto up = [](float u) {
    const float t = std::clamp(u / kEyeHalfW, -1.f, 1.f);
    return -10.5f * std::pow(1 - t * t, 0.85f) * (1 + 0.12f * t) + 1.5f * t;
  };
  auto lo = [](float u) {
    const float t = std::clamp(u / kEyeHalfW, -1.f, 1.f);
    return 6.5f * std::pow(1 - t * t, 0.9f) * (1 - 0.1f * t) + 1.5f * t;
  };
  auto uv = [=](P2 q) { return P2{(q.x - ex) * side, q.y - ey}; };
  auto eye_sd = [=](P2 q) {
    const P2 e = uv(q);
    return sd_band(e.x, e.y, kEyeHalfW, up, lo);
  };
  const Box box{ex - 32, ey - 22, ex + 32, ey + 18};
  if (!closed) {
    pt.local(box, [&](P2 q) { return pt.hard(eye_sd(q)); },
             [&](P2 q) {
               const P2 e = uv(q);
               const float lid_shadow = 1.f - smoothstep(0, 6, e.y - up(e.x));
               const float corner = smoothstep(10, 21, std::abs(e.x));
               return hex(0xf2ebe6) * (1.f - 0.3f * lid_shadow - 0.18f * corner);
             });
    const P2 iris{ex + side * 1.0f, ey - 1.0f};
    pt.local(box, [&](P2 q) { return pt.hard(std::max(sd_circle(q, iris, 10.8f), eye_sd(q))); },
             [&](P2 q) {
               const P2 d = q - iris;
               const float r = length(d) / 10.8f;
               const float ang = std::atan2(d.y, d.x);
               const float streak = 0.08f * std::sin(ang * 23.f) + 0.05f * std::sin(ang * 41.f + 1.f);
               Rgb c = mix(hex(0x7a5a30), hex(0x3f2a16), smoothstep(0.3f, 1.0f, r)) * (1.f + streak);
               c = mix(c, hex(0x1d130b), smoothstep(0.82f, 1.0f, r));
               const P2 e = uv(q);
               const float lid_shadow = 1.f - smoothstep(0, 7, e.y - up(e.x));
               return c * (1.f - 0.45f * lid_shadow);
             });
    pt.local(box, [&](P2 q) { return pt.hard(std::max(sd_circle(q, iris, 4.4f), eye_sd(q))); },
             [](P2) { return hex(0x0b0706); });
    const P2 glint = iris + P2{-3.2f, -3.4f};
    pt.local(box, [&](P2 q) { return pt.hard(std::max(sd_circle(q, glint, 2.1f), eye_sd(q))); },
             [](P2) { return hex(0xffffff); });
    pt.local(box, [&](P2 q) { return 0.5f * pt.hard(std::max(sd_circle(q, iris + P2{3.5f, 3.f}, 1.f), eye_sd(q))); },
             [](P2) { return hex(0xffffff); });
    // Upper lid line with lashes thickening towards the outer corner, and a faint lower lid.
    pt.local(box,
             [&](P2 q) {
               const P2 e = uv(q);
               const float t = clamp01((e.x + kEyeHalfW) / (2 * kEyeHalfW));
               const float thick = 1.1f + 1.4f * t;
               return pt.hard(std::max(std::abs(e.y - up(e.x) + 0.6f) - thick, std::abs(e.x) - kEyeHalfW - 1.5f * t));
             },
             [](P2) { return hex(0x1e120d); });
    pt.local(box,
             [&](P2 q) {
               const P2 e = uv(q);
               return 0.35f * pt.hard(std::max(std::abs(e.y - lo(e.x) - 0.6f) - 0.7f, std::abs(e.x) - kEyeHalfW));
             },
             [](P2) { return kSkinShadow * 0.8f; });
  } else {
    // Closed: the lid covers the eye; the lash line hangs in a downward arc.
    pt.local(box, [&](P2 q) { return pt.hard(eye_sd(q) - 1.f); },
             [&](P2 q) {
               const P2 e = uv(q);
               return mix(kSkin * 0.92f, kSkinShadow, 0.25f + 0.2f * smoothstep(-6, 4, e.y));
             });
    auto closed_line = [](float u) {
      const float t = std::clamp(u / kEyeHalfW, -1.f, 1.f);
      return 3.5f * (1 - t * t) + 1.5f * t;
    };
    pt.local(box,
             [&](P2 q) {
               const P2 e = uv(q);
               const float t = clamp01((e.x + kEyeHalfW) / (2 * kEyeHalfW));
               return pt.hard(std::max(std::abs(e.y - closed_line(e.x)) - (0.9f + 1.2f * t), std::abs(e.x) - kEyeHalfW));
             },
             [](P2) { return hex(0x24160f); });
  }
  // Lid crease above the eye.
  pt.local(box,
           [&](P2 q) {
             const P2 e = uv(q);
             const float crease = up(e.x * 0.95f) * 1.25f - 3.5f;
             return 0.3f * Painter::soft(std::max(std::abs(e.y - crease) - 0.6f, std::abs(e.x) - kEyeHalfW + 2), 1.2f);
           },
           [](P2) { return kSkinShadow; });
}

void paint_brow(Painter& pt, float side) {
  // A tapering stroke from the inner end to the outer, arched.
  std::array<P2, 17> pts{};
  std::array<float, 17> rad{};
  for (int i = 0; i < 17; ++i) {
    const float s = float(i) / 16.f;
    pts[std::size_t(i)] = {kCx + side * (20 + 52 * s), 211 - 8.5f * std::sin(kPi * std::min(1.f, s * 1.15f)) + 3 * s};
    rad[std::size_t(i)] = 3.6f * (1 - s) + 1.3f * s;
  }
  pt.local({kCx + side * 10 - 70, 190, kCx + side * 10 + 70, 225},
           [&](P2 q) {
             float d = 1e9f;
             for (std::size_t i = 0; i + 1 < pts.size(); ++i)
               d = std::min(d, sd_capsule(q, pts[i], pts[i + 1], 0.5f * (rad[i] + rad[i + 1])));
             const float hairs = 0.85f + 0.15f * std::sin(q.x * 2.1f + q.y * 1.3f);
             return Painter::soft(d, 0.8f) * hairs;
           },
           [](P2) { return hex(0x3a2518); });
}

void paint_nose(Painter& pt) {
  auto shade = [&](auto sd, float amount, float feather, Rgb tint, Box b) {
    pt.shade(b, [&](P2 q) { return amount * Painter::soft(sd(q), feather); }, tint);
  };
  // Bridge in shadow on the right (light comes from the upper left), highlight on the left.
  shade([](P2 q) { return sd_capsule(q, {268, 250}, {272, 296}, 3.f); }, 0.22f, 7, kSkinShadow, {250, 235, 290, 310});
  shade([](P2 q) { return sd_capsule(q, {251, 252}, {252, 292}, 2.f); }, 0.18f, 5, hex(0xf3cdb6), {235, 240, 265, 305});
  // Tip highlight, wing creases, the shadow under the nose, nostrils.
  shade([](P2 q) { return sd_ellipse(q, {255, 302}, {7, 5}); }, 0.3f, 5, hex(0xf6d6c2), {240, 290, 270, 315});
  for (float side : {-1.f, 1.f}) {
    const P2 wing{kCx + side * 17, 309};
    shade([=](P2 q) { return std::abs(sd_ellipse(q, wing, {8.5f, 7.5f})) - 0.6f + 6.f * smoothstep(309, 317, q.y) + 4.f * smoothstep(-2, -8, side * (q.x - wing.x)); },
          0.3f, 2.2f, kSkinShadow, {wing.x - 14, wing.y - 14, wing.x + 14, wing.y + 14});
    shade([=](P2 q) { return sd_ellipse(q, wing + P2{side * 1.f, -1.f}, {5, 4}); }, 0.2f, 4, hex(0xf0c3aa),
          {wing.x - 12, wing.y - 12, wing.x + 12, wing.y + 12});
  }
  shade([](P2 q) { return sd_ellipse(q, {256, 320}, {18, 4}); }, 0.35f, 4, kSkinShadow, {230, 310, 282, 330});
  for (float side : {-1.f, 1.f}) {
    const P2 n{kCx + side * 9, 315};
    pt.local({n.x - 9, n.y - 6, n.x + 9, n.y + 6}, [&](P2 q) { return 0.9f * Painter::soft(sd_ellipse(q, n, {5.2f, 2.6f}), 0.9f); },
             [](P2) { return hex(0x4a2520); });
  }
}

void paint_mouth(Painter& pt, const MouthShape& m) {
  const MouthCurves mc(m);
  const float w = mc.half_width(), wi = mc.inner_half_width();
  auto mu = [](P2 q) { return P2{q.x - kCx, q.y - kMouthY}; };
  const Box box{kCx - w - 14, kMouthY - 40, kCx + w + 14, kMouthY + m.jaw + 40};
  auto upper_inner = [&](float u) { return mc.upper_inner(u); };
  auto lower_inner = [&](float u) { return mc.lower_inner(u); };
  auto open_sd = [&](P2 q) {
    const P2 p = mu(q);
    return sd_band(p.x, p.y, wi, upper_inner, lower_inner);
  };
  const float open = m.lip_up + m.jaw + m.lower_show;

  // Around the mouth: philtrum, nasolabial folds, corners, the shadow under the lower lip.
  pt.shade({240, 318, 272, kMouthY}, [&](P2 q) {
    const float groove = std::abs(q.x - kCx) - 3.f;
    return 0.12f * Painter::soft(std::max(groove, std::abs(q.y - 336) - 12.f), 3);
  }, kSkinShadow);
  for (float side : {-1.f, 1.f}) {
    const P2 a{kCx + side * 27, 318}, b{kCx + side * (w + 10), kMouthY + 14 + 0.3f * m.jaw};
    pt.shade({std::min(a.x, b.x) - 12, 305, std::max(a.x, b.x) + 12, b.y + 12},
             [&](P2 q) { return 0.07f * Painter::soft(sd_capsule(q, a, b, 2.f), 6); }, kSkinShadow);
    const P2 corner{kCx + side * w, kMouthY + mc.rest(w)};
    pt.shade({corner.x - 10, corner.y - 10, corner.x + 10, corner.y + 10},
             [&](P2 q) { return 0.4f * Painter::soft(sd_circle(q, corner, 1.5f), 3); }, kSkinShadow * 0.8f);
  }
  const float lip_bottom = kMouthY + mc.lower_outer(0);
  pt.shade({kCx - w, lip_bottom - 6, kCx + w, lip_bottom + 16},
           [&](P2 q) { return (0.3f + 0.15f * m.round) * Painter::soft(sd_ellipse(q, {kCx, lip_bottom + 4}, {w * 0.55f, 3.5f}), 5); },
           kSkinShadow);

  // Inside the mouth, darker away from the lips.
  pt.local(box, [&](P2 q) { return pt.hard(open_sd(q)); },
           [&](P2 q) { return mix(kMouthIn, kMouthDeep, smoothstep(0, 10, -open_sd(q))); });
  if (m.tongue > 0 && !m.tongue_tip) {
    const float top = mc.lower_teeth_top() - m.tongue * open * 0.22f;
    const P2 c{kCx, kMouthY + top + 14};
    pt.local(box, [&](P2 q) { return pt.hard(std::max(sd_ellipse(q, c, {wi * 0.72f, 14}), open_sd(q))); },
             [&](P2 q) {
               const float groove = 1.f - 0.15f * Painter::soft(std::abs(q.x - kCx) - 0.5f, 1.5f);
               return kTongue * (0.7f + 0.3f * smoothstep(c.y - 14, c.y - 6, q.y)) * groove;
             });
  }
  // Teeth: incisors in the middle, narrowing and darkening around the arch towards the corners.
  auto teeth_color = [&](float u, float v, float tooth_w, float edge, bool upper) {
    const float phase = (std::abs(u) + (upper ? 0.f : tooth_w * 0.5f)) / (tooth_w * (1 + std::abs(u) / 80.f));
    const float frac = phase - std::floor(phase);
    const float gap = 1.f - 0.35f * smoothstep(0.08f, 0.f, std::min(frac, 1 - frac));
    const float arch = 1.f - 0.55f * smoothstep(wi * 0.35f, wi * 1.f, std::abs(u));
    const float towards_gum = upper ? smoothstep(edge, edge - 12, v) : smoothstep(edge, edge + 12, v);
    return kTeeth * (arch * gap * (1.f - 0.12f * towards_gum)) * (upper ? 1.f : 0.88f);
  };
  const float lt_top = mc.lower_teeth_top();
  auto lower_teeth_sd = [&](P2 q) {
    const P2 p = mu(q);
    return std::max(lt_top + 0.004f * p.x * p.x - p.y, std::abs(p.x) - wi * 0.85f);
  };
  pt.local(box, [&](P2 q) { return pt.hard(std::max(lower_teeth_sd(q), open_sd(q))); },
           [&](P2 q) {
             const P2 p = mu(q);
             return teeth_color(p.x, p.y, 6.f, lt_top, false);
           });
  auto upper_teeth_sd = [&](P2 q) {
    const P2 p = mu(q);
    const float phase = std::abs(p.x) / 8.5f;
    const float frac = phase - std::floor(phase);
    const float edge = kUpperTeethEdge - 0.004f * p.x * p.x - 0.6f * (2 * frac - 1) * (2 * frac - 1);
    return std::max(p.y - edge, std::abs(p.x) - wi * 0.92f);
  };
  auto paint_upper_teeth = [&](auto clip) {
    pt.local(box, [&](P2 q) { return pt.hard(std::max(upper_teeth_sd(q), clip(q))); },
             [&](P2 q) {
               const P2 p = mu(q);
               return teeth_color(p.x, p.y, 8.5f, kUpperTeethEdge, true);
             });
  };
  if (!m.tuck) paint_upper_teeth(open_sd);

  // Lips: the lower lip fuller and lit, the upper one facing down and darker; faint vertical
  // lines, stronger when the lips are pushed out.
  auto lower_lip_sd = [&](P2 q) {
    const P2 p = mu(q);
    return sd_band(p.x, p.y, w, lower_inner, [&](float u) { return mc.lower_outer(u); });
  };
  auto upper_lip_sd = [&](P2 q) {
    const P2 p = mu(q);
    return sd_band(p.x, p.y, w, [&](float u) { return mc.upper_outer(u); }, upper_inner);
  };
  auto lines = [&](float u) { return 1.f - (0.03f + 0.05f * m.round) * (0.5f + 0.5f * std::sin(u * 1.7f)); };
  // The lips' own grain, in coordinates that follow the lip (across its width, and from its
  // outer to its inner edge), so that it stretches with the lip from key to key.
  auto lip_grain = [&](float u, float t, float seed) {
    return 1.f + 0.12f * (value_noise({u / w * 24.f + seed, t * 5.f}) - 0.5f);
  };
  pt.local(box, [&](P2 q) { return Painter::soft(lower_lip_sd(q), 0.7f); },
           [&](P2 q) {
             const P2 p = mu(q);
             const float mid = 0.5f * (mc.lower_inner(p.x) + mc.lower_outer(p.x));
             const float hl = Painter::soft(sd_ellipse(p, {-3, mid - 1.f}, {w * 0.38f, m.lower_thick * 0.22f}), 3);
             const float edge_dark = smoothstep(-2.5f, 0, lower_lip_sd(q));
             const float across = clamp01((p.y - mc.lower_inner(p.x)) / std::max(1.f, mc.lower_outer(p.x) - mc.lower_inner(p.x)));
             Rgb c = mix(kLipLower, hex(0xe4a09a), 0.5f * hl) * lines(p.x) * lip_grain(p.x, across, 100.f);
             return mix(c, kLipLower * 0.8f, 0.3f * edge_dark * smoothstep(mid, mc.lower_outer(p.x), p.y));
           });
  if (m.tuck) {
    // F/V: the upper teeth rest on the lower lip.
    paint_upper_teeth([&](P2 q) {
      const P2 p = mu(q);
      return std::max(upper_inner(p.x) - p.y, std::abs(p.x) - wi * 0.85f);
    });
  }
  pt.local(box, [&](P2 q) { return Painter::soft(upper_lip_sd(q), 0.7f); },
           [&](P2 q) {
             const P2 p = mu(q);
             const float t = clamp01((p.y - mc.upper_outer(p.x)) / std::max(1.f, mc.upper_inner(p.x) - mc.upper_outer(p.x)));
             const float bow_light = 0.12f * Painter::soft(std::abs(p.y - mc.upper_outer(p.x)) - 0.8f, 1.f);
             return (mix(kLipUpper * 1.08f, kLipUpper * 0.78f, t) + hex(0xffffff) * bow_light) * lines(p.x) *
                    lip_grain(p.x, t, 0.f);
           });
  if (m.tongue_tip) {
    // TH/DH: the tip of the tongue between the teeth.
    const P2 c{kCx, kMouthY + 0.5f * (kUpperTeethEdge + lt_top) + 1.5f};
    pt.local(box, [&](P2 q) { return pt.hard(std::max(sd_ellipse(q, c, {wi * 0.42f, 4.8f}), open_sd(q))); },
             [&](P2 q) {
               const float hl = Painter::soft(sd_ellipse(q, c + P2{-3, -1.5f}, {wi * 0.2f, 1.5f}), 2);
               return mix(kTongue * 1.1f, hex(0xe89a9a), 0.5f * hl);
             });
  }
  // Chin: the fold under the lower lip and the chin's highlight move with the jaw.
  const float chin_y = 404 + m.jaw;
  pt.shade({kCx - 40, chin_y - 30, kCx + 40, chin_y + 20},
           [&](P2 q) { return 0.14f * Painter::soft(sd_ellipse(q, {kCx - 3, chin_y}, {18, 10}), 8); }, hex(0xf3cdb6));
}

void paint_hair_front(Painter& pt, float jaw) {
  pt.local({130, 60, 382, 300},
           [&](P2 q) {
             const float head = sd_head(q, jaw) - 2.f;
             const float window = sd_ellipse(q, kFaceWindow, kFaceWindowR);
             const float bottom = q.y - 262;
             return Painter::soft(std::max({head, -window, bottom}), 1.2f);
           },
           [](P2 q) {
             // Strands sweep from a parting on the viewer's left; a sheen across the crown.
             const P2 part{220, 70};
             const P2 d = q - part;
             const float ang = std::atan2(d.y, d.x);
             const float strands = 0.82f + 0.1f * std::sin(ang * 70.f) + 0.08f * std::sin(ang * 31.f + length(d) * 0.05f);
             const float sheen = 0.35f * Painter::soft(std::abs(length(q - P2{250, 190}) - 100.f) - 6.f, 14.f) *
                                 smoothstep(230, 120, q.y);
             return kHair * strands + hex(0x8a6a50) * sheen;
           });
}

}  // namespace

PaintedKey paint_key(const KeySpec& spec, int width, int height, int supersample) {
  Canvas canvas(width, height, supersample, {0, 0, 0});
  Painter pt(canvas, width, height, spec.pose);
  const MouthShape& m = spec.mouth;

  paint_background(pt);
  paint_hair_back(pt);
  paint_neck(pt, m.jaw);
  paint_shirt(pt);
  paint_ears(pt, m.jaw);
  paint_head(pt, m.jaw);
  paint_cheeks_and_sockets(pt);
  for (float side : {-1.f, 1.f}) {
    paint_eye(pt, side, spec.eyes_closed);
    paint_brow(pt, side);
  }
  paint_nose(pt);
  paint_mouth(pt, m);
  paint_hair_front(pt, m.jaw);

  PaintedKey out;
  out.image = canvas.resolve();

  // The feature points, where the shapes above put them (face-local design pixels first).
  const MouthCurves mc(m);
  const float w = mc.half_width();
  auto at = [&](core::FeaturePoint fp, P2 q) {
    const P2 p = pt.to_image(q);
    out.points[std::size_t(fp)] = {p.x, p.y};
  };
  using FP = core::FeaturePoint;
  at(FP::MouthLeft, {kCx - w, kMouthY + mc.rest(w)});
  at(FP::MouthRight, {kCx + w, kMouthY + mc.rest(w)});
  at(FP::UpperLipTop, {kCx, kMouthY + mc.upper_outer(0)});
  at(FP::UpperLipBottom, {kCx, kMouthY + mc.upper_inner(0)});
  at(FP::LowerLipTop, {kCx, kMouthY + mc.lower_inner(0)});
  at(FP::LowerLipBottom, {kCx, kMouthY + mc.lower_outer(0)});
  at(FP::LowerLipLeft, {kCx - 0.5f * w, kMouthY + mc.lower_outer(0.5f * w)});
  at(FP::LowerLipRight, {kCx + 0.5f * w, kMouthY + mc.lower_outer(0.5f * w)});
  auto window = [](P2 q) { return sd_ellipse(q, kFaceWindow, kFaceWindowR); };
  auto head = [&](P2 q) { return sd_head(q, m.jaw); };
  at(FP::Forehead, boundary(window, kFaceWindow, {0, -1}, 200));
  at(FP::TempleRight, boundary(window, {kCx, 205}, {1, 0}, 200));
  at(FP::TempleLeft, boundary(window, {kCx, 205}, {-1, 0}, 200));
  at(FP::CheekRight, boundary(head, {kCx, 300}, {1, 0}, 200));
  at(FP::CheekLeft, boundary(head, {kCx, 300}, {-1, 0}, 200));
  // The jaw's points are points of its skin: where the rest face has them at the height of 382,
  // carried by the jaw's opening, and put back on the outline along the ray from the jaw's
  // centre (the ellipse's stretch keeps them on it but for the blend with the cranium).
  auto rest_head = [](P2 q) { return sd_head(q, 0); };
  const P2 centre = jaw_ellipse(m.jaw).centre;
  for (const auto& [fp, side] : {std::pair{FP::JawRight, 1.f}, std::pair{FP::JawLeft, -1.f}}) {
    const P2 moved = jaw_map(boundary(rest_head, {kCx, 382}, {side, 0}, 200), m.jaw);
    const P2 d = moved - centre;
    at(fp, boundary(head, centre, d * (1 / length(d)), 200));
  }
  at(FP::Chin, boundary(head, {kCx, 380}, {0, 1}, 200));
  at(FP::NoseTip, {kCx, 304});
  return out;
}

}  // namespace talkface::tools::face_gen
