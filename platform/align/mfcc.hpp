#pragma once
/// \file mfcc.hpp
/// MFCC features of a sound, through aubio (Debian libaubio-dev): aubio_pvoc's Hann-windowed
/// FFT frames, then aubio_mfcc's 40-band mel filter bank (Slaney's Auditory Toolbox layout,
/// 133 Hz to 6.9 kHz), log and DCT. They are what make-face's alignment compares: Flite's
/// synthetic reading of the script against the speaker's recording (docs/make-face.md,
/// Alignment). Pure: samples in, numbers out, no files.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "talkface/core/result.hpp"

namespace talkface::platform::align {

/// How the sound is cut into frames. The defaults are speech recognition's usual 25 ms frames
/// every 10 ms: 25 ms spans two or three pitch periods of a low voice (about 100 Hz), so the
/// mel bands smooth the harmonics away and keep the vocal tract's shape, while a phone (30 ms
/// and up) still gives several frames; the 10 ms hop is the alignment's resolution, and a
/// minute of sound is 6,000 frames.
struct MfccOptions {
  double window_s = 0.025;     ///< frame length, seconds
  double hop_s = 0.010;        ///< frame step, seconds
  unsigned filters = 40;       ///< mel bands (40: Slaney's layout, which needs ≥ 16 kHz)
  unsigned coefficients = 13;  ///< cepstral coefficients kept, c0 (the loudness) first
  /// The spectrum is floored this many dB under a full-scale sine at the sound's peak level
  /// (HTK's silence floor is 50 dB under the peak; 60 dB keeps weak fricatives, measured in
  /// flite_alignment_test): Flite's pauses are digital zeros and a recording's are a room's hiss,
  /// and both must become the same flat frames, or the alignment stretches a quiet phone over the
  /// speaker's pause instead of Flite's.
  double floor_db = 60;
};

/// One sound's MFCCs, frame by frame.
struct MfccFeatures {
  int sample_rate = 0;           ///< of the sound they were made from, Hz
  std::size_t window = 0;        ///< frame length, samples
  std::size_t hop = 0;           ///< frame step, samples
  std::size_t coefficients = 0;  ///< per frame
  std::size_t samples = 0;       ///< length of the sound, samples
  std::size_t first_end = 0;     ///< the sample frame 0 ends before
  std::vector<float> values;     ///< frames() × coefficients, frame after frame

  std::size_t frames() const { return coefficients ? values.size() / coefficients : 0; }
  /// The coefficients of frame k (k < frames()).
  std::span<const float> frame(std::size_t k) const {
    return {values.data() + k * coefficients, coefficients};
  }
  /// The frame step in seconds.
  double hop_s() const { return double(hop) / sample_rate; }
  /// The time of frame k's centre, seconds from the sound's start. aubio_pvoc slides its
  /// window over the sound a hop at a time, so frame k ends at first_end + k · hop.
  double frame_time(std::size_t k) const {
    return (double(first_end + k * hop) - 0.5 * double(window)) / sample_rate;
  }
  /// The sound's length, seconds.
  double duration_s() const { return double(samples) / sample_rate; }
};

/// The MFCCs of 16-bit mono samples at `sample_rate` Hz: one frame per whole hop of sound.
/// `name` names the sound in errors ("recording.mp4: ..."). Errors: no samples; fewer samples
/// than one frame; a rate below 16 kHz (the top mel band ends at 6.9 kHz) or above 192 kHz;
/// options out of range.
core::Result<MfccFeatures> compute_mfcc(std::span<const std::int16_t> samples, int sample_rate,
                                        std::string_view name, const MfccOptions& options = {});

}  // namespace talkface::platform::align
