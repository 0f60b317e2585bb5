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
};

/// The alignment's mean frame cost above which the recording is not a reading of the script.
/// Measured (docs/make-face.md): readings of the script 0.21-0.26; another script 0.36 and up.
inline constexpr double kMaxAlignmentCost = 0.32;

struct AlignmentFailure {
  int exit_code = 0;
  std::string message;
};

/// Aligns `script` to `sound` (mono, 16 kHz). `video` and `script_name` name the inputs in
/// errors: a script with no words, a recording too short for it, one that does not match it
/// (its cost named), a sound too short for MFCCs.
std::variant<ScriptAlignment, AlignmentFailure> align_script(const std::string& script,
                                                             const std::string& script_name,
                                                             const std::string& data_dir,
                                                             const platform::SpeechAudio& sound,
                                                             const std::string& video);

}  // namespace talkface::app
