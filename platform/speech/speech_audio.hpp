#pragma once
/// \file speech_audio.hpp
/// The voice of one utterance as the synthesiser made it: 16-bit mono PCM at the voice's own
/// rate (16 kHz for Flite's slt, awb, rms and kal16). Empty (rate 0, no samples) when the
/// speech engine is `none`. Sample 0 is time 0 of the utterance's track.

#include <cstdint>
#include <vector>

namespace talkface::platform {

struct SpeechAudio {
  int sample_rate = 0;                ///< samples per second; 0 when there is no audio
  std::vector<std::int16_t> samples;  ///< mono

  /// Seconds of sound.
  double duration() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0.0; }
};

}  // namespace talkface::platform
