#include "text_normalizer_scanner.hpp"

#include <array>
#include <cstdint>
#include <utility>

#include "talkface/core/utf8.hpp"

namespace talkface::core::detail {
namespace {

bool is_digit(char32_t c) { return c >= '0' && c <= '9'; }
bool is_letter(char32_t c) { return fold_letter(c).ascii != nullptr; }
bool is_word_char(char32_t c) { return is_digit(c) || is_letter(c) || is_combining_mark(c); }
char32_t ascii_lower(char32_t c) { return c >= 'A' && c <= 'Z' ? c + ('a' - 'A') : c; }

std::uint64_t parse_u64(std::string_view digits) {
  std::uint64_t v = 0;
  for (char c : digits) v = v * 10 + static_cast<std::uint64_t>(c - '0');
  return v;
}

/// Reads an integer's digits: cardinal when it fits our reading (≤ 15 digits, no leading zero
/// unless grouped), else digit by digit. Returns the value, or kDigitwise.
constexpr std::uint64_t kDigitwise = static_cast<std::uint64_t>(-1);
std::uint64_t append_integer(const std::string& digits, bool grouped, Words& w) {
  if (digits.size() > 15 || (!grouped && digits.size() > 1 && digits.front() == '0')) {
    append_digits(digits, w);
    return kDigitwise;
  }
  const std::uint64_t v = parse_u64(digits);
  append_cardinal(v, w);
  return v;
}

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

struct Currency {
  char32_t symbol;
  const char* one;
  const char* many;
  const char* sub_one;  ///< nullptr: no sub-unit, decimals read as "point"
  const char* sub_many;
};
constexpr std::array<Currency, 4> kCurrencies{{
    {'$', "dollar", "dollars", "cent", "cents"},
    {0x20AC, "euro", "euros", "cent", "cents"},
    {0xA3, "pound", "pounds", "penny", "pence"},
    {0xA5, "yen", "yen", nullptr, nullptr},
}};

const Currency* currency_of(char32_t c) {
  for (const auto& cur : kCurrencies)
    if (cur.symbol == c) return &cur;
  return nullptr;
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

void TextScanner::emit_word(std::string text, bool all_caps, bool capitalised) {
  if (text.empty()) return;
  TextToken t;
  t.kind = TextToken::Kind::Word;
  t.text = std::move(text);
  t.all_caps = all_caps;
  out_.push_back(std::move(t));
  prev_sentence_initial_ = sentence_start_;
  prev_capitalised_ = capitalised;
  prev_number_ = false;
  sentence_start_ = false;
}

void TextScanner::emit_phrase(std::string_view words) {
  while (!words.empty()) {
    const std::size_t sp = words.find(' ');
    emit_word(std::string(words.substr(0, sp)), false, false);
    if (sp == std::string_view::npos) break;
    words.remove_prefix(sp + 1);
  }
}

void TextScanner::emit_number(const Words& words) {
  for (const auto& w : words) emit_word(w, false, false);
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

// ---------------------------------------------------------------------------------- numbers

bool TextScanner::starts_number(std::size_t i) const {
  const char32_t c = at(i);
  auto number_at = [&](std::size_t k) {
    return is_digit(at(k)) || (at(k) == '.' && is_digit(at(k + 1))) ||
           (currency_of(at(k)) != nullptr && is_digit(at(k + 1)));
  };
  if (is_digit(c)) return true;
  if (currency_of(c) != nullptr) return number_at(i + 1) && at(i + 1) != '$';
  const bool after_word = i > 0 && (is_word_char(text_[i - 1]) || text_[i - 1] == ')' ||
                                    text_[i - 1] == ']' || text_[i - 1] == '%');
  if (c == '.') return !after_word && is_digit(at(i + 1));
  if (c == '-') return !after_word && number_at(i + 1);
  return false;
}

std::size_t TextScanner::scan_time(std::size_t j, unsigned hours) {
  // j points at ':' followed by exactly two digits.
  const unsigned minutes = static_cast<unsigned>((at(j + 1) - '0') * 10 + (at(j + 2) - '0'));
  j += 3;
  Words w;
  append_cardinal(hours, w);
  if (minutes == 0) {
    std::size_t end = 0;
    const std::string next = peek_word(j, &end);
    const bool am_pm =
        next == "am" || next == "pm" ||
        ((next == "a" || next == "p") && at(end) == '.' && ascii_lower(at(end + 1)) == 'm');
    if (!am_pm) w.emplace_back("o'clock");
  } else if (minutes < 10) {
    w.emplace_back("oh");
    append_cardinal(minutes, w);
  } else {
    append_cardinal(minutes, w);
  }
  emit_number(w);
  return j;
}

std::size_t TextScanner::scan_number(std::size_t i) {
  std::size_t j = i;
  const bool negative = at(j) == '-';
  if (negative) ++j;
  const Currency* cur = currency_of(at(j));
  if (cur != nullptr) ++j;

  std::string digits;
  while (is_digit(at(j))) digits += static_cast<char>(text_[j++]);
  bool grouped = false;
  if (!digits.empty() && digits.size() <= 3) {
    while (at(j) == ',' && is_digit(at(j + 1)) && is_digit(at(j + 2)) && is_digit(at(j + 3)) &&
           !is_digit(at(j + 4))) {
      for (std::size_t k = 1; k <= 3; ++k) digits += static_cast<char>(text_[j + k]);
      j += 4;
      grouped = true;
    }
  }
  if (!negative && cur == nullptr && !grouped && !digits.empty() && digits.size() <= 2 &&
      at(j) == ':' && is_digit(at(j + 1)) && is_digit(at(j + 2)) && !is_digit(at(j + 3))) {
    const unsigned hours = static_cast<unsigned>(parse_u64(digits));
    const unsigned minutes = static_cast<unsigned>((at(j + 1) - '0') * 10 + (at(j + 2) - '0'));
    if (hours <= 24 && minutes <= 59) return scan_time(j, hours);
  }

  std::vector<std::string> fractions;
  while (at(j) == '.' && is_digit(at(j + 1))) {
    ++j;
    std::string f;
    while (is_digit(at(j))) f += static_cast<char>(text_[j++]);
    fractions.push_back(std::move(f));
    if (cur != nullptr) break;  // "$1.2.3": the rest is not money
  }

  bool ordinal = false, plural = false;
  if (fractions.empty() && cur == nullptr && !digits.empty()) {
    const char32_t a = ascii_lower(at(j)), b = ascii_lower(at(j + 1));
    const bool suffix = (a == 's' && b == 't') || (a == 'n' && b == 'd') ||
                        (a == 'r' && b == 'd') || (a == 't' && b == 'h');
    if (suffix && !is_word_char(at(j + 2))) {
      ordinal = true;
      j += 2;
    } else if (a == 's' && !is_word_char(at(j + 1))) {
      plural = true;
      j += 1;
    } else if (at(j) == '\'' && ascii_lower(at(j + 1)) == 's' && !is_word_char(at(j + 2))) {
      plural = true;
      j += 2;
    }
  }
  bool percent = false, cents_sign = false;
  if (at(j) == '%') {
    percent = true;
    ++j;
  } else if (cur == nullptr && currency_of(at(j)) != nullptr) {
    cur = currency_of(at(j));  // "5€"
    ++j;
  } else if (cur == nullptr && at(j) == 0xA2) {  // ¢
    cents_sign = true;
    ++j;
  }

  Words w;
  if (negative) w.emplace_back("minus");
  auto append_fractions = [&] {
    for (const auto& f : fractions) {
      w.emplace_back("point");
      append_digits(f, w);
    }
  };
  const bool year = !negative && !grouped && cur == nullptr && fractions.empty() && !percent &&
                    !ordinal && !cents_sign && digits.size() == 4 && digits.front() != '0' &&
                    parse_u64(digits) >= 1100 && parse_u64(digits) <= 2099;
  if (year) {
    append_year(static_cast<std::uint32_t>(parse_u64(digits)), w);
  } else if (ordinal && digits.size() <= 15) {
    append_ordinal(parse_u64(digits), w);
  } else if (cur == nullptr) {
    std::uint64_t v = 0;
    if (!digits.empty()) v = append_integer(digits, grouped, w);
    append_fractions();
    if (cents_sign) w.emplace_back(v == 1 && fractions.empty() ? "cent" : "cents");
  } else {
    // Money. A scale word after the amount takes the unit after it: "$5 million".
    std::size_t scale_end = 0;
    const std::string scale = peek_word(j, &scale_end);
    const bool has_scale =
        scale == "thousand" || scale == "million" || scale == "billion" || scale == "trillion";
    const bool sub_units =
        cur->sub_one != nullptr && fractions.size() == 1 && fractions[0].size() <= 2 && !has_scale;
    if (sub_units) {
      const std::string& f = fractions[0];
      const unsigned cents =
          static_cast<unsigned>((f[0] - '0') * 10 + (f.size() > 1 ? f[1] - '0' : 0));
      const bool no_units = digits.empty() || parse_u64(digits) == 0;
      if (!no_units || cents == 0) {
        const std::uint64_t v = digits.empty() ? 0 : append_integer(digits, grouped, w);
        if (digits.empty()) w.emplace_back("zero");
        w.emplace_back(v == 1 ? cur->one : cur->many);
      }
      if (cents != 0) {
        append_cardinal(cents, w);
        w.emplace_back(cents == 1 ? cur->sub_one : cur->sub_many);
      }
    } else {
      std::uint64_t v = 0;
      if (!digits.empty()) v = append_integer(digits, grouped, w);
      append_fractions();
      if (has_scale) {
        w.push_back(scale);
        j = scale_end;
      }
      w.emplace_back(v == 1 && fractions.empty() && !has_scale ? cur->one : cur->many);
    }
  }
  if (plural && !w.empty()) w.back() = plural_number_word(w.back());
  if (percent) w.emplace_back("percent");
  emit_number(w);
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
    for (const auto& p : parts) emit_word(p, false, false);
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
    emit_word("number", false, false);
    return j + 1;
  }
  if (dot && next_is_digit(j + 1)) {
    for (const auto& [key, month] : kMonths) {
      if (text == key) {
        emit_word(std::string(month), false, false);
        return j + 1;
      }
    }
  }
  const bool bare_capitalised = capitalised && upper == 1;
  if (text == "st" && (dot || bare_capitalised)) {
    const bool street = prev_number_ || (prev_capitalised_ && !prev_sentence_initial_) ||
                        !next_word_capitalised(dot ? j + 1 : j);
    emit_word(street ? "street" : "saint", false, false);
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
  emit_word(std::move(text), all_caps, capitalised);
  return j;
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
        emit_word("dot", false, false);  // example.com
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
      // A free-standing hyphen or a run of them is a dash; inside a word it only separates.
      std::size_t j = i;
      while (at(j) == '-') ++j;
      if ((prev == ' ' || j - i >= 2) && (at(j) == ' ' || j - i >= 2 || j >= text_.size()))
        emit_pause(PauseKind::Short);
      return j;
    }
    case 0x2013:  // – en dash: a range between digits
      if (is_digit(prev) && is_digit(at(i + 1))) {
        emit_word("to", false, false);
        return i + 1;
      }
      emit_pause(PauseKind::Short);
      return i + 1;
    case 0x2012:
    case 0x2014:
    case 0x2015: emit_pause(PauseKind::Short); return i + 1;
    case '&': emit_word("and", false, false); return i + 1;
    case '+': emit_word("plus", false, false); return i + 1;
    case '@': emit_word("at", false, false); return i + 1;
    case '=': emit_word("equals", false, false); return i + 1;
    case 0xD7: emit_word("times", false, false); return i + 1;
    case 0xF7: emit_phrase("divided by"); return i + 1;
    case '%': emit_word("percent", false, false); return i + 1;
    case 0xB0: emit_word("degrees", false, false); return i + 1;
    case '#':
      if (is_digit(at(i + 1))) emit_word("number", false, false);
      return i + 1;
    default: return i + 1;  // quotes, brackets, emoji, other scripts: dropped
  }
}

}  // namespace talkface::core::detail
