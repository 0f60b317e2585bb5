// The head motion generator (core/text/head_motion.hpp) on tracks made by hand: deterministic
// from its seed, still at motion 0, breathing at 0.25 Hz, gestures at the stressed words and
// phrase ends, settling after the utterance.
#include <gtest/gtest.h>

#include <cmath>

#include "talkface/core/text/head_motion.hpp"

namespace talkface::core {
namespace {

// "MA MAA, MA." : three words, the second's vowel the longest, a pause after it.
Track hand_track() {
  TimedUtterance u;
  double t = 0.1;
  auto seg = [&](Phoneme p, int word, double len) {
    u.segments.push_back({TimedSegment::Kind::Phoneme, p, word, t, t + len});
    t += len;
  };
  seg(Phoneme::M, 0, 0.07);
  seg(Phoneme::AA, 0, 0.09);
  seg(Phoneme::M, 1, 0.07);
  seg(Phoneme::AA, 1, 0.22);
  u.segments.push_back({TimedSegment::Kind::Pause, Phoneme::AA, -1, t, t + 0.4});
  t += 0.4;
  seg(Phoneme::M, 2, 0.07);
  seg(Phoneme::AA, 2, 0.12);
  u.duration = t + 0.2;
  return Track(u);
}

TEST(HeadMotion, TheSameSeedGivesTheSameMotionAndAnotherSeedAnother) {
  HeadMotion a({1.0f, 5, 300}), b({1.0f, 5, 300}), c({1.0f, 6, 300});
  a.speak(hand_track(), 2.0);
  b.speak(hand_track(), 2.0);
  c.speak(hand_track(), 2.0);
  float differs = 0;
  for (int i = 0; i < 600; ++i) {
    const double t = i / 60.0;
    const HeadPose pa = a.pose(t), pb = b.pose(t), pc = c.pose(t);
    EXPECT_EQ(pa.roll, pb.roll);
    EXPECT_EQ(pa.dx, pb.dx);
    EXPECT_EQ(pa.dy, pb.dy);
    EXPECT_EQ(pa.scale, pb.scale);
    differs = std::max(differs, std::abs(pa.dx - pc.dx));
  }
  EXPECT_GT(differs, 0.1f);
}

TEST(HeadMotion, MotionZeroIsStill) {
  HeadMotion m({0.0f, 9, 300});
  m.speak(hand_track(), 0.0);
  for (int i = 0; i < 300; ++i) EXPECT_TRUE(m.pose(i / 30.0).still());
}

TEST(HeadMotion, ItMovesSlowlyAndSmoothly) {
  HeadMotion m({1.0f, 2, 300});
  m.speak(hand_track(), 1.0);
  float step = 0;
  HeadPose prev = m.pose(0);
  for (int i = 1; i < 60 * 20; ++i) {
    const HeadPose p = m.pose(i / 60.0);
    step = std::max({step, std::abs(p.dx - prev.dx), std::abs(p.dy - prev.dy)});
    prev = p;
  }
  // 300 px face, motion 1: at most a small fraction of a pixel per frame at 60 fps.
  EXPECT_LT(step, 0.25f);
}

// Breathing alone: the idle noise's share averages out over a long run against the 0.25 Hz
// carrier; its correlation with the carrier is the breath (up to 1 px, so about 0.5 px).
TEST(HeadMotion, BreathingRisesTheHeadAtAQuarterHertz) {
  HeadMotion m({1.0f, 4, 300});
  double re = 0, im = 0, re2 = 0, im2 = 0;
  const int n = 60 * 400;
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    const double dy = m.pose(t).dy;
    re += dy * std::cos(2 * M_PI * 0.25 * t);
    im += dy * std::sin(2 * M_PI * 0.25 * t);
    re2 += dy * std::cos(2 * M_PI * 0.6 * t);
    im2 += dy * std::sin(2 * M_PI * 0.6 * t);
  }
  const double amp = 2 * std::hypot(re, im) / n, other = 2 * std::hypot(re2, im2) / n;
  EXPECT_NEAR(amp, 0.5, 0.15);  // the cosine of a 1 px rise has amplitude 0.5 px
  EXPECT_LT(other, 0.2);
}

TEST(HeadMotion, ItNodsAtTheStressedWordAndThePhraseEnds) {
  HeadMotion m({1.0f, 1, 300});
  const Track track = hand_track();
  m.speak(track, 10.0);
  const auto& g = m.gestures();
  ASSERT_GE(g.size(), 2u);
  // The stressed word's vowel (the 0.22 s AA of word 1) starts at 10.33; the phrase end (the
  // pause) at 10.55 is within 0.6 s and wins; the end of speech at 11.14 follows.
  EXPECT_NEAR(g.front().time, 10.55, 1e-6);
  EXPECT_NEAR(g.back().time, 11.14, 1e-6);
  for (const HeadGesture& x : g) EXPECT_TRUE(x.nod > 0 || x.tilt != 0);
}

TEST(HeadMotion, ItSettlesAfterTheUtterance) {
  HeadMotion speaking({1.0f, 3, 300}), idle({1.0f, 3, 300});
  speaking.speak(hand_track(), 0.0);
  // Long after the end (1.34 s + settling 1.2 s + the last gesture) both are the same idle.
  for (int i = 0; i < 100; ++i) {
    const double t = 4.0 + i / 30.0;
    EXPECT_EQ(speaking.pose(t).dy, idle.pose(t).dy);
    EXPECT_EQ(speaking.pose(t).roll, idle.pose(t).roll);
  }
  // Cut short at 0.5 s: no gesture begins after it, and the settling starts there.
  HeadMotion cut({1.0f, 3, 300});
  cut.speak(hand_track(), 0.0);
  cut.quiet(0.5);
  for (const HeadGesture& g : cut.gestures()) EXPECT_LE(g.time - 0.5 * g.duration, 0.5);
  EXPECT_EQ(cut.pose(2.0).dy, idle.pose(2.0).dy);
}

// A second utterance made while the first settles (as the kiosk does when the queue moves on),
// and a track that grows: the pose at the moment of the call is the same before and after.
TEST(HeadMotion, ANewUtteranceOrAGrownTrackNeverMakesThePoseJump) {
  HeadMotion m({1.0f, 8, 300});
  const Track track = hand_track();
  m.speak(track, 0.0);
  for (const double t : {1.2, 1.5, 2.0}) {  // the end of speech (1.14) and its gesture under way
    const HeadPose before = m.pose(t);
    m.speak(track, t);
    const HeadPose after = m.pose(t);
    EXPECT_EQ(before.roll, after.roll) << t;
    EXPECT_EQ(before.dy, after.dy) << t;
    const std::vector<HeadGesture> made = m.gestures();
    m.speak(track, t);  // the same utterance again (its track grew): the same gestures
    ASSERT_EQ(m.gestures().size(), made.size());
    for (std::size_t i = 0; i < made.size(); ++i) {
      EXPECT_EQ(m.gestures()[i].time, made[i].time);
      EXPECT_EQ(m.gestures()[i].nod, made[i].nod);
    }
  }
}

}  // namespace
}  // namespace talkface::core
