#include "text_input.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <map>

#include "data_paths.hpp"
#include "exit_codes.hpp"

namespace talkface::app {

void TextInput::add_to(CLI::App& app, bool positional) {
  if (positional)
    app.add_option("TEXT", text, "The text to say; '-' reads it from standard input")->required();
  else
    app.add_option("--text", text, "The text to say; '-' reads it from standard input")->required();
  app.add_option(
      "--data-dir", data_dir,
      "Folder with lexicon.bin and lts.bin (default: build tree or /usr/share/talkface)");
  app.add_option("--max-chars", max_chars, "Longer text is cut at a word boundary")
      ->check(CLI::Range(std::size_t(1), std::size_t(1000000)))
      ->capture_default_str();
  app.add_option("--wpm", wpm, "Speech rate in words per minute")
      ->check(CLI::Range(60.0, 400.0))
      ->capture_default_str();
  add_speech_options(app, speech);
}

void add_speech_options(CLI::App& app, SpeechOptions& options) {
  static const std::map<std::string, SpeechEngine> kEngines{{"flite", SpeechEngine::Flite},
                                                            {"none", SpeechEngine::None}};
  app.add_option("--speech", options.engine,
                 "Speech engine: flite (the voice) or none (silent, Klatt's timing)")
      ->transform(CLI::CheckedTransformer(kEngines, CLI::ignore_case).description(""))
      ->type_name("flite|none");  // the help names the words, not the enum's values
  app.add_option("--voice", options.voice,
                 "Flite voice: slt, awb, rms, kal16, or the path of a .flitevox file")
      ->check(CLI::Validator(
          [](std::string& v) {
            const auto ok = platform::speech::FliteVoice::check_name(v);
            return ok ? std::string() : ok.error().message;
          },
          "VOICE"))
      ->capture_default_str();
  app.add_option("--pronunciations", options.pronunciations,
                 "File of WORD PH ON EMES lines (CMU phonemes) said over both engines");
}

std::optional<SpokenText> TextInput::speak(const char* who, int& exit_code) const {
  auto pipeline = SpeechPipeline::load(app::data_dir(data_dir), speech);
  if (!pipeline) {
    std::fprintf(stderr, "%s: %s\n", who, pipeline.error().message.c_str());
    exit_code = kExitData;
    return std::nullopt;
  }
  std::string input = text;
  if (input == "-")
    input.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  core::NormalizeOptions norm;
  norm.max_chars = max_chars;
  core::TimingOptions timing;
  timing.words_per_minute = wpm;
  SpokenText s = pipeline.value().speak(input, norm, timing);
  if (s.normalized.truncated)
    std::fprintf(stderr,
                 "%s: text of %zu characters cut at a word boundary before %zu (--max-chars)\n",
                 who, s.normalized.input_chars, max_chars);
  exit_code = kExitOk;
  return s;
}

}  // namespace talkface::app
