// The lower lip's sides on the generated default face: placed by the lips' shape from each
// key's true corners and outer edges (one example, CM's mouth), they miss a rounded mouth by
// several pixels across the corners' line; looked for there by the labelled frame's strip
// about them (find_lip_side), every key's are within 3 px and most within a fraction of one.
// Each key's image is the frame, CM's the labelled one, as make-face sees them when the speaker
// holds a viseme.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "face/face_loader.hpp"
#include "track/point_tracker.hpp"

namespace {

using namespace talkface;
using core::FeaturePoint;
using platform::track::find_lip_side;
using platform::track::GrayFrame;

const core::FaceModel& face() {
  static const core::FaceModel f = [] {
    platform::face::FaceLoadOptions o;
    o.check_fold_overs = false;
    auto loaded =
        platform::face::load_face(std::string(TALKFACE_BUILD_ASSETS_DIR) + "/faces/default", o);
    if (!loaded) ADD_FAILURE() << loaded.error().message;
    return std::move(loaded).value();
  }();
  return f;
}

core::Vec2 at(const core::FeaturePoints& p, FeaturePoint f) { return p[std::size_t(f)]; }
double distance(core::Vec2 a, core::Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

TEST(LipSides, AreFoundAcrossTheMouthsLineOnEveryKey) {
  const core::FaceModel& f = face();
  const int cm = f.find_key("CM");
  ASSERT_GE(cm, 0);
  const core::FeaturePoints& labelled = f.keys[std::size_t(cm)].points;
  const GrayFrame labelled_frame = platform::track::to_gray(f.keys[std::size_t(cm)].image);
  double shaped_worst = 0, found_worst = 0, shaped_sum = 0, found_sum = 0;
  int sides = 0;
  std::string shaped_at, found_at;
  for (const core::FaceKey& key : f.keys) {
    // The outer four as they truly are; the rest the shape places.
    core::FeaturePoints p = labelled;
    for (const FeaturePoint outer : {FeaturePoint::MouthLeft, FeaturePoint::MouthRight,
                                     FeaturePoint::UpperLipTop, FeaturePoint::LowerLipBottom})
      p[std::size_t(outer)] = at(key.points, outer);
    const core::FeaturePoints shaped = platform::track::place_lips_by_shape(labelled, 1.0, p);
    const GrayFrame frame = platform::track::to_gray(key.image);
    const core::Vec2 l = at(shaped, FeaturePoint::MouthLeft),
                     r = at(shaped, FeaturePoint::MouthRight);
    const core::Vec2 across{-(r.y - l.y), r.x - l.x};  // down when the mouth is level
    for (const FeaturePoint side : {FeaturePoint::LowerLipLeft, FeaturePoint::LowerLipRight}) {
      const core::Vec2 truth = at(key.points, side), start = at(shaped, side);
      const core::Vec2 found =
          find_lip_side(labelled_frame, at(labelled, side), frame, start, across,
                        platform::track::TrackOptions{}.side_search_px);
      const double before = distance(start, truth), after = distance(found, truth);
      const std::string where =
          key.name + (side == FeaturePoint::LowerLipLeft ? " left" : " right");
      if (before > shaped_worst) shaped_worst = before, shaped_at = where;
      if (after > found_worst) found_worst = after, found_at = where;
      shaped_sum += before;
      found_sum += after;
      ++sides;
      // Measured: 2.68 px at worst (OW's left, shaped 6.11 px off); F's right, its lip tucked
      // under the teeth, goes from 0.12 to 1.36 px, the only one made worse by more than 0.3.
      EXPECT_LT(after, 3.0) << where << ": shaped " << before << " px off";
      EXPECT_LT(after, before + 1.5) << where << ": the search made it worse";
    }
  }
  EXPECT_GT(shaped_worst, 4.0) << "the shape alone was as good: the case shows nothing";
  EXPECT_LT(found_worst, 0.5 * shaped_worst);
  EXPECT_LT(found_sum, 0.5 * shaped_sum);
  std::printf(
      "[ figures  ] lower lip's sides of %d keys, mean / worst: shaped %.2f / %.2f px (%s), "
      "found %.2f / %.2f px (%s)\n",
      sides / 2, shaped_sum / sides, shaped_worst, shaped_at.c_str(), found_sum / sides,
      found_worst, found_at.c_str());
}

TEST(LipSides, StayWhereTheShapePutThemWhenNothingMatchesOrNothingIsGiven) {
  const core::FaceModel& f = face();
  const int cm = f.find_key("CM");
  ASSERT_GE(cm, 0);
  const GrayFrame labelled = platform::track::to_gray(f.keys[std::size_t(cm)].image);
  const core::Vec2 label = at(f.keys[std::size_t(cm)].points, FeaturePoint::LowerLipLeft);
  const core::Vec2 start{label.x + 0.25f, label.y + 3.0f};
  // A flat frame matches everywhere alike: the best is the first place, the end of the range.
  GrayFrame flat{labelled.width, labelled.height,
                 std::vector<std::uint8_t>(labelled.pixels.size(), 128)};
  core::Vec2 got = find_lip_side(labelled, label, flat, start, {0, 1}, 8);
  EXPECT_EQ(got.x, start.x);
  EXPECT_EQ(got.y, start.y);
  // The labelled frame itself: the side is found where it was labelled.
  got = find_lip_side(labelled, label, labelled, start, {0, 1}, 8);
  EXPECT_LT(distance(got, label), 0.3);
  // No range, no direction, an empty frame: the start.
  for (const auto& [range, dir, frame] :
       {std::tuple{0.0, core::Vec2{0, 1}, labelled}, std::tuple{8.0, core::Vec2{0, 0}, labelled},
        std::tuple{8.0, core::Vec2{0, 1}, GrayFrame{}}}) {
    got = find_lip_side(labelled, label, frame, start, dir, range);
    EXPECT_EQ(got.x, start.x);
    EXPECT_EQ(got.y, start.y);
  }
}

}  // namespace
