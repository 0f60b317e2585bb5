// make-face's key picking (core/text/key_picking.hpp): the clearest instance of each class, the
// stillest frame near its target, the errors that name a missing class; blink detection.
#include "talkface/core/text/key_picking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace talkface::core {
namespace {

std::vector<double> frames_at(double fps, double seconds) {
  std::vector<double> t;
  for (int i = 0; double(i) / fps <= seconds; ++i) t.push_back(double(i) / fps);
  return t;
}

// One instance of every class, 0.2 s apart, each 0.1 s long, targets at their middles.
std::vector<VisemeInstance> one_of_each(double start = 0.5) {
  std::vector<VisemeInstance> v;
  for (int k = 0; k < kVisemeCount; ++k) {
    const double s = start + 0.2 * k;
    v.push_back({Viseme(k), s, s + 0.1, s + 0.05, false});
  }
  return v;
}

TEST(PickKeys, TakesTheFrameNearestEachTargetWithoutSpeeds) {
  const auto frames = frames_at(30, 8);
  const auto inst = one_of_each();
  const auto keys = pick_keys(inst, frames, {});
  ASSERT_TRUE(keys.ok()) << keys.error().message;
  ASSERT_EQ(keys.value().size(), std::size_t(kVisemeCount));
  for (int k = 0; k < kVisemeCount; ++k) {
    const PickedKey& p = keys.value()[std::size_t(k)];
    EXPECT_EQ(p.viseme, Viseme(k));
    EXPECT_EQ(p.instances, 1);
    EXPECT_LE(std::abs(frames[p.frame] - p.instance.target), 0.5 / 30 + 1e-9) << k;
  }
}

TEST(PickKeys, PrefersStressedThenLongest) {
  auto inst = one_of_each();
  // Two more AA: a long unstressed one and a short stressed one; the stressed one wins.
  inst.push_back({Viseme::AA, 6.0, 6.4, 6.2, false});
  inst.push_back({Viseme::AA, 6.5, 6.58, 6.54, true});
  // Two more T, both unstressed: the longer wins.
  inst.push_back({Viseme::T, 7.0, 7.05, 7.02, false});
  inst.push_back({Viseme::T, 7.1, 7.3, 7.18, false});
  const auto keys = pick_keys(inst, frames_at(30, 8), {});
  ASSERT_TRUE(keys.ok()) << keys.error().message;
  const PickedKey& aa = keys.value()[std::size_t(Viseme::AA)];
  EXPECT_DOUBLE_EQ(aa.instance.start, 6.5);
  EXPECT_EQ(aa.instances, 3);
  EXPECT_DOUBLE_EQ(keys.value()[std::size_t(Viseme::T)].instance.start, 7.1);
}

TEST(PickKeys, TakesTheStillestFrameInsideTheWindowAndTheSegment) {
  const auto frames = frames_at(30, 8);
  auto inst = one_of_each();
  std::vector<double> speed(frames.size(), 5.0);
  // Around P's target (index 3: 1.1 .. 1.2, target 1.15 = frame 34.5): make frame 36 (1.2 s,
  // at the segment's end, 50 ms off) the stillest; frame 37 is stiller but outside the segment.
  speed[36] = 1.0;
  speed[37] = 0.0;
  const auto keys = pick_keys(inst, frames, speed);
  ASSERT_TRUE(keys.ok()) << keys.error().message;
  EXPECT_EQ(keys.value()[std::size_t(Viseme::P)].frame, 36u);
  // Elsewhere speeds are equal: the nearest frame wins the tie.
  const PickedKey& f = keys.value()[std::size_t(Viseme::F)];
  EXPECT_LE(std::abs(frames[f.frame] - f.instance.target), 0.5 / 30 + 1e-9);
}

TEST(PickKeys, NamesAClassTheScriptLacks) {
  auto inst = one_of_each();
  inst.erase(inst.begin() + int(Viseme::OY));
  const auto keys = pick_keys(inst, frames_at(30, 8), {});
  ASSERT_FALSE(keys.ok());
  EXPECT_NE(keys.error().message.find("never says OY (as in 'boy')"), std::string::npos)
      << keys.error().message;
}

TEST(PickKeys, SaysTheVideoIsTooShort) {
  const auto keys = pick_keys(one_of_each(), frames_at(30, 3), {});
  ASSERT_FALSE(keys.ok());
  EXPECT_NE(keys.error().message.find("too short for the script"), std::string::npos)
      << keys.error().message;
}

TEST(PickKeys, RefusesBadFrameTables) {
  const auto inst = one_of_each();
  EXPECT_FALSE(pick_keys(inst, {}, {}).ok());
  const std::vector<double> back{0.0, 0.1, 0.1};
  const auto r = pick_keys(inst, back, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("do not increase at frame 2"), std::string::npos);
  const auto frames = frames_at(30, 8);
  const std::vector<double> speed(3, 0.0);
  EXPECT_FALSE(pick_keys(inst, frames, speed).ok());
}

TEST(VisemeInstances, MapsTimesAndMarksTheStressedVowel) {
  // "banana": B AH N AE1 N AH, one word, then a pause.
  Utterance u;
  u.words.push_back({"banana", {}, PronunciationSource::Dictionary});
  const Phoneme ph[] = {Phoneme::B, Phoneme::AH, Phoneme::N, Phoneme::AE, Phoneme::N, Phoneme::AH};
  TimedUtterance t;
  double at = 0.1;
  for (int i = 0; i < 6; ++i) {
    UtteranceItem item;
    item.phoneme.phoneme = ph[i];
    item.phoneme.stressed = i == 3;
    u.items.push_back(item);
    t.segments.push_back({TimedSegment::Kind::Phoneme, ph[i], 0, at, at + 0.1});
    at += 0.1;
  }
  t.segments.push_back({TimedSegment::Kind::Pause, Phoneme::AA, -1, at, at + 0.4});
  // The recording says it twice as slowly, a second later.
  const auto inst = viseme_instances(t, u, [](double s) { return 1.0 + 2.0 * s; });
  ASSERT_EQ(inst.size(), 7u);
  EXPECT_EQ(inst[0].viseme, Viseme::P);
  EXPECT_DOUBLE_EQ(inst[0].start, 1.2);
  EXPECT_DOUBLE_EQ(inst[0].end, 1.4);
  EXPECT_NEAR(inst[0].target, 1.2 + 0.4 * 0.2, 1e-12);  // consonants at 40 %
  EXPECT_NEAR(inst[1].target, 1.4 + 0.5 * 0.2, 1e-12);  // vowels at the middle
  for (int i = 0; i < 6; ++i) EXPECT_EQ(inst[std::size_t(i)].stressed, i == 3) << i;
  EXPECT_EQ(inst[6].viseme, Viseme::CM);
  EXPECT_NEAR(inst[6].target, 1.0 + 2.0 * (0.7 + 0.2), 1e-12);
}

TEST(FindBlink, FindsTheClosureAndNothingInNoise) {
  const auto frames = frames_at(30, 10);
  std::vector<double> change(frames.size());
  for (std::size_t i = 0; i < change.size(); ++i) change[i] = 1.0 + 0.3 * std::sin(double(i));
  EXPECT_FALSE(find_blink(change, frames).has_value());
  // A blink of 5 frames (about 170 ms) peaking at frame 150.
  const double rise[] = {6, 14, 22, 15, 7};
  for (int k = 0; k < 5; ++k) change[std::size_t(148 + k)] += rise[k];
  const auto b = find_blink(change, frames);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(*b, 150u);
  // The eyes shut for two seconds is not a blink, and does not hide the real one.
  for (std::size_t i = 200; i < 260; ++i) change[i] += 30;
  const auto b2 = find_blink(change, frames);
  ASSERT_TRUE(b2.has_value());
  EXPECT_EQ(*b2, 150u);
}

}  // namespace
}  // namespace talkface::core
