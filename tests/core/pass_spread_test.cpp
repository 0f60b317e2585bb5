// PassSpread and mean_positions on the synthetic test face: the spread is the largest distance
// between the two passes of a pair over every node and every c, a frame's weighted spread weighs
// its pairs by their blend weights and bounds how far one pass misplaces a key, and the mean
// geometry is the weighted mean of the sampler's pass positions, and the passes' deviation is
// their blend-weighted distance from it.
#include "talkface/core/warp/pass_spread.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "warp_fixture.hpp"

namespace talkface::core {
namespace {

// The distance of the passes of (a, b) at node n and blend c, from the bank's values in float.
float pass_distance(const DisplacementBank& bank, int a, int b, int n, float c) {
  const auto ra = bank.rest(a), rb = bank.rest(b), ab = bank.pair(a, b), ba = bank.pair(b, a);
  const std::size_t i = std::size_t(2 * n);
  const float x = (ra[i] + c * ab[i]) - (rb[i] + (1 - c) * ba[i]);
  const float y = (ra[i + 1] + c * ab[i + 1]) - (rb[i + 1] + (1 - c) * ba[i + 1]);
  return std::hypot(x, y) / 16.0f;
}

// Every ordered pair at 20000 / 12768, and one frame each of 4 and of 3 keys (the first three
// of the four: weights that describe() brings to 32768).
std::vector<BlendState> blends_of_two_three_and_four() {
  std::vector<BlendState> blends;
  for (const auto& [a, b] : test::ordered_pairs()) {
    BlendState two;
    two.count = 2;
    two.keys[0] = {std::uint16_t(a), 20000};
    two.keys[1] = {std::uint16_t(b), 12768};
    blends.push_back(two);
  }
  BlendState four;
  four.count = 4;
  four.keys = {KeyWeight{0, 9000}, KeyWeight{1, 4000}, KeyWeight{2, 12000}, KeyWeight{3, 7768}};
  blends.push_back(four);
  BlendState three = four;
  three.count = 3;
  blends.push_back(three);
  return blends;
}

TEST(PassSpreadTest, IsTheLargestPassDistanceOverNodesAndBlendPositions) {
  const DisplacementBank& bank = test::basic_bank();
  const PassSpread s = PassSpread::measure(bank);
  ASSERT_EQ(s.key_count(), bank.key_count());
  for (const auto& [a, b] : test::ordered_pairs()) {
    float worst = 0;
    for (int step = 0; step <= 64; ++step)
      for (int n = 0; n < bank.node_count(); ++n)
        worst = std::max(worst, pass_distance(bank, a, b, n, float(step) / 64.0f));
    // The grid includes both ends, where the largest distance is: equal up to float rounding.
    EXPECT_NEAR(s.px(a, b), worst, 1e-3f) << a << "->" << b;
    EXPECT_EQ(s.px(a, b), s.px(b, a));
    EXPECT_GT(s.px(a, b), 0.0f) << "distinct layouts never coincide exactly";
  }
  EXPECT_EQ(s.px(2, 2), 0.0f);
}

TEST(PassSpreadTest, WeighsEachPairOfTheFrameByItsBlendWeights) {
  const DisplacementBank& bank = test::basic_bank();
  const PassSpread s = PassSpread::measure(bank);
  const FrameSampler sampler(bank);
  FrameDescription d;
  BlendState b;
  b.count = 3;
  b.keys = {KeyWeight{0, 10000}, KeyWeight{1, 10000}, KeyWeight{3, 12768}, KeyWeight{}};
  ASSERT_TRUE(sampler.describe(b, d));
  ASSERT_EQ(d.pass_count, 3);
  // sum over k and j != k of w_k w_j spread(k, j), written out for these weights.
  const double w0 = 10000 / 32768.0, w1 = 10000 / 32768.0, w3 = 12768 / 32768.0;
  const double expected = 2 * (w0 * w1 * s.px(0, 1) + w0 * w3 * s.px(0, 3) + w1 * w3 * s.px(1, 3));
  EXPECT_NEAR(s.weighted_px(d), expected, 1e-4);
  EXPECT_TRUE(s.within(d, float(expected) + 1e-4f));  // the bound is inclusive
  EXPECT_FALSE(s.within(d, float(expected) - 0.01f));
  // Two keys: 2 c (1 - c) spread, half the spread at c = 0.5, less towards either key.
  for (const std::uint16_t c : {std::uint16_t(16384), std::uint16_t(3277), std::uint16_t(31000)}) {
    ASSERT_TRUE(sampler.describe(FrameState{1, 2, c}, d));
    const double t = c / 32768.0;
    EXPECT_NEAR(s.weighted_px(d), 2 * t * (1 - t) * s.px(1, 2), 1e-4) << c;
  }
  // One pass (c = 0) needs no choice: it is within any bound.
  ASSERT_TRUE(sampler.describe(FrameState{1, 2, 0}, d));
  ASSERT_EQ(d.pass_count, 1);
  EXPECT_EQ(s.weighted_px(d), 0.0f);
  EXPECT_TRUE(s.within(d, 0.0f));
  // A key the spread does not know is never drawn in one pass.
  ASSERT_TRUE(sampler.describe(FrameState{1, 2, 16384}, d));
  d.passes[1].key = std::uint16_t(bank.key_count());
  EXPECT_FALSE(s.within(d, 1e9f));
}

// The sampler's pass positions: two passes are never further apart than the pair's spread,
// and at every node their blend-weighted distance from their mean, sum_k w_k |p_k - p| (what one
// pass misplaces each key's texture by), is within the frame's weighted spread.
TEST(PassSpreadTest, BoundsTheSamplersPassPositions) {
  const DisplacementBank& bank = test::basic_bank();
  const PassSpread s = PassSpread::measure(bank);
  const FrameSampler sampler(bank);
  FrameDescription d;
  FrameGeometry g(bank.node_count());
  for (const auto& [a, b] : test::ordered_pairs())
    for (const std::uint16_t c :
         {std::uint16_t(1), std::uint16_t(1000), std::uint16_t(8192), std::uint16_t(16384),
          std::uint16_t(30000), std::uint16_t(32767)}) {
      ASSERT_TRUE(sampler.sample({std::uint16_t(a), std::uint16_t(b), c}, d, g));
      ASSERT_EQ(d.pass_count, 2);
      const std::vector<std::int16_t>&p0 = g.positions[0], &p1 = g.positions[1];
      const double w0 = d.passes[0].blend_q15 / 32768.0, w1 = d.passes[1].blend_q15 / 32768.0;
      double apart = 0, weighted = 0;
      for (std::size_t i = 0; i < p0.size(); i += 2) {
        apart = std::max(apart, std::hypot(p0[i] - p1[i], p0[i + 1] - p1[i + 1]) / 16.0);
        const double mx = w0 * p0[i] + w1 * p1[i], my = w0 * p0[i + 1] + w1 * p1[i + 1];
        weighted = std::max(weighted, (w0 * std::hypot(p0[i] - mx, p0[i + 1] - my) +
                                       w1 * std::hypot(p1[i] - mx, p1[i + 1] - my)) /
                                          16.0);
      }
      // Each pass rounds to 1/16 px: the difference may exceed the spread by sqrt(2)/16.
      EXPECT_LE(apart, s.px(a, b) + 0.09) << a << "->" << b << " c=" << c;
      EXPECT_LE(weighted, s.weighted_px(d) + 0.09) << a << "->" << b << " c=" << c;
    }
}

TEST(PassSpreadTest, CountsThePairsWithinABound) {
  const PassSpread s = PassSpread::measure(test::basic_bank());
  const int k = s.key_count();
  EXPECT_EQ(s.pairs_within(s.max_px()), k * (k - 1));
  EXPECT_EQ(s.pairs_within(-1.0f), 0);
  int n = 0;
  for (const auto& [a, b] : test::ordered_pairs()) n += s.px(a, b) <= 2.0f;
  EXPECT_EQ(s.pairs_within(2.0f), n);
  EXPECT_EQ(PassSpread{}.max_px(), 0.0f);
}

TEST(MeanPositionsTest, AreTheWeightedMeanOfTheSamplersPasses) {
  const DisplacementBank& bank = test::basic_bank();
  const FrameSampler sampler(bank);
  FrameDescription d;
  FrameGeometry g(bank.node_count());
  std::vector<std::int16_t> mean(std::size_t(2 * bank.node_count()));
  for (const BlendState& bs : blends_of_two_three_and_four()) {
    ASSERT_TRUE(sampler.describe(bs, d));
    sampler.positions(d, g);
    mean_positions(bank, d, mean);
    for (std::size_t i = 0; i < mean.size(); ++i) {
      double m = 0;
      for (int p = 0; p < d.pass_count; ++p)
        m += d.passes[std::size_t(p)].blend_q15 / 32768.0 * g.positions[std::size_t(p)][i];
      // The passes are each rounded to 1/16 px, the mean once: at most half a unit apart each.
      ASSERT_LE(std::abs(mean[i] - m), 1.0)
          << "value " << i << ", " << int(d.pass_count) << " passes";
    }
  }
  // One pass: the mean is that key's rest layout exactly.
  ASSERT_TRUE(sampler.describe(FrameState{2, 0, 0}, d));
  mean_positions(bank, d, mean);
  const auto rest = bank.rest(2);
  EXPECT_TRUE(std::equal(mean.begin(), mean.end(), rest.begin()));
}

// The passes' deviation: the largest over the nodes of sum_k w_k |p_k - p| from the sampler's
// own pass positions, for frames of 2, 3 and 4 keys; for 2 keys within the pair's weighted
// spread, which bounds it; nothing for one pass; infinity for a key or pair out of range.
TEST(PassDeviationTest, IsTheBlendWeightedDistanceOfThePassesFromTheirMean) {
  const DisplacementBank& bank = test::basic_bank();
  const PassSpread s = PassSpread::measure(bank);
  const FrameSampler sampler(bank);
  FrameDescription d;
  FrameGeometry g(bank.node_count());
  int multi = 0;
  for (const BlendState& bs : blends_of_two_three_and_four()) {
    ASSERT_TRUE(sampler.describe(bs, d));
    sampler.positions(d, g);
    double worst = 0;
    for (std::size_t i = 0; i < g.positions[0].size(); i += 2) {
      double mx = 0, my = 0;
      for (int p = 0; p < d.pass_count; ++p) {
        const double w = d.passes[std::size_t(p)].blend_q15 / 32768.0;
        mx += w * g.positions[std::size_t(p)][i];
        my += w * g.positions[std::size_t(p)][i + 1];
      }
      double sum = 0;
      for (int p = 0; p < d.pass_count; ++p)
        sum += d.passes[std::size_t(p)].blend_q15 / 32768.0 *
               std::hypot(g.positions[std::size_t(p)][i] - mx,
                          g.positions[std::size_t(p)][i + 1] - my);
      worst = std::max(worst, sum / 16.0);
    }
    const float deviation = pass_deviation_px(bank, d);
    // The sampler's positions are each rounded to 1/16 px; pass_deviation_px's are not.
    EXPECT_NEAR(deviation, worst, 0.09) << int(d.pass_count) << " passes";
    if (d.pass_count == 2) {
      EXPECT_LE(deviation, s.weighted_px(d) + 1e-3f) << "the pairs' bound holds for 2 keys";
    }
    multi += d.pass_count > 2 && deviation > 0.1f;
  }
  EXPECT_EQ(multi, 2) << "the frames of 3 and 4 keys have passes apart";
  ASSERT_TRUE(sampler.describe(FrameState{2, 0, 0}, d));
  EXPECT_EQ(pass_deviation_px(bank, d), 0.0f);
  ASSERT_TRUE(sampler.describe(FrameState{1, 2, 16384}, d));
  FrameDescription bad = d;
  bad.passes[1].key = std::uint16_t(bank.key_count());
  EXPECT_EQ(pass_deviation_px(bank, bad), std::numeric_limits<float>::infinity());
  bad = d;
  bad.passes[0].terms[0].pair = std::uint16_t(bank.pair_count());
  EXPECT_EQ(pass_deviation_px(bank, bad), std::numeric_limits<float>::infinity());
}

}  // namespace
}  // namespace talkface::core
