#pragma once
/// \file make_face_alignment.hpp
/// make-face's step 1 (docs/make-face.md, Alignment): where each phone of the script is said in
/// the recording. Flite reads the script in three voices (slt, awb, kal16: a woman's, a man's
/// and a diphone voice); each reading's MFCCs are aligned to the recording's by banded DTW; each
/// phone's start and end is the median of the three voices' mapped times. The three readings
/// have the same phones (the one lexicon and phrasing), so phone i is the same phone in each,
/// and one voice's slip at a pause's edge is outvoted by the other two.

#include <string>
#include <variant>
#include <vector>

#include "speech/speech_audio.hpp"
#include "speech_pipeline.hpp"
#include "talkface/core/text/timing_model.hpp"

namespace talkface::app {

struct ScriptAlignment {
  SpokenText reading;                 ///< slt's reading: the words, the phones, their stress
  core::TimedUtterance in_recording;  ///< reading.timed with every time in the recording's
  std::vector<std::string> voices;    ///< the voices aligned
  std::vector<double> costs;          ///< each voice's DTW mean cost, in [0, 2]
  double cost = 0;                    ///< the median of costs
  /// Per voice, its cost over its cost against the recording played backwards; then their
  /// median. About 1 when the recording is not a reading of the script.
  std::vector<double> ratios;
  double ratio = 0;
};

/// The cost ratio above which the recording is not a reading of the script. An absolute cost
/// would depend on the voice, the microphone and the room; the ratio to the same recording
/// played backwards does not. Measured (docs/make-face.md): a reading of the script by another
/// voice (rms, the round trip) 0.57, the median of the three voices; another script 0.97; the
/// script's first half against a reading of all of it 0.93. A person against Flite's voices may
/// well score higher than a Flite voice does: to be measured on real recordings.
inline constexpr double kMaxCostRatio = 0.85;

struct AlignmentFailure {
  int exit_code = 0;
  std::string message;
};

/// Seconds as people read them in make-face's messages and report: "51.97".
std::string seconds_text(double s);

/// Aligns `script` to `sound` (mono, 16 kHz). `video` and `script_name` name the inputs in
/// errors: a script with no words, a recording too short for it, one that does not match it
/// (its cost named), a sound too short for MFCCs.
std::variant<ScriptAlignment, AlignmentFailure> align_script(const std::string& script,
                                                             const std::string& script_name,
                                                             const std::string& data_dir,
                                                             const platform::SpeechAudio& sound,
                                                             const std::string& video);

}  // namespace talkface::app
