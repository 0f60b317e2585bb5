#pragma once
/// \file text_input.hpp
/// The options every text-speaking subcommand shares (TEXT or '-', --data-dir, --max-chars,
/// --wpm, --speech, --voice, --pronunciations), added to a CLI11 app, and the step that turns
/// them into a spoken track and its voice.

#include <optional>
#include <string>

#include "speech_pipeline.hpp"

// Forward-declared: the options are added in the .cpp, so that every file that includes this
// header does not parse CLI11 (about a fifth of a translation unit's compile time here).
namespace CLI {
class App;
}  // namespace CLI

namespace talkface::app {

struct TextInput {
  std::string text;  ///< the TEXT argument; "-" reads standard input
  std::string data_dir;
  std::size_t max_chars = 1000;
  double wpm = 165;
  SpeechOptions speech;

  /// Adds TEXT (positional when `positional`, else --text), --data-dir, --max-chars, --wpm,
  /// --speech, --voice and --pronunciations. An unknown voice is a parse error (exit 2).
  void add_to(CLI::App& app, bool positional = true);

  /// Loads the pipeline and speaks the text. On failure prints the reason (prefixed with
  /// `who`) and sets `exit_code`.
  std::optional<SpokenText> speak(const char* who, int& exit_code) const;
};

/// Adds --speech flite|none, --voice NAME|FILE and --pronunciations FILE over `options`.
void add_speech_options(CLI::App& app, SpeechOptions& options);

}  // namespace talkface::app
