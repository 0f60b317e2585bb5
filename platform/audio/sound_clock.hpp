#pragma once
/// \file sound_clock.hpp
/// The sound's clock, as mpv keeps it: what a listener hears at a given instant is the frames
/// handed to the device minus those still queued in it (snd_pcm_delay), moved on by the time
/// since that reading. Pure integer arithmetic on frame counts and CLOCK_MONOTONIC
/// nanoseconds, tested without a device (tests/platform/sound_clock_test.cpp).
///
/// Why this clock: the device's crystal, not the CPU's, decides when a sample is heard. A
/// mouth timed by the frame clock drifts from the voice by the crystals' difference (100 ppm
/// is 60 ms over ten minutes); a mouth timed by readings of the device cannot, since every
/// reading restarts from the device's own count and only the time since the last reading
/// (one period, about 10 ms) is extrapolated.

#include <algorithm>
#include <cstdint>

namespace talkface::platform::audio {

/// One reading of the device during an utterance.
struct DeviceReading {
  std::int64_t written = 0;  ///< frames of the utterance handed to the device so far
  std::int64_t delay = 0;    ///< frames of those not yet heard (snd_pcm_delay), >= 0
  std::int64_t at_ns = 0;    ///< CLOCK_MONOTONIC when `delay` was read
  bool running = false;      ///< the device was playing: the position moves on after at_ns
};

/// Frames of the utterance heard at `when_ns` (the predicted flip of the frame being made):
/// written - delay, plus the frames played between the reading and `when_ns` when the device
/// runs, clamped to [0, written] (sound not yet written cannot have been heard). `rate` in Hz.
inline std::int64_t heard_frames(const DeviceReading& r, int rate, std::int64_t when_ns) {
  std::int64_t pos = r.written - std::max<std::int64_t>(r.delay, 0);
  if (r.running && rate > 0) pos += (when_ns - r.at_ns) * rate / 1000000000LL;
  return std::clamp<std::int64_t>(pos, 0, r.written);
}

/// The same in seconds of the utterance: the time its track is sampled at.
inline double heard_seconds(const DeviceReading& r, int rate, std::int64_t when_ns) {
  return rate > 0 ? double(heard_frames(r, rate, when_ns)) / double(rate) : 0.0;
}

}  // namespace talkface::platform::audio
