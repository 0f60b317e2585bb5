// The point tracker on a textured synthetic image moved by known sub-pixel motions: followed
// within 0.2 px, an occluded point flagged and placed from its neighbours (lost lips by the
// head, under a sliding jaw), a frame of another
// size refused, and forwards then backwards back where it started. Small frames (192x160) so
// that the ASan and qemu runs stay quick.
#include "track/point_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace talkface;
using platform::track::GrayFrame;
using platform::track::PointTracker;
using platform::track::TrackStep;

namespace {

constexpr int kW = 192, kH = 160;
constexpr double kPi = 3.14159265358979323846;
constexpr double kCx = kW / 2.0, kCy = kH / 2.0;

// A band-limited texture: a sum of plane waves of 6-20 px in all directions, so that a frame
// sampled at moved pixel centres is exactly the moved image (no resampling error) and every
// window has gradients in both directions.
struct Texture {
  struct Wave {
    double kx, ky, phase, amp;
  };
  std::vector<Wave> waves;
  explicit Texture(unsigned seed = 7, double shortest = 6, double longest = 20) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 16; ++i) {
      const double ang = kPi * (i + u(rng)) / 16,
                   wavelength = shortest + (longest - shortest) * u(rng);
      waves.push_back({std::cos(ang) * 2 * kPi / wavelength, std::sin(ang) * 2 * kPi / wavelength,
                       2 * kPi * u(rng), 0.5 + 0.5 * u(rng)});
    }
  }
  double at(double x, double y) const {
    double s = 0, norm = 0;
    for (const Wave& w : waves) {
      s += w.amp * std::sin(w.kx * x + w.ky * y + w.phase);
      norm += w.amp;
    }
    return 128 + 100 * s / std::sqrt(norm * 4);
  }
};

// The motion of frame k: a rotation about the image centre and a shift.
struct Motion {
  double angle_deg = 0, dx = 0, dy = 0;
  core::Vec2 apply(core::Vec2 p) const {
    const double a = angle_deg * kPi / 180, c = std::cos(a), s = std::sin(a);
    const double x = p.x - kCx, y = p.y - kCy;
    return {float(c * x - s * y + kCx + dx), float(s * x + c * y + kCy + dy)};
  }
};

struct Patch {
  int x0 = 0, y0 = 0, size = 0;  // a flat grey square painted over the frame (an occluder)
};

GrayFrame render(const Texture& t, const Motion& m, const Patch& patch = {}) {
  GrayFrame f{kW, kH, std::vector<std::uint8_t>(std::size_t(kW) * kH)};
  const double a = -m.angle_deg * kPi / 180, c = std::cos(a), s = std::sin(a);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      // The texture point this pixel centre shows: the motion undone.
      const double px = x + 0.5 - kCx - m.dx, py = y + 0.5 - kCy - m.dy;
      double v = t.at(c * px - s * py + kCx, s * px + c * py + kCy);
      if (x >= patch.x0 && x < patch.x0 + patch.size && y >= patch.y0 && y < patch.y0 + patch.size)
        v = 120;
      f.pixels[std::size_t(y) * kW + std::size_t(x)] =
          std::uint8_t(std::lround(std::clamp(v, 0.0, 255.0)));
    }
  return f;
}

// 17 points spread over the middle of the frame, 28-36 px apart, away from the border.
core::FeaturePoints labels() {
  core::FeaturePoints p{};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int col = int(i % 5), row = int(i / 5);
    p[i] = {float(36 + 30 * col + 3 * (row % 2)), float(34 + 30 * row + 2 * (col % 2))};
  }
  return p;
}

// This grid is no face: the lips' shape (TrackOptions::lip_shape) would place its first
// points from neighbours 30-120 px away, where a tenth of a degree is 0.2 px. They are tracked.
platform::track::TrackOptions grid_options() {
  platform::track::TrackOptions o;
  o.lip_shape = false;
  return o;
}

core::FeaturePoints moved(const core::FeaturePoints& p, const Motion& m) {
  core::FeaturePoints out{};
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = m.apply(p[i]);
  return out;
}

double error(core::Vec2 a, core::Vec2 b) {
  return std::hypot(double(a.x - b.x), double(a.y - b.y));
}

// Rotations stay within the head motion's 2 degrees (docs/motion.md): beyond about 2.2 degrees
// the refinement against the unrotated labelled frame (translation-only LK) starts to pull the
// points by 0.2 px and more.
struct MotionCase {
  const char* name;
  int frames;
  Motion per_frame;  // frame k moves by k times this
};

class PointTrackerMotion : public ::testing::TestWithParam<MotionCase> {};

TEST_P(PointTrackerMotion, FollowsWithinAFifthOfAPixel) {
  const MotionCase& c = GetParam();
  const Texture tex;
  const core::FeaturePoints start = labels();
  PointTracker tracker(render(tex, {}), start, grid_options());
  double worst = 0;
  for (int k = 1; k <= c.frames; ++k) {
    const Motion m{c.per_frame.angle_deg * k, c.per_frame.dx * k, c.per_frame.dy * k};
    auto step = tracker.step(render(tex, m));
    ASSERT_TRUE(step.ok()) << step.error().message;
    EXPECT_EQ(step.value().reestimated, 0u) << "frame " << k;
    const core::FeaturePoints truth = moved(start, m);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double e = error(step.value().points[i], truth[i]);
      worst = std::max(worst, e);
      EXPECT_LT(e, 0.2) << "frame " << k << " point " << i;
    }
  }
  RecordProperty("worst_px", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Motions, PointTrackerMotion,
                         ::testing::Values(MotionCase{"shift", 40, {0, 0.37, -0.23}},
                                           MotionCase{"rotation", 40, {0.05, 0, 0}},
                                           MotionCase{
                                               "rotation_and_shift", 60, {-0.033, -0.21, 0.13}}),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(PointTracker, OccludedPointIsFlaggedAndPlacedFromItsNeighbours) {
  const Texture tex;
  const core::FeaturePoints start = labels();
  const std::size_t hidden = 7;  // an inner point: neighbours on every side
  // This grid is no face: its "outline" points are followed where they are, so that the
  // patch stays clear of every other point's window.
  platform::track::TrackOptions at_the_points = grid_options();
  at_the_points.outline_inset_px = 0;
  PointTracker tracker(render(tex, {}), start, at_the_points);
  const Motion per{0.06, 0.3, 0.2};
  // A still grey square over where the point is in frames 10-20, clear of its neighbours'
  // windows.
  const core::Vec2 at = moved(start, {per.angle_deg * 15, per.dx * 15, per.dy * 15})[hidden];
  const Patch patch{int(at.x) - 14, int(at.y) - 14, 28};
  for (int k = 1; k <= 30; ++k) {
    const Motion m{per.angle_deg * k, per.dx * k, per.dy * k};
    const bool occluded = k >= 10 && k <= 20;
    auto step = tracker.step(render(tex, m, occluded ? patch : Patch{}));
    ASSERT_TRUE(step.ok()) << step.error().message;
    const core::FeaturePoints truth = moved(start, m);
    const TrackStep& s = step.value();
    if (occluded) {
      EXPECT_EQ(s.reestimated, 1u << hidden) << "frame " << k;
      EXPECT_LT(error(s.points[hidden], truth[hidden]), 1.0) << "frame " << k;
    } else {
      EXPECT_LT(error(s.points[hidden], truth[hidden]), k < 10 ? 0.2 : 1.0) << "frame " << k;
    }
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (i == hidden) continue;
      EXPECT_LT(error(s.points[i], truth[i]), 0.2) << "frame " << k << " point " << i;
    }
  }
  // Uncovered again, it is followed (and anchored to the labelled frame) as before.
  EXPECT_LT(error(tracker.points()[hidden],
                  moved(start, {per.angle_deg * 30, per.dx * 30, per.dy * 30})[hidden]),
            0.2);
}

// A face-shaped layout of the 17 points in a larger frame (256x240) whose lower part, a jaw
// below a line between the lips, slides down as a mouth opens while the whole head turns and
// moves; the band the jaw leaves is a dark mouth. The top of the upper lip and the bottom of the
// lower lip are covered in the middle frames. A lost top of the upper lip must go as the head
// went, not with its nearest neighbours, one of which the jaw takes down; a lost lower lip's
// bottom as the head went and as far again as the chin went against the head. (This jaw slides
// without turning, so the jaws' own rule, the fallback, would place that one as well: the case
// holds the rule to the truth, it does not tell the two apart.)
TEST(PointTracker, LostLipsGoByTheHeadNotByTheirNeighbours) {
  using FP = core::FeaturePoint;
  constexpr int kFw = 256, kFh = 240;
  const double kFcx = kFw / 2.0, kFcy = kFh / 2.0, kJawLine = 152, kJawPerFrame = 0.5;
  // Waves of 12-32 px: this frame is large enough for the tracker's 3 pyramid levels (the
  // 192x160 ones get 2), where 6 px waves alias at the top level and lose the points.
  const Texture tex(7, 12, 32);
  const Motion per{0.03, 0.2, 0.1};
  // Frame k: the head's motion about the frame's centre, the jaw k * kJawPerFrame further down.
  auto head = [&](int k) {
    const double a = per.angle_deg * k * kPi / 180;
    return std::array<double, 4>{std::cos(a), std::sin(a), per.dx * k, per.dy * k};
  };
  auto truth_of = [&](core::Vec2 p, bool jaw, int k) {
    const auto [c, sn, dx, dy] = head(k);
    const double x = p.x - kFcx, y = p.y + (jaw ? kJawPerFrame * k : 0) - kFcy;
    return core::Vec2{float(c * x - sn * y + kFcx + dx), float(sn * x + c * y + kFcy + dy)};
  };
  struct Cover {
    core::Vec2 at;
    int half = 0;
  };
  auto frame = [&](int k, const std::vector<Cover>& covers) {
    const auto [c, sn, dx, dy] = head(k);
    GrayFrame f{kFw, kFh, std::vector<std::uint8_t>(std::size_t(kFw) * kFh)};
    for (int y = 0; y < kFh; ++y)
      for (int x = 0; x < kFw; ++x) {
        // The head's motion undone, then the jaw's.
        const double px = x + 0.5 - kFcx - dx, py = y + 0.5 - kFcy - dy;
        const double u = c * px + sn * py + kFcx, v = -sn * px + c * py + kFcy;
        const double open = kJawPerFrame * k;
        double g = v < kJawLine          ? tex.at(u, v)
                   : v < kJawLine + open ? 30.0  // the mouth's inside
                                         : tex.at(u, v - open);
        for (const Cover& cv : covers)
          if (std::abs(x + 0.5 - cv.at.x) < cv.half && std::abs(y + 0.5 - cv.at.y) < cv.half)
            g = 120;
        f.pixels[std::size_t(y) * kFw + std::size_t(x)] =
            std::uint8_t(std::lround(std::clamp(g, 0.0, 255.0)));
      }
    return f;
  };
  core::FeaturePoints start{};
  auto set = [&](FP p, float x, float y) { start[std::size_t(p)] = {x, y}; };
  set(FP::Forehead, 128, 24);
  set(FP::TempleLeft, 50, 50);
  set(FP::TempleRight, 206, 50);
  set(FP::CheekLeft, 36, 110);
  set(FP::CheekRight, 220, 110);
  set(FP::NoseTip, 128, 90);
  set(FP::UpperLipTop, 128, 124);
  set(FP::MouthLeft, 84, 138);
  set(FP::MouthRight, 172, 138);
  set(FP::UpperLipBottom, 128, 144);
  set(FP::LowerLipTop, 128, 166);  // the jaw's, below the line
  set(FP::LowerLipLeft, 98, 180);
  set(FP::LowerLipRight, 158, 180);
  set(FP::LowerLipBottom, 128, 190);
  set(FP::JawLeft, 58, 182);
  set(FP::JawRight, 198, 182);
  set(FP::Chin, 128, 218);
  auto on_jaw = [&](std::size_t i) { return start[i].y > kJawLine; };
  const std::size_t ult = std::size_t(FP::UpperLipTop), llb = std::size_t(FP::LowerLipBottom);
  platform::track::TrackOptions options = grid_options();  // no lips' shape: these are tracked
  options.outline_inset_px = 0;
  PointTracker tracker(frame(0, {}), start, options);
  // Covers still over where each point is at frame 14, through frames 8-20 (it moves 4-8 px).
  const std::vector<Cover> covers = {{truth_of(start[ult], false, 14), 13},
                                     {truth_of(start[llb], true, 14), 9}};
  double worst[2] = {0, 0};
  int lost[2] = {0, 0};
  for (int k = 1; k <= 28; ++k) {
    const bool covered = k >= 8 && k <= 20;
    auto step = tracker.step(frame(k, covered ? covers : std::vector<Cover>{}));
    ASSERT_TRUE(step.ok()) << step.error().message;
    const TrackStep& st = step.value();
    int n = 0;
    for (const std::size_t i : {ult, llb}) {
      const double e = error(st.points[i], truth_of(start[i], on_jaw(i), k));
      if (covered) {
        lost[n] += (st.reestimated >> i) & 1u;
        worst[n] = std::max(worst[n], e);
      }
      EXPECT_LT(e, 1.0) << "frame " << k << " point " << i;
      ++n;
    }
  }
  // Moved as its nearest neighbours, one of them the jaw's, it was 1.4 px off by frame 20.
  EXPECT_LT(worst[0], 0.5) << "the top of the upper lip went with the jaw";
  EXPECT_GE(lost[0], 10)
      << "the cover did not lose the top of the upper lip: the case shows nothing";
  EXPECT_GE(lost[1], 10) << "the cover did not lose the lower lip's bottom: the case shows nothing";
  std::printf(
      "covered, worst: top of the upper lip %.3f px (lost in %d frames), lower lip's bottom "
      "%.3f px (%d)\n",
      worst[0], lost[0], worst[1], lost[1]);
}

// A textured disc (a head) moving over a still textured backdrop, the outline's 8 points on its
// edge, the lips and the nose inside: a window about an edge point is half backdrop, which
// pulls it towards standing still. The stand-ins inside the disc follow it.
TEST(PointTracker, OutlinePointsAreFollowedFromInsideTheFace) {
  const Texture head_texture, backdrop(11);
  constexpr double kRadius = 62;
  const Motion per{0.05, 0.05, 0.3};  // the head turning a little and going down
  const GrayFrame still = render(backdrop, {});
  auto frame = [&](const Motion& m) {
    GrayFrame f = render(head_texture, m);
    const core::Vec2 centre = m.apply({float(kCx), float(kCy)});
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (std::hypot(x + 0.5 - centre.x, y + 0.5 - centre.y) > kRadius)
          f.pixels[std::size_t(y) * kW + std::size_t(x)] =
              still.pixels[std::size_t(y) * kW + std::size_t(x)];
    return f;
  };
  core::FeaturePoints start{};
  for (std::size_t i = 0; i < 8; ++i) {  // the lips: a ring about the middle
    const double a = 2 * kPi * double(i) / 8;
    start[i] = {float(kCx + 22 * std::cos(a)), float(kCy + 16 + 12 * std::sin(a))};
  }
  for (std::size_t i = 8; i < 16; ++i) {  // the outline, clockwise from the top
    const double a = 2 * kPi * double(i - 8) / 8 - kPi / 2;
    start[i] = {float(kCx + kRadius * std::cos(a)), float(kCy + kRadius * std::sin(a))};
  }
  start[16] = {float(kCx), float(kCy - 8)};  // the nose
  auto worst_outline_error = [&](double inset) {
    platform::track::TrackOptions options;
    options.outline_inset_px = inset;
    PointTracker tracker(frame({}), start, options);
    double worst = 0;
    for (int k = 1; k <= 30; ++k) {
      const Motion m{per.angle_deg * k, per.dx * k, per.dy * k};
      auto step = tracker.step(frame(m));
      EXPECT_TRUE(step.ok());
      if (!step.ok()) return 1e9;
      const core::FeaturePoints truth = moved(start, m);
      for (std::size_t i = 8; i < 16; ++i)
        worst = std::max(worst, error(step.value().points[i], truth[i]));
    }
    return worst;
  };
  const double inside = worst_outline_error(platform::track::TrackOptions{}.outline_inset_px);
  const double on_the_edge = worst_outline_error(0);
  EXPECT_LT(inside, 0.3);
  EXPECT_GT(on_the_edge, 3 * inside) << "the edge points alone did as well: the case shows nothing";
  std::printf("outline worst: %.3f px followed inside the face, %.3f px on its edge\n", inside,
              on_the_edge);
}

// A head turning and moving (as in the motion cases) with a mouth whose inside slides down
// through the band between the lips' inner edges, as teeth and tongue do when the jaw opens
// while the lips are still: windows about the inner edges follow the slide, and pass the
// forward-backward check doing so, since it is a motion like any other. Placed by the lips'
// shape from the outer four, they stay on the lips.
TEST(PointTracker, TheLipsShapeKeepsTheInnerLipsOnTheLips) {
  const Texture head, inside(23);
  constexpr double kSlide = 0.6;  // px a frame, down, in the head's own frame
  auto frame = [&](const Motion& m, int k) {
    GrayFrame f{kW, kH, std::vector<std::uint8_t>(std::size_t(kW) * kH)};
    const double a = -m.angle_deg * kPi / 180, c = std::cos(a), s = std::sin(a);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const double px = x + 0.5 - kCx - m.dx, py = y + 0.5 - kCy - m.dy;
        const double hx = c * px - s * py + kCx, hy = s * px + c * py + kCy;  // head's frame
        const bool in_mouth = std::abs(hx - kCx) < 34 && hy > kCy + 15 && hy < kCy + 26;
        const double v = in_mouth ? inside.at(hx, hy - kSlide * k) : head.at(hx, hy);
        f.pixels[std::size_t(y) * kW + std::size_t(x)] =
            std::uint8_t(std::lround(std::clamp(v, 0.0, 255.0)));
      }
    return f;
  };
  core::FeaturePoints start = labels();  // the outline and the nose: the grid's, away from it
  using FP = core::FeaturePoint;
  auto put = [&](FP p, double x, double y) {
    start[std::size_t(p)] = {float(kCx + x), float(kCy + y)};
  };
  put(FP::MouthLeft, -40, 22);
  put(FP::MouthRight, 40, 22);
  put(FP::UpperLipTop, 0, 8);
  put(FP::UpperLipBottom, 0, 17);
  put(FP::LowerLipTop, 0, 24);
  put(FP::LowerLipBottom, 0, 36);
  put(FP::LowerLipLeft, -20, 33);
  put(FP::LowerLipRight, 20, 33);
  for (std::size_t i = 8; i < 16; ++i)  // the grid's far corners and edges, clear of the mouth
    start[i] = {float(12 + 24 * (i - 8)), float(i % 2 ? 14 : kH - 14)};
  start[16] = {float(kCx), float(kCy - 30)};
  const Motion per{0.04, 0.2, -0.1};
  auto worst_inner = [&](bool lip_shape) {
    platform::track::TrackOptions options;
    options.lip_shape = lip_shape;
    options.outline_inset_px = 0;  // no outline here
    PointTracker tracker(frame({}, 0), start, options);
    double worst = 0;
    for (int k = 1; k <= 30; ++k) {
      const Motion m{per.angle_deg * k, per.dx * k, per.dy * k};
      auto step = tracker.step(frame(m, k));
      EXPECT_TRUE(step.ok());
      if (!step.ok()) return 1e9;
      const core::FeaturePoints truth = moved(start, m);
      for (const FP p : {FP::UpperLipBottom, FP::LowerLipTop})
        worst = std::max(worst, error(step.value().points[std::size_t(p)], truth[std::size_t(p)]));
      if (lip_shape) {
        EXPECT_EQ(step.value().reestimated & 0xffu, 0u) << "frame " << k;
        for (std::size_t i = 0; i < 8; ++i)
          EXPECT_LT(error(step.value().points[i], truth[i]), 0.5)
              << "frame " << k << " point " << i;
      }
    }
    return worst;
  };
  const double shaped = worst_inner(true), tracked = worst_inner(false);
  EXPECT_LT(shaped, 0.5);
  EXPECT_GT(tracked, 3.0) << "LK kept the inner lips without the shape: the case shows nothing";
  std::printf("inner lips worst: %.3f px placed by the lips' shape, %.3f px tracked\n", shaped,
              tracked);
}

// The lips' shape alone: the default face's CM mouth as the labels.
core::FeaturePoints cm_mouth() {
  core::FeaturePoints p = labels();
  const float xy[8][2] = {{406.f, 356.f}, {506.f, 356.f}, {456, 347.784f}, {456.f, 355.f},
                          {456, 356.5f},  {456, 367.5f},  {431, 366.059f}, {481, 366.059f}};
  for (std::size_t i = 0; i < 8; ++i) p[i] = {xy[i][0], xy[i][1]};
  return p;
}

TEST(LipShape, MovesWithTheMouthAsOnePiece) {
  // The whole face turned by 10 degrees, scaled by 1.2 and shifted: the placed points are the
  // labelled ones moved alike.
  const core::FeaturePoints was = cm_mouth();
  const double a = 10 * kPi / 180, k = 1.2;
  core::FeaturePoints now{};
  for (std::size_t i = 0; i < now.size(); ++i)
    now[i] = {float(k * (std::cos(a) * was[i].x - std::sin(a) * was[i].y) + 30),
              float(k * (std::sin(a) * was[i].x + std::cos(a) * was[i].y) - 12)};
  core::FeaturePoints given = now;
  for (std::size_t i : {3, 4, 6, 7}) given[i] = {0, 0};  // the placed ones: not read
  const core::FeaturePoints placed = platform::track::place_lips_by_shape(was, k, given);
  for (std::size_t i = 0; i < now.size(); ++i)
    EXPECT_LT(error(placed[i], now[i]), 2e-3) << "point " << i;
}

TEST(LipShape, AnOpenMouthKeepsItsLipsThickness) {
  const core::FeaturePoints was = cm_mouth();
  core::FeaturePoints now = was;
  now[5].y += 24;  // the lower lip's bottom: the jaw drops
  now[0].x += 4;   // the corners come in
  now[1].x -= 4;
  const core::FeaturePoints p = platform::track::place_lips_by_shape(was, 1.0, now);
  EXPECT_NEAR(p[3].y - p[2].y, was[3].y - was[2].y, 1e-3) << "the upper lip's thickness";
  EXPECT_NEAR(p[5].y - p[4].y, was[5].y - was[4].y, 1e-3) << "the lower lip's thickness";
  EXPECT_NEAR(p[4].y, 356.5f + 24, 1e-3);
  // The sides: half way along from their corner to the bottom, 0.875 of the way down.
  EXPECT_NEAR(p[6].x, (410 + 456) / 2.0, 1e-3);
  EXPECT_NEAR(p[7].x, (502 + 456) / 2.0, 1e-3);
  const double down = (366.059 - 356) / (367.5 - 356);
  EXPECT_NEAR(p[6].y, 356 + down * (367.5 + 24 - 356), 1e-3);
}

TEST(LipShape, TheMidLinePointsStayOnTheMidLine) {
  // LK slid the lips' mid-line points along their edges (the aperture problem): they go back to
  // their labelled place along the corners' line, keeping how far across it LK put them.
  const core::FeaturePoints was = cm_mouth();
  core::FeaturePoints now = was;
  now[2] = {was[2].x + 8, was[2].y - 3};
  now[5] = {was[5].x - 9.5f, was[5].y + 5};
  const core::FeaturePoints p = platform::track::place_lips_by_shape(was, 1.0, now);
  EXPECT_NEAR(p[2].x, 456, 1e-3);
  EXPECT_NEAR(p[2].y, was[2].y - 3, 1e-3);
  EXPECT_NEAR(p[5].x, 456, 1e-3);
  EXPECT_NEAR(p[5].y, was[5].y + 5, 1e-3);
}

TEST(LipShape, PressedLipsThinAndNeverCross) {
  // The lips pressed 6 px tighter than when labelled: the thicknesses (7.2 and 11 px) no longer
  // fit. The inner edges keep the labelled gap (1.5 px) and the lips share what is left.
  const core::FeaturePoints was = cm_mouth();
  core::FeaturePoints now = was;
  now[2].y += 3;
  now[5].y -= 3;
  const core::FeaturePoints p = platform::track::place_lips_by_shape(was, 1.0, now);
  EXPECT_NEAR(p[4].y - p[3].y, 1.5, 1e-3) << "the gap between the inner edges";
  const double upper = p[3].y - p[2].y, lower = p[5].y - p[4].y;
  EXPECT_NEAR(upper / lower, 7.216 / 11.0, 1e-3) << "thinned in proportion";
  EXPECT_NEAR(upper + lower + 1.5, now[5].y - now[2].y, 1e-3);
  // Labels whose inner edges touch still get a gap the warp can take (1.5 x 1 px).
  core::FeaturePoints touching = was;
  touching[4].y = touching[3].y;
  const core::FeaturePoints q = platform::track::place_lips_by_shape(touching, 1.0, now);
  EXPECT_NEAR(q[4].y - q[3].y, 1.5, 1e-3);
}

TEST(PointTracker, FrameOfAnotherSizeIsAnErrorNamingBoth) {
  const Texture tex;
  PointTracker tracker(render(tex, {}), labels());
  GrayFrame small{100, 80, std::vector<std::uint8_t>(100 * 80, 0)};
  auto step = tracker.step(small);
  ASSERT_FALSE(step.ok());
  EXPECT_NE(step.error().message.find("100x80"), std::string::npos) << step.error().message;
  EXPECT_NE(step.error().message.find("192x160"), std::string::npos) << step.error().message;
  GrayFrame short_pixels{kW, kH, std::vector<std::uint8_t>(10, 0)};
  auto bad = tracker.step(short_pixels);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("10 bytes"), std::string::npos) << bad.error().message;
}

TEST(PointTracker, EmptyLabelledFrameAndBadOptionsAreErrors) {
  const Texture tex;
  PointTracker empty(GrayFrame{}, labels());
  auto step = empty.step(render(tex, {}));
  ASSERT_FALSE(step.ok());
  EXPECT_NE(step.error().message.find("labelled frame is empty"), std::string::npos)
      << step.error().message;
  // Each bad setting refused at the first step, its message naming it.
  auto expect_refused = [&](const platform::track::TrackOptions& options, const char* says) {
    PointTracker bad(render(tex, {}), labels(), options);
    auto refused = bad.step(render(tex, {}));
    ASSERT_FALSE(refused.ok()) << says;
    EXPECT_NE(refused.error().message.find(says), std::string::npos) << refused.error().message;
  };
  platform::track::TrackOptions even;
  even.window = 20;
  expect_refused(even, "window 20");
  platform::track::TrackOptions even_lips;
  even_lips.lip_window = 12;
  expect_refused(even_lips, "lip_window 12");
  platform::track::TrackOptions outward;
  outward.outline_inset_px = -3;
  expect_refused(outward, "outline_inset_px");
  platform::track::TrackOptions negative;
  negative.max_fine_back_difference = -1;
  expect_refused(negative, "max_fine_back_difference");
  platform::track::TrackOptions no_side_search;
  no_side_search.side_search_px = std::numeric_limits<double>::quiet_NaN();
  expect_refused(no_side_search, "side_search_px");
}

TEST(PointTracker, ForwardsThenBackwardsReturnsToTheStart) {
  // As make-face runs it: one tracker forwards from the labelled frame, then a second one
  // labelled with the first one's last points, fed the frames in reverse.
  const Texture tex;
  const core::FeaturePoints start = labels();
  std::vector<GrayFrame> frames;
  for (int k = 0; k <= 45; ++k) frames.push_back(render(tex, {0.05 * k, 0.29 * k, -0.17 * k}));
  PointTracker forward(frames.front(), start, grid_options());
  for (std::size_t k = 1; k < frames.size(); ++k) ASSERT_TRUE(forward.step(frames[k]).ok());
  PointTracker backward(frames.back(), forward.points(), grid_options());
  for (std::size_t k = frames.size() - 1; k-- > 0;) ASSERT_TRUE(backward.step(frames[k]).ok());
  for (std::size_t i = 0; i < start.size(); ++i)
    EXPECT_LT(error(backward.points()[i], start[i]), 0.2) << "point " << i;
}

TEST(PointTracker, ToGrayIsBt601Luma) {
  core::ImageRgba8 img(3, 1);
  const std::uint8_t px[] = {255, 0, 0, 255, 0, 255, 0, 0, 10, 20, 30, 255};
  std::copy(std::begin(px), std::end(px), img.pixels.begin());
  const GrayFrame g = platform::track::to_gray(img);
  ASSERT_EQ(g.pixels.size(), 3u);
  EXPECT_EQ(g.pixels[0], 76);   // 0.299 * 255
  EXPECT_EQ(g.pixels[1], 150);  // 0.587 * 255
  EXPECT_EQ(g.pixels[2], 18);   // 2.99 + 11.74 + 3.42
}

}  // namespace
