// The sound's clock (platform/audio/sound_clock.hpp) against a simulated device whose crystal
// runs 100 ppm fast of the monotonic clock: the writer wakes about once a period (with jitter),
// fills the buffer and reads the delay; frames at 60 Hz ask what is heard at their flip. Over
// ten simulated minutes the clock stays within two frames of sound of the truth, while the
// frame clock (time since the start) drifts by the crystals' difference.
#include "audio/sound_clock.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace talkface::platform::audio {
namespace {

constexpr int kRate = 16000;                          // the rate asked for
constexpr double kDeviceRate = 16000 * 1.0001;        // what the card really plays, per second
constexpr std::int64_t kPeriod = 200, kBuffer = 800;  // frames
constexpr std::int64_t kFlipNs = 16666667;            // 60 Hz frames
constexpr std::int64_t kMinuteNs = 60'000'000'000;

struct Utterance {
  std::int64_t start_ns, frames;
};

struct Drift {
  double sound_max_ms = 0;  // |heard_frames - truth| at any flip
  double sound_last_minute_ms = 0;
  double frame_clock_max_ms = 0;  // |(flip - start) * rate - truth|
};

// Frames the device has played of an utterance at t: its own count, not the CPU's.
std::int64_t played(const Utterance& u, std::int64_t t) {
  if (t <= u.start_ns) return 0;
  return std::min(u.frames, std::int64_t(double(t - u.start_ns) * kDeviceRate / 1e9));
}

Drift simulate(const std::vector<Utterance>& utterances) {
  Drift d;
  std::uint32_t rng = 12345;
  auto jitter_ns = [&] {  // the writer's wake-up is late by 0..3 ms
    rng = rng * 1664525u + 1013904223u;
    return std::int64_t(rng % 3'000'000u);
  };
  const Utterance& last = utterances.back();
  const std::int64_t end = last.start_ns + std::int64_t(double(last.frames) / kDeviceRate * 1e9);
  for (const Utterance& u : utterances) {
    DeviceReading r;
    std::int64_t next_wake = u.start_ns, written = 0;
    const std::int64_t heard_end_ns =
        u.start_ns + std::int64_t(double(u.frames) / kDeviceRate * 1e9) + 1;
    for (std::int64_t flip = u.start_ns; flip < std::min(end, heard_end_ns); flip += kFlipNs) {
      const std::int64_t frame_made = flip - kFlipNs;  // a frame is made a period before it shows
      while (next_wake <= frame_made) {                // the writer's wake-ups up to now
        const std::int64_t heard = played(u, next_wake);
        const std::int64_t room = kBuffer - (written - heard);  // whole periods are written
        written = std::min(u.frames, written + room / kPeriod * kPeriod);
        r = DeviceReading{written, written - heard, next_wake, heard < written};
        next_wake += std::int64_t(double(kPeriod) / kRate * 1e9) + jitter_ns();
      }
      const std::int64_t truth = played(u, flip);
      const double err_ms = double(heard_frames(r, kRate, flip) - truth) * 1000.0 / kRate;
      // Only while the writer keeps ahead of the device is the sound's position known; that
      // is all of the utterance once it has begun.
      if (r.written == 0) continue;
      d.sound_max_ms = std::max(d.sound_max_ms, std::abs(err_ms));
      if (flip > end - kMinuteNs)
        d.sound_last_minute_ms = std::max(d.sound_last_minute_ms, std::abs(err_ms));
      const double frame_clock = double(flip - u.start_ns) * kRate / 1e9;
      if (truth < u.frames)
        d.frame_clock_max_ms =
            std::max(d.frame_clock_max_ms, std::abs(frame_clock - double(truth)) * 1000.0 / kRate);
    }
  }
  return d;
}

TEST(SoundClockTest, TenMinutesOfOneSoundDoNotDrift) {
  const Drift d = simulate({{0, std::int64_t(600.0 * kRate)}});
  // Two frames of sound (0.125 ms): the rounding of the device's count and the extrapolation
  // over one period at the nominal rate.
  EXPECT_LE(d.sound_max_ms, 0.125);
  EXPECT_LE(d.sound_last_minute_ms, 0.125);
  // The frame clock, the check that the test can see drift at all: 100 ppm of ten minutes.
  EXPECT_GT(d.frame_clock_max_ms, 55.0);
}

TEST(SoundClockTest, TenMinutesOfUtterancesDoNotDrift) {
  std::vector<Utterance> us;
  std::uint32_t rng = 7;
  for (std::int64_t t = 0; t < 10 * kMinuteNs;) {
    rng = rng * 1664525u + 1013904223u;
    const std::int64_t frames = kRate / 2 + std::int64_t(rng % (8u * kRate));  // 0.5-8.5 s
    us.push_back({t, frames});
    t += frames * 1'000'000'000LL / kRate + 300'000'000 + std::int64_t(rng % 2'000'000'000u);
  }
  const Drift d = simulate(us);
  EXPECT_LE(d.sound_max_ms, 0.125);
  EXPECT_LE(d.sound_last_minute_ms, 0.125);
}

// An underrun as AlsaOutput meets it: the writer is starved for `starve_ns` (the guest's audio
// thread not scheduled, as under TCG), the card plays what it holds and runs dry; the writer's
// next write fails, snd_pcm_recover prepares the device (nothing queued: delay 0), the failed
// block is written again and the card starts from the sample after the last it played. The
// clock at every flip against what the card has played.
struct Underrun {
  double clock_max_ms = 0;      // |heard_frames - what the card played|, largest
  double unclamped_max_ms = 0;  // the same for a reading moved on without the clamp to `written`
  double dry_ms = 0;            // how long the card was dry
};

Underrun underrun(std::int64_t starve_from_ns, std::int64_t starve_ns) {
  const std::int64_t frames = 4 * kRate, period_ns = kPeriod * 1'000'000'000LL / kRate;
  std::int64_t written = 0, played_before = 0, run_start = 0;  // the card's current run
  bool running = false;
  auto played = [&](std::int64_t t) {  // the card's count: it stops when it runs dry
    if (!running) return played_before;
    return std::min<std::int64_t>(written,
                                  played_before + (t - run_start) * kRate / 1'000'000'000LL);
  };
  DeviceReading r;
  Underrun u;
  std::int64_t wake = 0, flip = 0;
  while (played(flip) < frames) {
    for (; wake <= flip - kFlipNs; wake += period_ns) {  // the writer's wake-ups before the frame
      if (wake >= starve_from_ns && wake < starve_from_ns + starve_ns) continue;
      if (running && played(wake) >= written) {  // dry: the write fails with EPIPE, recovered
        u.dry_ms +=
            double(wake - (run_start + (written - played_before) * 1'000'000'000LL / kRate)) / 1e6;
        played_before = written;
        running = false;
      }
      // Blocking writes of a period fill the buffer; a reading after each.
      for (std::int64_t block = std::min(kPeriod, frames - written);
           block > 0 && written - played(wake) + block <= kBuffer;
           block = std::min(kPeriod, frames - written)) {
        const std::int64_t heard = played(wake);
        written += block;
        if (!running) {  // the start threshold is one period: the card starts on this write
          played_before = heard;
          run_start = wake;
          running = true;
        }
        r = DeviceReading{written, written - played(wake), wake, true};
      }
    }
    if (r.written > 0) {
      const auto ms = [&](std::int64_t frames_heard) {
        return std::abs(double(frames_heard - played(flip))) * 1000.0 / kRate;
      };
      u.clock_max_ms = std::max(u.clock_max_ms, ms(heard_frames(r, kRate, flip)));
      const std::int64_t unclamped =
          r.written - r.delay + (flip - r.at_ns) * kRate / 1'000'000'000LL;
      u.unclamped_max_ms = std::max(u.unclamped_max_ms, ms(unclamped));
    }
    flip += kFlipNs;
  }
  return u;
}

TEST(SoundClockTest, AnUnderrunHoldsTheLipsWithTheSound) {
  // Starved for 0.3 s, 0.7 s and 1.5 s mid-utterance: the card holds (silent, or replaying its
  // stale buffer) and the clock holds with it, at the last sample written; when writing
  // resumes both go on from there. Never more than a frame of sound apart, before or after.
  for (const std::int64_t starve_ms : {300, 700, 1500}) {
    SCOPED_TRACE(starve_ms);
    const Underrun u = underrun(1'000'000'000, starve_ms * 1'000'000);
    // The card ran dry for the starvation less what it held (at most the 50 ms buffer).
    EXPECT_GE(u.dry_ms, double(starve_ms) - 50.0 - 12.5);
    EXPECT_LE(u.clock_max_ms, 0.125);
    // The check that the test sees a slip at all: a clock moved on through the gap would put the
    // lips ahead of the held sound by about the gap.
    EXPECT_GT(u.unclamped_max_ms, double(starve_ms) - 100.0);
  }
}

struct HeardCase {
  const char* what;
  DeviceReading r;
  std::int64_t when_ns;
  std::int64_t frames;
};

TEST(SoundClockTest, HeardFramesTable) {
  const HeardCase cases[] = {
      {"nothing written", {0, 0, 0, false}, 1'000'000'000, 0},
      {"queued, not started", {800, 800, 0, false}, 50'000'000, 0},
      {"running, at the reading", {1600, 800, 1000, true}, 1000, 800},
      {"running, 10 ms on", {1600, 800, 0, true}, 10'000'000, 960},
      {"running past what was written", {1600, 800, 0, true}, 1'000'000'000, 1600},
      {"stopped after the end", {1600, 0, 0, false}, 5'000'000'000, 1600},
      {"a flip before the reading", {1600, 800, 20'000'000, true}, 0, 480},
      {"negative delay read as none", {100, -5, 0, false}, 0, 100},
  };
  for (const HeardCase& c : cases) {
    SCOPED_TRACE(c.what);
    EXPECT_EQ(heard_frames(c.r, kRate, c.when_ns), c.frames);
  }
  EXPECT_DOUBLE_EQ(heard_seconds({1600, 0, 0, false}, kRate, 0), 0.1);
  EXPECT_DOUBLE_EQ(heard_seconds({1600, 0, 0, false}, 0, 0), 0.0);
}

}  // namespace
}  // namespace talkface::platform::audio
