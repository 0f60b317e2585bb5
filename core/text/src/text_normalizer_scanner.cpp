#include "text_normalizer_scanner.hpp"

#include <array>
#include <cstdint>
#include <utility>

#include "talkface/core/utf8.hpp"

namespace talkface::core::detail {
namespace {

enum class Bare : std::uint8_t { No, Capitalised, Any };

struct Abbreviation {
  std::string_view key;        ///< lower case, without the period
  std::string_view expansion;  ///< space-separated words
  Bare bare;                   ///< also matched without a period
  bool can_end_sentence;       ///< its period may also end the sentence
};

constexpr std::array<Abbreviation, 25> kAbbreviations{{
    {"dr", "doctor", Bare::Capitalised, false},
    {"mr", "mister", Bare::Capitalised, false},
    {"mrs", "missus", Bare::Capitalised, false},
    {"ms", "miz", Bare::Capitalised, false},
    {"mx", "mix", Bare::Capitalised, false},
    {"prof", "professor", Bare::No, false},
    {"capt", "captain", Bare::No, false},
    {"sgt", "sergeant", Bare::No, false},
    {"lt", "lieutenant", Bare::No, false},
    {"gov", "governor", Bare::No, false},
    {"mt", "mount", Bare::No, false},
    {"vs", "versus", Bare::Any, false},
    {"approx", "approximately", Bare::No, false},
    {"dept", "department", Bare::No, true},
    {"jr", "junior", Bare::No, true},
    {"sr", "senior", Bare::No, true},
    {"etc", "et cetera", Bare::No, true},
    {"inc", "incorporated", Bare::No, true},
    {"ltd", "limited", Bare::No, true},
    {"corp", "corporation", Bare::No, true},
    {"co", "company", Bare::No, true},
    {"ave", "avenue", Bare::No, true},
    {"rd", "road", Bare::No, true},
    {"blvd", "boulevard", Bare::No, true},
    {"hwy", "highway", Bare::No, true},
}};

// Month abbreviations are read only with a period and before a day number ("Jan. 5th"): "Jan."
// alone may be a name, "Mar." or "May." a word.
constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kMonths{
    {{"jan", "january"},
     {"feb", "february"},
     {"mar", "march"},
     {"apr", "april"},
     {"jun", "june"},
     {"jul", "july"},
     {"aug", "august"},
     {"sep", "september"},
     {"sept", "september"},
     {"oct", "october"},
     {"nov", "november"},
     {"dec", "december"}}};

struct Dotted {
  std::string_view key;  ///< lower-case parts joined by '.', without a final period
  std::string_view expansion;
};
constexpr std::array<Dotted, 3> kDotted{
    {{"e.g", "for example"}, {"i.e", "that is"}, {"ph.d", "p h d"}}};

// Whether an all-caps word is more likely said as a word ("NASA", "NATO", "UNESCO") than
// spelled ("GPU", "CEO", "HTML", "JPEG"): four letters or more, two vowels or more, and no run
// of three consonants. The lexicon still decides how the word itself is said; this guess only
// decides whether its s is split off onto its last letter.
bool reads_as_word(std::string_view stem) {
  if (stem.size() < 4) return false;
  std::size_t vowels = 0, consonant_run = 0;
  for (char c : stem) {
    const bool vowel = c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u';
    vowels += vowel ? 1 : 0;
    consonant_run = vowel ? 0 : consonant_run + 1;
    if (consonant_run >= 3) return false;
  }
  return vowels >= 2;
}

}  // namespace

TextScanner::TextScanner(const std::vector<char32_t>& text, std::vector<TextToken>& out)
    : text_(text), out_(out) {
  for (std::size_t k = text_.size(); k-- > 0;) {
    if (is_digit(text_[k]) || is_letter(text_[k])) {
      last_word_char_ = k;
      break;
    }
  }
}

void TextScanner::run() {
  std::size_t i = 0;
  while (i < text_.size()) {
    const char32_t c = text_[i];
    if (c == ' ') {
      ++i;
    } else if (const std::size_t phone_end = scan_phone(i); phone_end != i) {
      i = phone_end;
    } else if (starts_number(i)) {
      i = scan_number(i);
    } else if (is_letter(c)) {
      i = scan_word(i);
    } else {
      i = scan_symbol(i);
    }
  }
}

// ---------------------------------------------------------------------------------- output

void TextScanner::emit_word(std::string text, WordCase written) {
  if (text.empty()) return;
  TextToken t;
  t.kind = TextToken::Kind::Word;
  t.text = std::move(text);
  t.all_caps = written == WordCase::AllCaps;
  out_.push_back(std::move(t));
  prev_sentence_initial_ = sentence_start_;
  prev_capitalised_ = written == WordCase::Capitalised;
  prev_number_ = false;
  sentence_start_ = false;
}

void TextScanner::emit_phrase(std::string_view words) {
  while (!words.empty()) {
    const std::size_t sp = words.find(' ');
    emit_word(std::string(words.substr(0, sp)));
    if (sp == std::string_view::npos) break;
    words.remove_prefix(sp + 1);
  }
}

void TextScanner::emit_number(const Words& words) {
  for (const auto& w : words) emit_word(w);
  prev_number_ = !words.empty();
}

void TextScanner::emit_pause(PauseKind kind) {
  prev_capitalised_ = prev_number_ = prev_sentence_initial_ = false;
  if (kind == PauseKind::Long) sentence_start_ = true;
  if (out_.empty()) return;  // no leading pause
  TextToken& last = out_.back();
  if (last.kind == TextToken::Kind::Pause) {
    if (kind == PauseKind::Long) last.pause = PauseKind::Long;
    return;
  }
  TextToken t;
  t.kind = TextToken::Kind::Pause;
  t.pause = kind;
  out_.push_back(std::move(t));
}

// ---------------------------------------------------------------------------------- lookahead

std::string TextScanner::peek_word(std::size_t k, std::size_t* end) const {
  while (at(k) == ' ') ++k;
  std::string w;
  while (at(k) < 0x80 && is_letter(at(k))) w += static_cast<char>(ascii_lower(text_[k++]));
  if (is_letter(at(k))) w.clear();  // continues with a non-ASCII letter: not a plain word
  if (end != nullptr) *end = k;
  return w;
}

bool TextScanner::next_word_capitalised(std::size_t k) const {
  for (;; ++k) {
    const char32_t c = at(k);
    if (c == ' ' || c == '"' || c == '\'' || c == '(' || c == '[' || c == '{' || c == 0x201C ||
        c == 0x201E || c == 0xAB)
      continue;
    return fold_letter(c).upper;
  }
}

bool TextScanner::next_is_digit(std::size_t k) const {
  while (at(k) == ' ') ++k;
  return is_digit(at(k));
}

// A period after an abbreviation at j (if any) is consumed; it is a sentence pause only at
// the end of the text, or for an abbreviation that can end a sentence before a capital.
std::size_t TextScanner::abbreviation_period(std::size_t j, bool can_end_sentence) {
  if (at(j) != '.') return j;
  ++j;
  if (at_end(j) || (can_end_sentence && next_word_capitalised(j))) emit_pause(PauseKind::Long);
  return j;
}

// ---------------------------------------------------------------------------------- words

// Dotted runs of one- or two-letter parts: "e.g.", "U.S.A.", "a.m.". Returns i when the text
// at i is not one (the caller then reads a plain word).
std::size_t TextScanner::scan_dotted(std::size_t i) {
  std::vector<std::string> parts;
  std::size_t j = i;
  bool final_dot = false;
  for (;;) {
    std::string part;
    std::size_t letters = 0;
    while (letters <= 2 && is_letter(at(j))) {
      part += fold_letter(text_[j++]).ascii;
      ++letters;
    }
    if (letters == 0 || letters > 2) return i;
    parts.push_back(std::move(part));
    if (at(j) != '.') break;
    ++j;
    if (!is_letter(at(j))) {
      final_dot = true;
      break;
    }
  }
  if (parts.size() < 2) return i;
  std::string key;
  bool single_letters = true;
  for (const auto& p : parts) {
    if (!key.empty()) key += '.';
    key += p;
    single_letters = single_letters && p.size() == 1;
  }
  bool found = false;
  for (const auto& d : kDotted) {
    if (d.key == key) {
      emit_phrase(d.expansion);
      found = true;
      break;
    }
  }
  if (!found) {
    if (!single_letters) return i;
    for (const auto& p : parts) emit_word(p);
  }
  if (final_dot && at_end(j)) emit_pause(PauseKind::Long);
  return j;
}

std::size_t TextScanner::scan_word(std::size_t i) {
  if (const std::size_t d = scan_dotted(i); d != i) return d;
  std::string text;
  std::size_t upper = 0, lower = 0, letters = 0;
  bool first_upper = false, last_upper = false;
  std::size_t j = i;
  while (j < text_.size()) {
    const char32_t c = text_[j];
    if (is_combining_mark(c)) {
      ++j;
      continue;
    }
    const LetterFold f = fold_letter(c);
    if (f.ascii != nullptr) {
      if (letters == 0) first_upper = f.upper;
      last_upper = f.upper;
      text += f.ascii;
      ++(f.upper ? upper : lower);
      ++letters;
      ++j;
    } else if (c == '\'' && letters > 0 && is_letter(at(j + 1))) {
      text += '\'';
      ++j;
    } else {
      break;
    }
  }
  // A possessive 's does not spoil an all-caps word ("NASA's").
  const bool possessive = !last_upper && text.size() > 2 && text.ends_with("'s");
  const bool all_caps = upper >= 2 && lower == (possessive ? 1u : 0u);
  const bool capitalised = first_upper && !all_caps;
  const bool dot = at(j) == '.';

  if (text == "no" && dot && next_is_digit(j + 1)) {
    emit_word("number");
    return j + 1;
  }
  if (dot && next_is_digit(j + 1)) {
    for (const auto& [key, month] : kMonths) {
      if (text == key) {
        emit_word(std::string(month));
        return j + 1;
      }
    }
  }
  const bool bare_capitalised = capitalised && upper == 1;
  if (text == "st" && (dot || bare_capitalised)) {
    const bool street = prev_number_ || (prev_capitalised_ && !prev_sentence_initial_) ||
                        !next_word_capitalised(dot ? j + 1 : j);
    emit_word(street ? "street" : "saint");
    return abbreviation_period(j, street);
  }
  for (const auto& a : kAbbreviations) {
    if (text != a.key) continue;
    const bool match =
        dot || a.bare == Bare::Any || (a.bare == Bare::Capitalised && bare_capitalised);
    if (!match) break;
    emit_phrase(a.expansion);
    return abbreviation_period(j, a.can_end_sentence);
  }
  const bool in_capitals = upper + (possessive ? 1 : 0) == letters;  // "I", "VIII", "VIII's"
  if (in_capitals && say_roman(text, possessive, j)) return j;
  const bool caps_then_s = !last_upper && upper >= 2 && upper + 1 == letters && text.back() == 's';
  if (caps_then_s && spell_acronym_with_s(text)) return j;
  emit_word(std::move(text), all_caps      ? WordCase::AllCaps
                             : capitalised ? WordCase::Capitalised
                                           : WordCase::Plain);
  return j;
}

// The letters as single-letter words and the s on the last one ("u's"): the lexicon has every
// letter with 's (Y UW Z), so the s is said as the "z" of a plural, not as the letter "es".
bool TextScanner::spell_acronym_with_s(std::string_view word) {
  std::string_view stem = word.substr(0, word.size() - 1);
  if (stem.ends_with('\'')) stem.remove_suffix(1);
  if (stem.find('\'') != std::string_view::npos || reads_as_word(stem)) return false;
  for (std::size_t k = 0; k + 1 < stem.size(); ++k) emit_word(std::string(1, stem[k]));
  emit_word(std::string(1, stem.back()) + "'s");
  return true;
}

// ---------------------------------------------------------------------------------- symbols

std::size_t TextScanner::scan_symbol(std::size_t i) {
  const char32_t c = text_[i];
  const char32_t prev = i > 0 ? text_[i - 1] : char32_t{' '};
  switch (c) {
    case ',':
    case ';':
    case ':': emit_pause(PauseKind::Short); return i + 1;
    case '.':
      if (is_word_char(prev) && is_letter(at(i + 1))) {
        emit_word("dot");  // example.com
        return i + 1;
      }
      emit_pause(PauseKind::Long);
      return i + 1;
    case '!':
    case '?':
    case 0x2026:  // …
    case 0x203C:  // ‼
    case 0x2047:  // ⁇
    case 0x2048:  // ⁈
    case 0x2049:  // ⁉
      emit_pause(PauseKind::Long);
      return i + 1;
    case '-': {
      if (range_dash(i)) {
        emit_word("to");
        return i + 1;
      }
      // A free-standing hyphen or a run of them is a dash; inside a word it only separates.
      std::size_t j = i;
      while (at(j) == '-') ++j;
      if ((prev == ' ' || j - i >= 2) && (at(j) == ' ' || j - i >= 2 || j >= text_.size()))
        emit_pause(PauseKind::Short);
      return j;
    }
    case 0x2013:  // – en dash: a range between digits
      if (is_digit(prev) && is_digit(at(i + 1))) {
        emit_word("to");
        return i + 1;
      }
      emit_pause(PauseKind::Short);
      return i + 1;
    case 0x2012:
    case 0x2014:
    case 0x2015: emit_pause(PauseKind::Short); return i + 1;
    case '&': emit_word("and"); return i + 1;
    case '+': emit_word("plus"); return i + 1;
    case '@': emit_word("at"); return i + 1;
    case '=': emit_word("equals"); return i + 1;
    case 0xD7: emit_word("times"); return i + 1;
    case 0xF7: emit_phrase("divided by"); return i + 1;
    case '%': emit_word("percent"); return i + 1;
    case 0xB0:
    case 0x2103:    // ℃
    case 0x2109: {  // ℉
      std::string_view scale;
      const std::size_t end = scan_degree_sign(i, scale);
      emit_word("degrees");
      emit_phrase(scale);
      return end;
    }
    case '#':
      if (is_digit(at(i + 1))) emit_word("number");
      return i + 1;
    default: return i + 1;  // quotes, brackets, emoji, other scripts: dropped
  }
}

}  // namespace talkface::core::detail
