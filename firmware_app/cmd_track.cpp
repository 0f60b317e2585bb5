// talkface track TEXT [--format json|tsv] [--wpm N] [--audio F.wav]: the timed viseme track. The
// JSON has the shape of Rhubarb Lip Sync's output (metadata, then mouthCues with start, end and
// value) plus the phoneme of each cue, so tools that read Rhubarb can read it. With --audio the
// voice is written as a WAV and named in metadata.soundFile, as Rhubarb does for its input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "io/output_check.hpp"
#include "speech/wav_writer.hpp"
#include "text_input.hpp"

namespace talkface::app {
namespace {

std::string sv(std::string_view s) { return std::string(s); }

// Seconds rounded to the millisecond, as Rhubarb prints them; keeps golden files stable.
double ms(double t) { return double(static_cast<long long>(t * 1000.0 + 0.5)) / 1000.0; }

}  // namespace

int cmd_track(int argc, char** argv) {
  CLI::App app{"Print the timed viseme track of TEXT", "talkface track"};
  TextInput in;
  in.add_to(app);
  std::string format = "json";
  app.add_option("--format", format, "Output format")
      ->check(CLI::IsMember({"json", "tsv"}))
      ->capture_default_str();
  std::string audio;
  app.add_option("--audio", audio, "Write the voice to this WAV file (not with --speech none)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (!audio.empty() && in.speech.engine == SpeechEngine::None) {
    std::fprintf(stderr, "talkface track: --audio needs a voice; --speech none has no sound\n");
    return kExitUsage;
  }
  if (!audio.empty()) {
    if (auto ok = platform::check_output_file(audio); !ok.ok()) {
      std::fprintf(stderr, "talkface track: %s\n", ok.error().message.c_str());
      return kExitOutput;
    }
  }
  int code = kExitOk;
  const auto spoken = in.speak("talkface track", code);
  if (!spoken) return code;
  if (!audio.empty()) {
    if (auto ok = platform::speech::write_wav(audio, spoken->audio); !ok.ok()) {
      std::fprintf(stderr, "talkface track: %s\n", ok.error().message.c_str());
      return kExitOutput;
    }
  }
  const auto& words = spoken->utterance.words;
  const auto& track = spoken->track;
  if (format == "tsv") {
    std::printf("start\tend\tvalue\tphoneme\tword\n");
    for (const auto& c : track.cues())
      std::printf("%.3f\t%.3f\t%s\t%s\t%s\n", ms(c.start), ms(c.end),
                  sv(core::viseme_name(c.viseme)).c_str(),
                  c.phoneme ? sv(core::phoneme_name(*c.phoneme)).c_str() : "sil",
                  c.word >= 0 ? words[std::size_t(c.word)].text.c_str() : "");
    return kExitOk;
  }
  nlohmann::ordered_json out;
  out["metadata"] = {{"soundFile", audio.empty() ? nlohmann::ordered_json(nullptr)
                                                 : nlohmann::ordered_json(audio)},
                     {"duration", ms(track.duration())},
                     {"wordsPerMinute", in.wpm}};
  auto cues = nlohmann::ordered_json::array();
  for (const auto& c : track.cues()) {
    nlohmann::ordered_json j;
    j["start"] = ms(c.start);
    j["end"] = ms(c.end);
    j["value"] = sv(core::viseme_name(c.viseme));
    j["phoneme"] = c.phoneme ? sv(core::phoneme_name(*c.phoneme)) : "sil";
    if (c.word >= 0) j["word"] = words[std::size_t(c.word)].text;
    cues.push_back(std::move(j));
  }
  out["mouthCues"] = std::move(cues);
  std::printf("%s\n", out.dump(2).c_str());
  return kExitOk;
}

}  // namespace talkface::app
