#pragma once
/// \file fade.hpp
/// The fade-out on stop (barge-in): a linear ramp to silence over the first frames of what
/// was still to be heard, so that cutting a voice mid-word makes no click.

#include <cstddef>
#include <cstdint>
#include <span>

namespace talkface::platform::audio {

/// The longest fade: the bound is 20 ms; 15 ms leaves room for the period in flight.
inline constexpr double kFadeSeconds = 0.015;

/// Scales `samples` (mono) from full gain at [0] down to zero at [size - 1]. Pure; no
/// allocation.
inline void fade_to_silence(std::span<std::int16_t> samples) {
  const std::size_t n = samples.size();
  if (n == 0) return;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t gain = std::int64_t(n - 1 - i);  // of n - 1 (n == 1: silence)
    samples[i] = std::int16_t(n > 1 ? std::int64_t(samples[i]) * gain / std::int64_t(n - 1) : 0);
  }
}

}  // namespace talkface::platform::audio
