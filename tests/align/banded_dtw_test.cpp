// Banded DTW and the time map on hand-made feature sequences: a sequence against itself, against
// itself slowed down twice, a narrow band, and the refusals.
#include "align/banded_dtw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "align/time_map.hpp"

using namespace talkface::platform::align;

namespace {

// A smooth random walk in 13 coefficients, so that neighbouring frames look alike, as speech's do.
MfccFeatures walk(std::size_t frames, unsigned seed) {
  MfccFeatures f;
  f.sample_rate = 16000;
  f.window = 400;
  f.hop = 160;
  f.first_end = 480;
  f.coefficients = 13;
  std::mt19937 rng(seed);
  std::normal_distribution<float> step(0, 1);
  std::vector<float> v(13, 0);
  for (std::size_t k = 0; k < frames; ++k) {
    for (float& x : v) x = 0.8f * x + step(rng);
    f.values.insert(f.values.end(), v.begin(), v.end());
  }
  f.samples = f.first_end + (frames - 1) * f.hop;
  return f;
}

// Every frame of f twice: the same sound at half the pace.
MfccFeatures twice(const MfccFeatures& f) {
  MfccFeatures g = f;
  g.values.clear();
  for (std::size_t k = 0; k < f.frames(); ++k)
    for (int r = 0; r < 2; ++r)
      g.values.insert(g.values.end(), f.frame(k).begin(), f.frame(k).end());
  g.samples = g.first_end + (g.frames() - 1) * g.hop;
  return g;
}

void expect_monotone(const WarpPath& p) {
  for (std::size_t s = 1; s < p.steps.size(); ++s) {
    const auto dq = p.steps[s].query - p.steps[s - 1].query;
    const auto dr = p.steps[s].reference - p.steps[s - 1].reference;
    ASSERT_LE(dq, 1u) << s;
    ASSERT_LE(dr, 1u) << s;
    ASSERT_GE(dq + dr, 1u) << s;
  }
}

}  // namespace

TEST(BandedDtw, ASequenceAgainstItselfIsTheDiagonalAtNoCost) {
  const auto f = walk(300, 1);
  const auto p = banded_dtw(f, f);
  ASSERT_TRUE(p.ok()) << p.error().message;
  ASSERT_EQ(p.value().steps.size(), 300u);
  for (std::size_t i = 0; i < 300; ++i) {
    EXPECT_EQ(p.value().steps[i].query, i);
    EXPECT_EQ(p.value().steps[i].reference, i);
  }
  EXPECT_NEAR(p.value().mean_cost, 0.0, 1e-5);
}

TEST(BandedDtw, HalfThePaceMapsEachFrameOntoItsTwoCopies) {
  const auto f = walk(400, 2);
  const auto g = twice(f);
  for (std::size_t band : {std::size_t(1000), std::size_t(20), std::size_t(1)}) {
    const auto p = banded_dtw(f, g, DtwOptions{band});
    ASSERT_TRUE(p.ok()) << p.error().message;
    expect_monotone(p.value());
    EXPECT_NEAR(p.value().mean_cost, 0.0, 1e-5) << "band " << band;
    for (const WarpStep& s : p.value().steps) ASSERT_EQ(s.reference / 2, s.query) << band;
    const auto map = TimeMap::from_path(p.value(), f, g);
    ASSERT_TRUE(map.ok()) << map.error().message;
    // Query frame i is paired with reference frames 2i and 2i + 1; a quarter of a frame after
    // its centre lies a quarter frame after the last of them, where the path moves on.
    for (std::size_t i : {std::size_t(0), std::size_t(57), std::size_t(398)}) {
      const double t = f.frame_time(i) + 0.25 * f.hop_s();
      EXPECT_NEAR(map.value()(t), g.frame_time(0) + (2.0 * double(i) + 1.25) * g.hop_s(), 1e-9)
          << i;
    }
    // Outside the frames, time runs on at the query's rate and stays within the reference.
    EXPECT_DOUBLE_EQ(map.value()(-1.0), 0.0);
    EXPECT_DOUBLE_EQ(map.value()(1e6), g.duration_s());
    const std::vector<double> ts{0.1, 0.5, 1.0, 2.0, 3.9};
    const auto mapped = map.value().map(ts);
    for (std::size_t k = 1; k < mapped.size(); ++k) EXPECT_LE(mapped[k - 1], mapped[k]);
  }
}

TEST(BandedDtw, APauseHeldLongerMovesTheBoundaryAfterItToItsEnd) {
  // The reference holds query frame 49 for 30 frames more (a speaker's longer pause).
  const auto f = walk(100, 6);
  MfccFeatures g = f;
  g.values.assign(f.values.begin(), f.values.begin() + 50 * 13);
  for (int r = 0; r < 30; ++r)
    g.values.insert(g.values.end(), f.frame(49).begin(), f.frame(49).end());
  g.values.insert(g.values.end(), f.values.begin() + 50 * 13, f.values.end());
  g.samples = g.first_end + (g.frames() - 1) * g.hop;
  const auto p = banded_dtw(f, g);
  ASSERT_TRUE(p.ok()) << p.error().message;
  const auto map = TimeMap::from_path(p.value(), f, g);
  ASSERT_TRUE(map.ok()) << map.error().message;
  const auto at = [&](double frame) { return map.value()(f.frame_time(0) + frame * f.hop_s()); };
  const auto ref = [&](double frame) { return g.frame_time(0) + frame * g.hop_s(); };
  EXPECT_NEAR(at(48.5), ref(48.5), 1e-9);  // before the pause: unmoved
  EXPECT_NEAR(at(49.0), ref(64.0), 1e-9);  // the held frame's centre: mid-pause
  EXPECT_NEAR(at(49.5), ref(79.5), 1e-9);  // the boundary after it: at the pause's end
  EXPECT_NEAR(at(70.25), ref(100.25), 1e-9);
}

TEST(BandedDtw, DifferentSequencesCostMore) {
  const auto a = walk(300, 3), b = walk(300, 4);
  const auto same = banded_dtw(a, a), other = banded_dtw(a, b);
  ASSERT_TRUE(same.ok() && other.ok());
  EXPECT_GT(other.value().mean_cost, 0.3) << other.value().mean_cost;
}

TEST(BandedDtw, RefusesSequencesThatCannotBeCompared) {
  const auto f = walk(50, 5);
  MfccFeatures empty = f;
  empty.values.clear();
  MfccFeatures fewer = f;
  fewer.coefficients = 12;
  MfccFeatures other_rate = f;
  other_rate.sample_rate = 48000;
  struct Case {
    const MfccFeatures& query;
    const MfccFeatures& reference;
    const char* message;
  } table[] = {
      {empty, f, "alignment: the synthetic sound has no MFCC frames"},
      {f, empty, "alignment: the recording has no MFCC frames"},
      {f, fewer, "13 and 12 coefficients"},
      {f, other_rate, "16000 Hz, hop 160 against 48000 Hz, hop 160"},
  };
  for (const Case& c : table) {
    const auto p = banded_dtw(c.query, c.reference);
    ASSERT_FALSE(p.ok()) << c.message;
    EXPECT_NE(p.error().message.find(c.message), std::string::npos) << p.error().message;
  }
  // A path that does not reach both ends is not a map.
  WarpPath short_path{{{0, 0}, {1, 1}}, 0};
  const auto m = TimeMap::from_path(short_path, f, f);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("does not join"), std::string::npos) << m.error().message;
}
