// The speech rate is calibrated on running text: at the requested words per minute, a paragraph
// read with the real lexicon and normaliser takes the time that rate implies.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/timing_model.hpp"

namespace talkface::core {
namespace {

// 75 words of running text with commas and full stops: the calibration paragraph of
// docs/timing.md.
constexpr const char* kParagraph =
    "The quick brown fox jumps over the lazy dog. Once upon a time, there was a little girl who "
    "lived in a village near the forest. Whenever she went out, the little girl wore a red riding "
    "cloak, so everyone in the village called her Little Red Riding Hood. One morning, she asked "
    "her mother if she could go to visit her grandmother, as it had been a while since they had "
    "seen each other.";

Lexicon load_lexicon() {
  const std::string path = std::string(TALKFACE_BUILD_ASSETS_DIR) + "/lexicon.bin";
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto r = Lexicon::from_bytes(std::move(bytes), path);
  EXPECT_TRUE(r) << r.error().message;
  return std::move(r).value();
}

TEST(SpeechRateTest, ParagraphReadsAtTheRequestedRate) {
  const Lexicon lex = load_lexicon();
  const NormalizedText text = normalize_text(kParagraph);
  const Utterance u = phonemize(text, lex, nullptr);
  ASSERT_EQ(u.words.size(), 75u);
  for (const auto& w : u.words) EXPECT_EQ(w.source, PronunciationSource::Dictionary) << w.text;
  for (double wpm : {120.0, 165.0, 220.0}) {
    TimingOptions o;
    o.words_per_minute = wpm;
    const TimedUtterance t = time_utterance(u, o);
    const double speaking = t.duration - o.lead_in - o.tail;
    const double measured = 75.0 * 60.0 / speaking;
    EXPECT_NEAR(measured, wpm, wpm * 0.01) << "requested " << wpm << " wpm";
  }
}

}  // namespace
}  // namespace talkface::core
