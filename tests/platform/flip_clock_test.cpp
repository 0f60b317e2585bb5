// FlipClock: missed vblanks from flip timestamps, and the predicted flip time, on a simulated
// display whose vblanks come from a table or from a slightly-off refresh rate.

#include "display/flip_clock.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>

namespace talkface::platform::display {
namespace {

constexpr std::int64_t kP = 16666667;  // 60 Hz
constexpr std::int64_t kT0 = 5'000'000'000;

TEST(FlipClock, BeforeTheFirstFlipPredictsNow) {
  FlipClock c(kP);
  EXPECT_FALSE(c.has_flipped());
  EXPECT_EQ(c.predict(123456789), 123456789);
  EXPECT_EQ(c.last_flip_ns(), 0);
}

struct FlipCase {
  std::int64_t gap;      // since the previous flip
  std::uint32_t missed;  // vblanks missed before it
};

TEST(FlipClock, CountsMissedVblanksFromTimestamps) {
  const FlipCase flips[] = {
      {kP, 0},
      {kP + 50'000, 0},  // 50 us of timestamp jitter is still the next vblank
      {kP - 90'000, 0},
      {2 * kP, 1},       // one vblank with no new frame
      {3 * kP - 100'000, 2},
      {kP + kP / 2 - 1, 0},  // under 1.5 periods rounds to one period
      {kP + kP / 2 + 1, 1},  // over rounds to two
  };
  FlipClock c(kP);
  EXPECT_EQ(c.on_flip(kT0), 0u);  // the first flip has nothing to be late against
  std::int64_t t = kT0;
  std::uint64_t total = 0;
  for (const auto& f : flips) {
    t += f.gap;
    EXPECT_EQ(c.on_flip(t), f.missed) << f.gap;
    EXPECT_EQ(c.last_flip_ns(), t);
    total += f.missed;
  }
  EXPECT_EQ(c.missed(), total);
  EXPECT_EQ(total, 4u);
  EXPECT_EQ(c.flips(), 8u);
}

TEST(FlipClock, IgnoresTimestampsThatDoNotMoveForward) {
  FlipClock c(kP);
  c.on_flip(kT0);
  c.on_flip(kT0 + kP);
  EXPECT_EQ(c.on_flip(kT0 + kP), 0u);
  EXPECT_EQ(c.on_flip(kT0), 0u);
  EXPECT_EQ(c.ignored(), 2u);
  EXPECT_EQ(c.last_flip_ns(), kT0 + kP);
  EXPECT_EQ(c.flips(), 2u);
}

struct PredictCase {
  std::int64_t now_after_last;
  std::int64_t want_after_last;
};

TEST(FlipClock, PredictsTheFirstVblankAfterNow) {
  const PredictCase cases[] = {
      {0, kP},
      {1'000'000, kP},
      {kP - 1, kP},
      {kP, 2 * kP},  // at the vblank itself that vblank is gone
      {kP + 1, 2 * kP},
      {2 * kP + kP / 2, 3 * kP},
      {10 * kP, 11 * kP},
      {-1'000, kP},  // a caller's clock read before the event's time: still the next vblank
  };
  FlipClock c(kP);
  c.on_flip(kT0);
  for (const auto& p : cases) EXPECT_EQ(c.predict(kT0 + p.now_after_last), kT0 + p.want_after_last) << p.now_after_last;
}

// A display whose real refresh differs from the nominal one by `ppm`, and a renderer whose
// frame times come from a fixed pseudo-random sequence, some longer than a period. Each frame
// is drawn right after the previous flip and shown at the first vblank after it is queued.
struct SimResult {
  std::int64_t max_error_first_half = 0;  // |predicted - shown| over frames that were on time
  std::int64_t max_error_second_half = 0;
  std::uint64_t late_frames = 0;    // render took longer than the time to the predicted vblank
  std::uint64_t missed_vblanks = 0;  // as the simulation counts them
  std::uint64_t clock_missed = 0;    // as FlipClock counts them
};

SimResult simulate(std::int64_t real_period, int frames, int late_every) {
  FlipClock c(kP);
  SimResult r;
  std::int64_t phase = kT0;
  auto next_vblank_after = [&](std::int64_t t) { return phase + ((t - phase) / real_period + 1) * real_period; };
  std::int64_t last = phase;
  c.on_flip(last);
  std::uint32_t seed = 12345;
  for (int i = 0; i < frames; ++i) {
    seed = seed * 1664525u + 1013904223u;
    const std::int64_t wake = 200'000 + (seed >> 20) % 300'000;         // 0.2-0.5 ms event latency
    std::int64_t render = 2'000'000 + (seed >> 8) % 8'000'000;            // 2-10 ms
    if (late_every > 0 && i % late_every == late_every - 1) render += kP;  // a slow frame
    const std::int64_t now = last + wake;
    const std::int64_t predicted = c.predict(now);
    const std::int64_t shown = next_vblank_after(now + render);
    if (shown == next_vblank_after(now)) {
      const std::int64_t err = std::llabs(predicted - shown);
      auto& m = i < frames / 2 ? r.max_error_first_half : r.max_error_second_half;
      if (err > m) m = err;
    } else {
      ++r.late_frames;
    }
    r.missed_vblanks += static_cast<std::uint64_t>((shown - last + real_period / 2) / real_period - 1);
    c.on_flip(shown);
    last = shown;
  }
  r.clock_missed = c.missed();
  return r;
}

TEST(FlipClock, PredictionIsExactWhenTheDisplayKeepsItsNominalRate) {
  const SimResult r = simulate(kP, 36000, 0);  // ten minutes at 60 Hz
  EXPECT_EQ(r.late_frames, 0u);
  EXPECT_EQ(r.max_error_first_half, 0);
  EXPECT_EQ(r.max_error_second_half, 0);
  EXPECT_EQ(r.clock_missed, 0u);
}

TEST(FlipClock, SlowFramesCostVblanksNotDrift) {
  const SimResult r = simulate(kP, 36000, 7);
  EXPECT_GT(r.late_frames, 5000u);
  EXPECT_EQ(r.clock_missed, r.missed_vblanks);
  EXPECT_GT(r.clock_missed, 0u);
  EXPECT_EQ(r.max_error_first_half, 0);  // frames that made it are exactly where predicted
  EXPECT_EQ(r.max_error_second_half, 0);
}

TEST(FlipClock, AnOffRateDisplayGivesABoundedErrorThatDoesNotGrow) {
  // 0.1% slow: a frame counter times the nominal period would be off by 36000 * 16.7 us = 0.6 s
  // after ten minutes. Re-anchored at every flip, the error stays one period's difference.
  const std::int64_t real = kP + kP / 1000;
  const SimResult r = simulate(real, 36000, 0);
  EXPECT_LE(r.max_error_first_half, real - kP);
  EXPECT_LE(r.max_error_second_half, real - kP);
  EXPECT_GT(r.max_error_second_half, 0);
  EXPECT_EQ(r.clock_missed, 0u);
}

}  // namespace
}  // namespace talkface::platform::display
