// text_to_cues DATA_DIR TEXT: prints TEXT's timed mouth cues as Rhubarb Lip Sync's JSON
// (metadata, then mouthCues with start, end and value: talkface's 26 viseme names), using only
// talkface::core. DATA_DIR holds lexicon.bin and lts.bin (an installed talkface has them in
// <prefix>/share/talkface). The core does no file I/O: the program reads the files and hands
// the bytes over; the views keep pointing into them, so the vectors must outlive the models.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "talkface/core/text/letter_to_sound.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/timing_model.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/viseme.hpp"

namespace {

std::optional<std::vector<std::uint8_t>> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Milliseconds, as Rhubarb prints its times.
double ms(double t) { return double(static_cast<long long>(t * 1000.0 + 0.5)) / 1000.0; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: text_to_cues DATA_DIR TEXT\n");
    return 2;
  }
  const std::string dir = argv[1];
  const auto lex_bytes = read_file(dir + "/lexicon.bin");
  const auto lts_bytes = read_file(dir + "/lts.bin");
  if (!lex_bytes || !lts_bytes) {
    std::fprintf(stderr, "text_to_cues: %s: cannot read lexicon.bin and lts.bin\n", dir.c_str());
    return 1;
  }
  auto lexicon = talkface::core::Lexicon::view(*lex_bytes, "lexicon.bin");
  if (!lexicon) {
    std::fprintf(stderr, "text_to_cues: %s\n", lexicon.error().message.c_str());
    return 1;
  }
  auto lts = talkface::core::LetterToSound::view(*lts_bytes, "lts.bin");
  if (!lts) {
    std::fprintf(stderr, "text_to_cues: %s\n", lts.error().message.c_str());
    return 1;
  }

  // The data flow of the method's text half: normalise, phonemize, time, track.
  const auto text = talkface::core::normalize_text(argv[2]);
  const auto utterance = talkface::core::phonemize(text, lexicon.value(), &lts.value());
  const auto timed = talkface::core::time_utterance(utterance);
  const talkface::core::Track track(timed);

  nlohmann::ordered_json out;
  out["metadata"] = {{"soundFile", nullptr}, {"duration", ms(track.duration())}};
  auto cues = nlohmann::ordered_json::array();
  for (const auto& c : track.cues())
    cues.push_back({{"start", ms(c.start)},
                    {"end", ms(c.end)},
                    {"value", std::string(talkface::core::viseme_name(c.viseme))}});
  out["mouthCues"] = std::move(cues);
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
