#pragma once
/// \file flip_clock.hpp
/// FlipClock: the display's clock, driven by page-flip completion times from the kernel, and
/// the prediction of when the frame being drawn will reach the screen. Pure arithmetic on
/// nanosecond counts (CLOCK_MONOTONIC in use), tested without a display.
///
/// Why predict: a frame drawn after flip N is scanned out at the next vblank, one refresh
/// period after flip N at the earliest. Sampling the speech track at that time (rather than at
/// the time of drawing) keeps mouth and sound together whatever the render time, and sampling
/// at kernel timestamps (not at a free-running counter of frames) means a missed vblank costs
/// one repeated frame, never a drift.

#include <cstdint>

namespace talkface::platform::display {

class FlipClock {
 public:
  /// `period_ns`: the refresh period of the mode (refresh_period_ns), > 0.
  explicit FlipClock(std::int64_t period_ns) : period_ns_(period_ns > 0 ? period_ns : 1) {}

  /// Records a flip that completed at `t_ns`. Returns the vblanks missed since the previous
  /// flip (0 when it came one period later, 1 when two periods later, ...). A timestamp not
  /// after the previous one is ignored (returns 0) and counted in ignored().
  std::uint32_t on_flip(std::int64_t t_ns);

  /// When a frame drawn at `now_ns` will be on screen: the first vblank (last flip + k periods,
  /// k >= 1) after `now_ns`. Before any flip: `now_ns` (the first frame goes out with the
  /// modeset, whose time is not known in advance).
  std::int64_t predict(std::int64_t now_ns) const;

  std::int64_t period_ns() const { return period_ns_; }
  bool has_flipped() const { return flips_ > 0; }
  /// The last flip's time (0 before the first).
  std::int64_t last_flip_ns() const { return last_ns_; }
  /// Flips recorded.
  std::uint64_t flips() const { return flips_; }
  /// Vblanks missed in total (frames that took longer than a period).
  std::uint64_t missed() const { return missed_; }
  /// Timestamps ignored for not moving forward.
  std::uint64_t ignored() const { return ignored_; }

 private:
  std::int64_t period_ns_;
  std::int64_t last_ns_ = 0;
  std::uint64_t flips_ = 0;
  std::uint64_t missed_ = 0;
  std::uint64_t ignored_ = 0;
};

inline std::uint32_t FlipClock::on_flip(std::int64_t t_ns) {
  if (flips_ > 0 && t_ns <= last_ns_) {
    ++ignored_;
    return 0;
  }
  std::uint32_t missed = 0;
  if (flips_ > 0) {
    // Periods elapsed, rounded to nearest: timestamps jitter by microseconds around vblanks.
    const std::int64_t periods = (t_ns - last_ns_ + period_ns_ / 2) / period_ns_;
    if (periods > 1) missed = static_cast<std::uint32_t>(periods - 1);
  }
  missed_ += missed;
  last_ns_ = t_ns;
  ++flips_;
  return missed;
}

inline std::int64_t FlipClock::predict(std::int64_t now_ns) const {
  if (flips_ == 0) return now_ns;
  std::int64_t k = 1;
  if (now_ns >= last_ns_ + period_ns_) k = (now_ns - last_ns_) / period_ns_ + 1;
  return last_ns_ + k * period_ns_;
}

}  // namespace talkface::platform::display
