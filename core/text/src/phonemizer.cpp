#include "talkface/core/text/phonemizer.hpp"

#include <array>
#include <cstdint>

namespace talkface::core {
namespace {

using P = Phoneme;

// Letter names as a speaker spells them (American English).
const std::array<std::vector<Phoneme>, 26>& letter_names() {
  static const std::array<std::vector<Phoneme>, 26> names{{
      {P::EY},
      {P::B, P::IY},
      {P::S, P::IY},
      {P::D, P::IY},
      {P::IY},
      {P::EH, P::F},
      {P::JH, P::IY},
      {P::EY, P::CH},
      {P::AY},
      {P::JH, P::EY},
      {P::K, P::EY},
      {P::EH, P::L},
      {P::EH, P::M},
      {P::EH, P::N},
      {P::OW},
      {P::P, P::IY},
      {P::K, P::Y, P::UW},
      {P::AA, P::R},
      {P::EH, P::S},
      {P::T, P::IY},
      {P::Y, P::UW},
      {P::V, P::IY},
      {P::D, P::AH, P::B, P::AH, P::L, P::Y, P::UW},
      {P::EH, P::K, P::S},
      {P::W, P::AY},
      {P::Z, P::IY},
  }};
  return names;
}

// Function words carry no lexical stress in running speech; the timing model shortens them.
bool is_function_word(std::string_view w) {
  static constexpr std::array<std::string_view, 40> kWords{
      "a",    "an",  "the",  "of",   "to",   "in",   "on",   "at",   "for", "by",
      "and",  "or",  "but",  "as",   "is",   "are",  "was",  "were", "be",  "been",
      "it",   "its", "it's", "that", "this", "with", "from", "he",   "she", "we",
      "they", "you", "i",    "me",   "my",   "his",  "her",  "them", "our", "your"};
  for (auto k : kWords)
    if (k == w) return true;
  return false;
}

// Debian's CMUdict has no stress digits, so stress is inferred: a content word's primary stress
// is on its first full vowel (AH, the reduced vowel, only when nothing else is there); function
// words are unstressed. English words are mostly stressed early, and the error this makes
// (e.g. "about") only moves where a vowel is slightly longer.
int stressed_vowel(const std::vector<Phoneme>& ph, std::string_view word, PronunciationSource src) {
  if (src == PronunciationSource::Spelled) return -1;  // each letter is stressed on its own
  if (is_function_word(word)) return -2;
  int first_vowel = -1;
  for (std::size_t i = 0; i < ph.size(); ++i) {
    if (!is_vowel(ph[i])) continue;
    if (first_vowel < 0) first_vowel = int(i);
    if (ph[i] != Phoneme::AH && ph[i] != Phoneme::IH) return int(i);
  }
  return first_vowel;
}

void append_word(Utterance& u, UtteranceWord word) {
  const auto index = std::uint16_t(u.words.size());
  const auto& ph = word.phonemes;
  int vowels = 0, last_vowel = -1;
  for (std::size_t i = 0; i < ph.size(); ++i)
    if (is_vowel(ph[i])) {
      ++vowels;
      last_vowel = int(i);
    }
  const int stress = stressed_vowel(ph, word.text, word.source);
  // The final syllable starts after the consonant cluster before the last vowel's onset; take
  // the last vowel and everything after it, plus one onset consonant.
  const int final_start =
      last_vowel < 0
          ? 0
          : (last_vowel > 0 && !is_vowel(ph[last_vowel - 1]) ? last_vowel - 1 : last_vowel);
  for (std::size_t i = 0; i < ph.size(); ++i) {
    UtteranceItem item;
    item.kind = UtteranceItem::Kind::Phoneme;
    auto& p = item.phoneme;
    p.phoneme = ph[i];
    p.stressed = word.source == PronunciationSource::Spelled ? is_vowel(ph[i]) : int(i) == stress;
    p.word_initial = i == 0;
    p.word_final = i + 1 == ph.size();
    p.word = index;
    p.syllables = std::uint8_t(vowels > 255 ? 255 : (vowels == 0 ? 1 : vowels));
    p.in_final_syllable = int(i) >= final_start;
    u.items.push_back(item);
  }
  u.words.push_back(std::move(word));
}

}  // namespace

std::string_view source_name(PronunciationSource s) {
  switch (s) {
    case PronunciationSource::Dictionary: return "dict";
    case PronunciationSource::LetterToSound: return "lts";
    case PronunciationSource::Spelled: return "spelled";
    case PronunciationSource::User: return "user";
    case PronunciationSource::VoiceLexicon: return "flite-lexicon";
  }
  return "?";
}

std::vector<Phoneme> letter_name(char letter) {
  if (letter >= 'A' && letter <= 'Z') letter = char(letter - 'A' + 'a');
  if (letter < 'a' || letter > 'z') return {};
  return letter_names()[std::size_t(letter - 'a')];
}

Utterance phonemize(const NormalizedText& text, const Lexicon& lexicon, const LetterToSound* lts,
                    const UserPronunciations* user) {
  Utterance u;
  for (const TextToken& tok : text.tokens) {
    if (tok.kind == TextToken::Kind::Pause) {
      UtteranceItem item;
      item.kind = UtteranceItem::Kind::Pause;
      item.pause = tok.pause;
      u.items.push_back(item);
      continue;
    }
    if (u.words.size() >= 0xFFFF) break;  // word index is 16-bit; text is bounded long before
    UtteranceWord word;
    word.text = tok.text;
    const std::vector<Phoneme>* mine = nullptr;
    if (user != nullptr)
      if (const auto it = user->find(tok.text); it != user->end() && !it->second.empty())
        mine = &it->second;
    const Pronunciation known = mine ? Pronunciation{} : lexicon.first(tok.text);
    if (mine) {
      word.phonemes = *mine;
      word.source = PronunciationSource::User;
    } else if (!known.empty()) {
      word.phonemes.assign(known.begin(), known.end());
      word.source = PronunciationSource::Dictionary;
    } else if (!tok.all_caps && lts != nullptr &&
               !(word.phonemes = lts->pronounce(tok.text)).empty()) {
      word.source = PronunciationSource::LetterToSound;
    } else {
      // Spell it: an acronym such as "XYZ", or any word when no model is loaded. Every
      // letter's vowel is stressed, as letters are when spelled aloud.
      for (char ch : tok.text) {
        const auto name = letter_name(ch);
        word.phonemes.insert(word.phonemes.end(), name.begin(), name.end());
      }
      word.source = PronunciationSource::Spelled;
      if (word.phonemes.empty()) continue;
    }
    append_word(u, std::move(word));
  }
  return u;
}

}  // namespace talkface::core
