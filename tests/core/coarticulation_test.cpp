// The dominance model of Track::sample(t, mode) on tracks built by hand (no files): the shape of
// its output, its continuity, rest at both ends, `off` as the pairwise sample exactly, and no
// allocation per sample. Measured on a face: tests/platform/coarticulation_face_test.cpp.
#include "talkface/core/text/coarticulation.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "talkface/core/text/track.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counts every allocation of this test binary, to show sample() makes none.
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace talkface::core {
namespace {

// A timed utterance from (phoneme, duration) pairs, a pause where the phoneme is nullopt.
TimedUtterance utterance(std::initializer_list<std::pair<std::optional<Phoneme>, double>> segs) {
  TimedUtterance u;
  double t = 0.15;
  for (const auto& [p, d] : segs) {
    TimedSegment s;
    s.start = t;
    s.end = t + d;
    if (p) {
      s.kind = TimedSegment::Kind::Phoneme;
      s.phoneme = *p;
      s.word = 0;
    } else {
      s.kind = TimedSegment::Kind::Pause;
    }
    u.segments.push_back(s);
    t = s.end;
  }
  u.duration = t + 0.3;
  return u;
}

using P = Phoneme;
const Track& papa() {  // "papa, stew": labials between open vowels, a pause, rounding
  static const Track t(utterance({{P::P, 0.08},
                                  {P::AA, 0.12},
                                  {P::P, 0.08},
                                  {P::AA, 0.15},
                                  {std::nullopt, 0.2},
                                  {P::S, 0.1},
                                  {P::T, 0.07},
                                  {P::UW, 0.2}}));
  return t;
}

TEST(CoarticulationTest, NamesParseBack) {
  for (Coarticulation m : {Coarticulation::Off, Coarticulation::On})
    EXPECT_EQ(parse_coarticulation(coarticulation_name(m)), m);
  EXPECT_FALSE(parse_coarticulation("yes").has_value());
  EXPECT_FALSE(parse_coarticulation("").has_value());
}

// Off is the paper's pairwise sample as two keys, A with 1 - c then B with c, at every time.
TEST(CoarticulationTest, OffIsThePairwiseSampleExactly) {
  const Track& track = papa();
  for (int i = -10; i <= 1000; ++i) {
    const double t = track.duration() * i / 1000.0;
    const TrackSample s = track.sample(t);
    const VisemeBlend b = track.sample(t, Coarticulation::Off);
    ASSERT_EQ(b.count, 2);
    EXPECT_EQ(b.keys[0].viseme, s.a);
    EXPECT_EQ(b.keys[1].viseme, s.b);
    EXPECT_EQ(b.keys[0].weight, 1.0f - s.c);
    EXPECT_EQ(b.keys[1].weight, s.c);
  }
}

// On: 1 to 4 distinct visemes, heaviest first, weights in [0, 1] summing to 1.
TEST(CoarticulationTest, OnGivesUpToFourNormalisedKeys) {
  const Track& track = papa();
  int four = 0;
  for (int i = -10; i <= 2000; ++i) {
    const VisemeBlend b = track.sample(track.duration() * i / 2000.0, Coarticulation::On);
    ASSERT_GE(b.count, 1);
    ASSERT_LE(b.count, kMaxVisemeBlend);
    four += b.count == 4;
    float sum = 0;
    for (int k = 0; k < b.count; ++k) {
      EXPECT_GE(b.keys[k].weight, 0.0f);
      if (k > 0) EXPECT_GE(b.keys[k - 1].weight, b.keys[k].weight);
      for (int m = 0; m < k; ++m) EXPECT_NE(b.keys[m].viseme, b.keys[k].viseme);
      sum += b.keys[k].weight;
    }
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
  }
  EXPECT_GT(four, 0);
}

/// The weight of viseme v in a blend (0 when absent).
float weight_of(const VisemeBlend& b, Viseme v) {
  for (int k = 0; k < b.count; ++k)
    if (b.keys[k].viseme == v) return b.keys[k].weight;
  return 0;
}

// The weights move continuously: no key appears or leaves with a jump (the fifth's dominance
// is taken off the four kept). Over 0.1 ms no weight moves by more than 1 %.
TEST(CoarticulationTest, WeightsAreContinuousInTime) {
  const Track& track = papa();
  float worst = 0;
  for (double t = 0; t < track.duration(); t += 1e-4) {
    const VisemeBlend a = track.sample(t, Coarticulation::On);
    const VisemeBlend b = track.sample(t + 1e-4, Coarticulation::On);
    for (int v = 0; v < kVisemeCount; ++v)
      worst = std::max(worst, std::abs(weight_of(a, Viseme(v)) - weight_of(b, Viseme(v))));
  }
  EXPECT_LE(worst, 0.01f);
}

// The face is at rest (CM) before speech and after it, so an utterance starts and ends
// without a jump from the idle face.
TEST(CoarticulationTest, RestAtBothEnds) {
  const Track& track = papa();
  for (double t : {-1.0, 0.0, track.duration(), track.duration() + 1})
    EXPECT_GE(weight_of(track.sample(t, Coarticulation::On), Viseme::CM), 0.97f) << t;
}

// The labials dominate at their targets; the rounded UW is anticipated at the S two
// consonants before it.
TEST(CoarticulationTest, LabialsDominateAndRoundingIsAnticipated) {
  const Track& track = papa();
  int labials = 0;
  for (const TrackKey& k : track.keys()) {
    if (k.viseme == Viseme::P) {
      ++labials;
      EXPECT_GE(weight_of(track.sample(k.time, Coarticulation::On), Viseme::P), 0.97f) << k.time;
    }
    if (k.viseme == Viseme::T)
      EXPECT_GE(weight_of(track.sample(k.time, Coarticulation::On), Viseme::UW), 0.25f) << k.time;
  }
  EXPECT_EQ(labials, 2);
}

// Every class's row is usable: a positive peak, positive widths and exponent; and its
// dominance falls off with distance on both sides.
TEST(CoarticulationTest, TableRowsAreWellFormed) {
  for (int v = 0; v < kVisemeCount; ++v) {
    const Dominance& d = dominance_of(Viseme(v));
    EXPECT_GT(d.alpha, 0.f);
    EXPECT_GT(d.rise, 0.f);
    EXPECT_GT(d.fall, 0.f);
    EXPECT_GE(d.c, 1.f);
    const TargetDominance t = target_dominance(Viseme(v), 0.08);
    EXPECT_DOUBLE_EQ(dominance(t, 0), double(d.alpha));
    EXPECT_LT(dominance(t, -0.05), dominance(t, -0.01));
    EXPECT_LT(dominance(t, 0.05), dominance(t, 0.01));
    EXPECT_EQ(dominance(t, t.reach * 1.01), 0.0);
    EXPECT_LE(std::max(dominance(t, t.reach * 0.999), dominance(t, -t.reach * 0.999)),
              1.05e-4 * d.alpha);
  }
}

TEST(CoarticulationTest, SampleAllocatesNothing) {
  const Track& track = papa();
  float sink = 0;
  const long before = g_allocations.load();
  for (int i = 0; i < 1000; ++i)
    sink += track.sample(track.duration() * i / 1000.0, Coarticulation::On).keys[0].weight;
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_GT(sink, 0.f);
}

}  // namespace
}  // namespace talkface::core
