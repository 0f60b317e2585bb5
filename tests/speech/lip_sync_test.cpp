// Offline sync on the default face's lip nodes: within every p, b and m Flite says, the lips
// close to within 1 px of the closed key's lip gap, in both blend modes (the pairwise blend of
// the paper and the dominance model). A lip node's position in a frame is the blend of the
// keys' positions of it, weighted as the frame's keys are (the warp puts each feature node
// exactly on its key's feature point: docs/warp.md), so the gap is computed from the face's
// feature points and the track's weights, with no rendering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "face/face_loader.hpp"
#include "face_test_util.hpp"
#include "render/frame_source.hpp"
#include "speech_pipeline.hpp"

namespace talkface {
namespace {

using FP = core::FeaturePoint;

const core::FaceModel& face() {
  static const core::FaceModel f = [] {
    platform::face::FaceLoadOptions o;
    o.check_fold_overs = false;
    auto loaded = platform::face::load_face(test::default_face_dir().string(), o);
    if (!loaded) ADD_FAILURE() << loaded.error().message;
    return std::move(loaded).value();
  }();
  return f;
}

float key_gap(core::Viseme v) {
  const auto& p = face().keys[std::size_t(platform::render::key_of(face(), v))].points;
  return p[std::size_t(FP::LowerLipTop)].y - p[std::size_t(FP::UpperLipBottom)].y;
}

float blend_gap(const core::VisemeBlend& b) {
  float gap = 0, total = 0;
  for (int i = 0; i < b.count; ++i) {
    gap += b.keys[std::size_t(i)].weight * key_gap(b.keys[std::size_t(i)].viseme);
    total += b.keys[std::size_t(i)].weight;
  }
  return total > 0 ? gap / total : key_gap(core::Viseme::CM);
}

const char* const kSentences[] = {
    "Bob, pass me the bread and butter, please.",
    "My mom made a map of Boston.",
    "A big puppy bit the mop.",
    "Maybe baby, maybe.",
    "Pop up, bump, amp.",
    "Please remember to bring your umbrella tomorrow.",
};

}  // namespace

TEST(LipSync, EveryBilabialOfFlitesClosesTheLips) {
  auto p = app::SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR);
  ASSERT_TRUE(p) << p.error().message;
  const float closed = key_gap(core::Viseme::P);
  int bilabials = 0;
  for (const char* text : kSentences) {
    const auto s = p.value().speak(text, {}, {});
    double start = 0;
    for (const auto& seg : s.voice_segments) {
      const double end = seg.end;
      if (seg.phone == "p" || seg.phone == "b" || seg.phone == "m") {
        ++bilabials;
        for (auto mode : {core::Coarticulation::Off, core::Coarticulation::On}) {
          float best = 1e9f;
          for (double t = start; t <= end; t += 0.001)
            best = std::min(best, std::abs(blend_gap(s.track.sample(t, mode)) - closed));
          EXPECT_LE(best, 1.0f) << text << ": " << seg.phone << " ending at " << end << " ("
                                << core::coarticulation_name(mode) << ")";
        }
      }
      start = end;
    }
  }
  EXPECT_GE(bilabials, 25);
}

// The measure can fail: within Flite's open vowels the lips are well apart.
TEST(LipSync, OpenVowelsOpenTheLips) {
  auto p = app::SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR);
  ASSERT_TRUE(p) << p.error().message;
  const float closed = key_gap(core::Viseme::P);
  int open_vowels = 0;
  for (const char* text : kSentences) {
    const auto s = p.value().speak(text, {}, {});
    double start = 0;
    for (const auto& seg : s.voice_segments) {
      if (seg.phone == "aa" || seg.phone == "ae") {
        ++open_vowels;
        float widest = 0;
        for (double t = start; t <= seg.end; t += 0.001)
          widest =
              std::max(widest, blend_gap(s.track.sample(t, core::Coarticulation::Off)) - closed);
        EXPECT_GT(widest, 5.0f) << text << ": " << seg.phone << " ending at " << seg.end;
      }
      start = seg.end;
    }
  }
  EXPECT_GE(open_vowels, 5);
}

}  // namespace talkface
