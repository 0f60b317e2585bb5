#pragma once
/// \file speech_options.hpp
/// How the app speaks (docs/speech.md): the engine, the Flite voice, the volume and the user's
/// pronunciation file; from the config file's [speech] section and the command line. Plain
/// values, so that the config parser needs no speech library.

#include <optional>
#include <string>
#include <string_view>

namespace talkface::app {

/// `--speech`, config `speech =`: Flite's voice, or today's silent path with Klatt's timing.
enum class SpeechEngine { Flite, None };

/// "flite" or "none"; nullopt for anything else.
inline std::optional<SpeechEngine> parse_speech_engine(std::string_view v) {
  if (v == "flite") return SpeechEngine::Flite;
  if (v == "none") return SpeechEngine::None;
  return std::nullopt;
}

struct SpeechOptions {
  SpeechEngine engine = SpeechEngine::Flite;
  std::string voice = "slt";   ///< a built-in voice's name, or the path of a .flitevox file
  int volume = 100;            ///< 0-100: scales the samples
  std::string pronunciations;  ///< user pronunciation file (WORD PH ON EMES); empty: none
};

}  // namespace talkface::app
