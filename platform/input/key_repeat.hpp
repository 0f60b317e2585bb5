#pragma once
/// \file key_repeat.hpp
/// KeyRepeat: software auto-repeat of the key held last, on a clock given as a parameter (so
/// tests run it on a simulated clock). HID keyboards report state, not repeats; repeating is
/// the host's job, as the kernel's input layer does it for evdev.
///
/// Timing: the k-th repeat (k = 0, 1, ...) of a key pressed at t0 falls at
/// t0 + delay + k / rate, computed from k rather than accumulated, so long holds do not drift.

#include <cstddef>
#include <cstdint>
#include <limits>

namespace talkface::platform::input {

struct RepeatConfig {
  double delay = 0.5;  ///< seconds from press to the first repeat
  double rate = 30;    ///< repeats per second after that; 0 turns repeat off
};

class KeyRepeat {
 public:
  explicit KeyRepeat(RepeatConfig config = {}) : config_(config) {}

  /// `usage` went down at `now`: it becomes the repeating key (a key held before stops
  /// repeating, as on every desktop).
  void press(std::uint8_t usage, double now);
  /// `usage` went up; repeating stops if it was the repeating key.
  void release(std::uint8_t usage);
  void stop() { active_ = false; }

  /// Writes the times of the repeats due in (last call, now] to `times`, at most `max`, and
  /// returns how many. When more than `max` are due (the caller stalled), the rest are
  /// skipped rather than delivered in a burst later.
  std::size_t due(double now, double* times, std::size_t max);

  bool active() const { return active_; }
  std::uint8_t usage() const { return usage_; }
  /// When the next repeat falls; +infinity when no key repeats. For poll(2) timeouts.
  double next_time() const;

 private:
  double time_of(std::uint64_t k) const {
    return t0_ + config_.delay + static_cast<double>(k) / config_.rate;
  }
  RepeatConfig config_;
  bool active_ = false;
  std::uint8_t usage_ = 0;
  double t0_ = 0;
  std::uint64_t next_ = 0;  // index of the next repeat
};

}  // namespace talkface::platform::input
