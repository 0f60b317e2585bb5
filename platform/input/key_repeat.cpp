#include "input/key_repeat.hpp"

#include <cmath>

namespace talkface::platform::input {

void KeyRepeat::press(std::uint8_t usage, double now) {
  active_ = config_.rate > 0;
  usage_ = usage;
  t0_ = now;
  next_ = 0;
}

void KeyRepeat::release(std::uint8_t usage) {
  if (active_ && usage == usage_) active_ = false;
}

double KeyRepeat::next_time() const {
  return active_ ? time_of(next_) : std::numeric_limits<double>::infinity();
}

std::size_t KeyRepeat::due(double now, double* times, std::size_t max) {
  std::size_t n = 0;
  if (!active_) return 0;
  while (time_of(next_) <= now) {
    if (n == max) {
      // Skip to the first repeat after now: k > (now - t0 - delay) * rate.
      const double k = std::floor((now - t0_ - config_.delay) * config_.rate) + 1;
      next_ = k > static_cast<double>(next_) ? static_cast<std::uint64_t>(k) : next_ + 1;
      while (time_of(next_) <= now) ++next_;  // rounding of the floor above
      break;
    }
    times[n++] = time_of(next_);
    ++next_;
  }
  return n;
}

}  // namespace talkface::platform::input
