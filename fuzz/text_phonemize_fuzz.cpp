// Text normalisation then phonemisation: any bytes a visitor might type (invalid UTF-8, NULs,
// control characters, huge numbers) through normalize_text and phonemize, with a small
// in-memory lexicon and, for unknown words, letter-to-sound spelling (no model) or the LTS
// model given by $TALKFACE_FUZZ_LTS (the built assets/lts.bin) when set.
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/letter_to_sound.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"

namespace {

using talkface::core::Lexicon;
using talkface::core::LetterToSound;
using talkface::core::Phoneme;

const Lexicon& lexicon() {
  static const Lexicon lex = [] {
    using P = Phoneme;
    std::vector<std::pair<std::string, std::vector<std::vector<Phoneme>>>> entries = {
        {"hello", {{P::HH, P::AH, P::L, P::OW}, {P::HH, P::EH, P::L, P::OW}}},
        {"world", {{P::W, P::ER, P::L, P::D}}},
        {"the", {{P::DH, P::AH}, {P::DH, P::IY}}},
        {"a", {{P::AH}, {P::EY}}},
        {"one", {{P::W, P::AH, P::N}}},
        {"two", {{P::T, P::UW}}},
        {"dollars", {{P::D, P::AA, P::L, P::ER, P::Z}}},
        {"percent", {{P::P, P::ER, P::S, P::EH, P::N, P::T}}},
        {"don't", {{P::D, P::OW, P::N, P::T}}},
    };
    auto r = Lexicon::from_bytes(Lexicon::compile(entries), "fuzz lexicon");
    if (!r) std::abort();
    return std::move(r).value();
  }();
  return lex;
}

const LetterToSound* lts() {
  static const std::unique_ptr<LetterToSound> model = []() -> std::unique_ptr<LetterToSound> {
    const char* path = std::getenv("TALKFACE_FUZZ_LTS");
    if (path == nullptr || *path == 0) return nullptr;
    std::FILE* f = std::fopen(path, "rb");
    if (f == nullptr) std::abort();
    std::vector<std::uint8_t> bytes;
    std::uint8_t buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.insert(bytes.end(), buf, buf + n);
    std::fclose(f);
    auto r = LetterToSound::from_bytes(std::move(bytes), path);
    if (!r) std::abort();
    return std::make_unique<LetterToSound>(std::move(r).value());
  }();
  return model.get();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::core;
  // The first byte picks the cut-off, so that truncation at word boundaries is fuzzed too.
  NormalizeOptions options;
  if (size > 0) options.max_chars = std::size_t(data[0]) * 4 + 1;
  const auto text = talkface::fuzz::as_text(data, size);
  const NormalizedText norm = normalize_text(text, options);
  bool last_pause = true;
  for (const TextToken& t : norm.tokens) {
    if (t.kind == TextToken::Kind::Word) {
      TALKFACE_FUZZ_CHECK(!t.text.empty());
      for (char c : t.text) TALKFACE_FUZZ_CHECK((c >= 'a' && c <= 'z') || c == '\'');
      last_pause = false;
    } else {
      TALKFACE_FUZZ_CHECK(!last_pause);  // no leading pause, no two in a row
      last_pause = true;
    }
  }
  const Utterance u = phonemize(norm, lexicon(), lts());
  for (const UtteranceItem& item : u.items)
    if (item.kind == UtteranceItem::Kind::Phoneme) TALKFACE_FUZZ_CHECK(item.phoneme.word < u.words.size());
  return 0;
}
