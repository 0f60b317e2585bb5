#pragma once
/// \file phonemizer.hpp
/// Words to phonemes: the lexicon first, letter-to-sound for unknown words, and letter by letter
/// for all-caps words the lexicon does not know ("XYZ"). Pure; no I/O.

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "talkface/core/text/letter_to_sound.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phoneme.hpp"
#include "talkface/core/text/text_normalizer.hpp"

namespace talkface::core {

/// Where a word's phonemes came from: talkface's dictionary, letter-to-sound model or spelling,
/// the user's pronunciation file, or the voice's own lexicon (Flite's, with `--speech flite`).
enum class PronunciationSource : std::uint8_t {
  Dictionary,
  LetterToSound,
  Spelled,
  User,
  VoiceLexicon
};

/// "dict", "lts", "spelled", "user" or "flite-lexicon", as `talkface phonemes` prints it.
std::string_view source_name(PronunciationSource s);

/// One phoneme of an utterance, with the facts the timing model needs.
struct UtterancePhoneme {
  Phoneme phoneme;
  bool stressed = false;       ///< the word's (inferred) primary-stressed vowel
  bool word_initial = false;   ///< first phoneme of its word
  bool word_final = false;     ///< last phoneme of its word
  std::uint16_t word = 0;      ///< index into Utterance::words
  std::uint8_t syllables = 1;  ///< vowels in the word
  bool in_final_syllable = false;
};

/// A word and its pronunciation.
struct UtteranceWord {
  std::string text;
  std::vector<Phoneme> phonemes;
  PronunciationSource source = PronunciationSource::Dictionary;
};

/// An utterance item: a phoneme, or a pause at punctuation.
struct UtteranceItem {
  enum class Kind : std::uint8_t { Phoneme, Pause };
  Kind kind = Kind::Phoneme;
  UtterancePhoneme phoneme{};
  PauseKind pause = PauseKind::Short;
};

struct Utterance {
  std::vector<UtteranceWord> words;
  std::vector<UtteranceItem> items;  ///< phonemes and pauses in spoken order
};

/// The phonemes of a letter's name ("b" -> B IY), for spelling. Empty for a non-letter.
std::vector<Phoneme> letter_name(char letter);

/// The user's pronunciations: word (lower case) → phonemes, over the dictionary and the model.
using UserPronunciations = std::unordered_map<std::string, std::vector<Phoneme>>;

/// Phonemizes normalised text. `lts` may be null: unknown words are then spelled. A word in
/// `user` (may be null) is said as it says.
Utterance phonemize(const NormalizedText& text, const Lexicon& lexicon, const LetterToSound* lts,
                    const UserPronunciations* user = nullptr);

}  // namespace talkface::core
