#pragma once
/// \file frame_timing.hpp
/// FrameTiming: what a display backend tells the frame it is about to make. Every backend (KMS,
/// headless) fills the same fields, so the one frame loop (firmware_app/cmd_run.cpp) and what
/// later samples against it (the sound's clock, wall-clock pacing) never ask which backend runs.

#include <time.h>

#include <cstdint>

namespace talkface::platform::display {

/// One frame's timing. Nanosecond times are CLOCK_MONOTONIC (the kernel's page-flip timestamps
/// are on that clock); `clock_s` and `input_s` are on the kiosk clock the backend runs.
struct FrameTiming {
  std::uint64_t index = 0;  ///< 0 for the first frame
  /// When this frame should be presented, CLOCK_MONOTONIC. KMS: the predicted flip (the last
  /// flip plus whole periods). Headless: when the frame is made (it is presented by being
  /// written; nothing paces it).
  std::int64_t predicted_flip_ns = 0;
  std::int64_t last_flip_ns = 0;     ///< the last completed presentation (0 before the first)
  std::int64_t period_ns = 0;        ///< the refresh period (headless: 1 / fps)
  std::uint64_t missed_vblanks = 0;  ///< so far: frames that took longer than a period
  int width = 0, height = 0;         ///< framebuffer size, pixels
  /// The kiosk clock, seconds, at which this frame is seen: the track is sampled here. KMS: the
  /// predicted flip; headless: index / fps, a simulated clock, so a script gives the same video
  /// however fast the machine draws.
  double clock_s = 0;
  /// The kiosk clock now, seconds: input due up to here is fed in before the frame. KMS: the
  /// monotonic time the frame starts; headless: clock_s.
  double input_s = 0;
};

/// CLOCK_MONOTONIC now, nanoseconds: the clock of FrameTiming's nanosecond fields.
inline std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace talkface::platform::display
