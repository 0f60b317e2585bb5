#include "talkface/core/text/number_words.hpp"

#include <array>
#include <string>

namespace talkface::core {
namespace {

constexpr std::array<const char*, 20> kSmall{
    "zero",     "one",     "two",     "three",     "four",     "five",    "six",
    "seven",    "eight",   "nine",    "ten",       "eleven",   "twelve",  "thirteen",
    "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
constexpr std::array<const char*, 10> kTens{"",      "",      "twenty",  "thirty", "forty",
                                            "fifty", "sixty", "seventy", "eighty", "ninety"};
// Short scale; uint64 tops out at about 1.8 * 10^19, in the quintillions.
constexpr std::array<const char*, 7> kScales{"",         "thousand",    "million",    "billion",
                                             "trillion", "quadrillion", "quintillion"};

// 1..999, no "and".
void append_below_thousand(unsigned n, Words& out) {
  if (n >= 100) {
    out.emplace_back(kSmall[n / 100]);
    out.emplace_back("hundred");
    n %= 100;
  }
  if (n >= 20) {
    out.emplace_back(kTens[n / 10]);
    n %= 10;
    if (n != 0) out.emplace_back(kSmall[n]);
  } else if (n != 0) {
    out.emplace_back(kSmall[n]);
  }
}

std::string ordinal_of(std::string_view w) {
  struct Irregular {
    std::string_view cardinal, ordinal;
  };
  static constexpr std::array<Irregular, 6> kIrregular{{{"one", "first"},
                                                        {"two", "second"},
                                                        {"three", "third"},
                                                        {"five", "fifth"},
                                                        {"eight", "eighth"},
                                                        {"nine", "ninth"}}};
  for (const auto& r : kIrregular)
    if (w == r.cardinal) return std::string(r.ordinal);
  if (w == "twelve") return "twelfth";
  std::string s(w);
  if (!s.empty() && s.back() == 'y') {  // twenty → twentieth
    s.pop_back();
    return s + "ieth";
  }
  return s + "th";
}

}  // namespace

void append_cardinal(std::uint64_t n, Words& out) {
  if (n == 0) {
    out.emplace_back("zero");
    return;
  }
  // Groups of three digits, most significant first.
  std::array<unsigned, kScales.size()> groups{};
  std::size_t count = 0;
  while (n != 0) {
    groups[count++] = static_cast<unsigned>(n % 1000);
    n /= 1000;
  }
  for (std::size_t g = count; g-- > 0;) {
    if (groups[g] == 0) continue;
    append_below_thousand(groups[g], out);
    if (g != 0) out.emplace_back(kScales[g]);
  }
}

void append_signed_cardinal(std::int64_t n, Words& out) {
  if (n < 0) {
    out.emplace_back("minus");
    // Negate in unsigned arithmetic so that INT64_MIN is fine.
    append_cardinal(0 - static_cast<std::uint64_t>(n), out);
  } else {
    append_cardinal(static_cast<std::uint64_t>(n), out);
  }
}

void append_ordinal(std::uint64_t n, Words& out) {
  append_cardinal(n, out);
  out.back() = ordinal_of(out.back());
}

void append_year(std::uint32_t year, Words& out) {
  const bool pairs = (year >= 1100 && year <= 1999) || (year >= 2010 && year <= 2099);
  if (!pairs) {
    append_cardinal(year, out);
    return;
  }
  const unsigned hi = year / 100, lo = year % 100;
  append_below_thousand(hi, out);
  if (lo == 0) {
    out.emplace_back("hundred");
  } else if (lo < 10) {
    out.emplace_back("oh");
    out.emplace_back(kSmall[lo]);
  } else {
    append_below_thousand(lo, out);
  }
}

void append_digits(std::string_view digits, Words& out) {
  for (char c : digits)
    if (c >= '0' && c <= '9') out.emplace_back(kSmall[static_cast<unsigned>(c - '0')]);
}

std::string plural_number_word(std::string_view word) {
  std::string s(word);
  if (s.empty()) return s;
  if (s.back() == 'y') {
    s.pop_back();
    return s + "ies";
  }
  if (s.back() == 'x') return s + "es";
  return s + "s";
}

bool append_decimal(std::string_view numeral, Words& out) {
  std::string_view s = numeral;
  const bool negative = !s.empty() && s.front() == '-';
  if (negative) s.remove_prefix(1);
  const std::size_t dot = s.find('.');
  const std::string_view int_part = s.substr(0, dot);
  const std::string_view frac_part =
      dot == std::string_view::npos ? std::string_view{} : s.substr(dot + 1);
  auto all_digits = [](std::string_view d) {
    for (char c : d)
      if (c < '0' || c > '9') return false;
    return true;
  };
  if (!all_digits(int_part) || !all_digits(frac_part)) return false;
  if (int_part.empty() && frac_part.empty()) return false;
  if (dot != std::string_view::npos && frac_part.empty()) return false;

  if (negative) out.emplace_back("minus");
  if (int_part.size() > 15 || (int_part.size() > 1 && int_part.front() == '0')) {
    append_digits(int_part, out);
  } else if (!int_part.empty()) {
    std::uint64_t v = 0;
    for (char c : int_part) v = v * 10 + static_cast<std::uint64_t>(c - '0');
    append_cardinal(v, out);
  }
  if (!frac_part.empty()) {
    out.emplace_back("point");
    append_digits(frac_part, out);
  }
  return true;
}

// Summed with the subtractive rule, then checked by writing the value back in standard form,
// so each value has exactly one accepted spelling.
unsigned roman_value(std::string_view letters) {
  struct Symbol {
    std::string_view text;
    unsigned value;
  };
  static constexpr std::array<Symbol, 13> kSymbols{{{"m", 1000},
                                                    {"cm", 900},
                                                    {"d", 500},
                                                    {"cd", 400},
                                                    {"c", 100},
                                                    {"xc", 90},
                                                    {"l", 50},
                                                    {"xl", 40},
                                                    {"x", 10},
                                                    {"ix", 9},
                                                    {"v", 5},
                                                    {"iv", 4},
                                                    {"i", 1}}};
  if (letters.empty() || letters.size() > 15) return 0;  // MMMDCCCLXXXVIII is the longest
  std::string lower;
  for (char c : letters) lower += c >= 'A' && c <= 'Z' ? static_cast<char>(c + ('a' - 'A')) : c;
  unsigned value = 0;
  std::string_view rest = lower;
  for (const Symbol& s : kSymbols) {
    while (rest.starts_with(s.text)) {
      value += s.value;
      rest.remove_prefix(s.text.size());
    }
  }
  if (!rest.empty() || value == 0 || value > 3999) return 0;
  std::string standard;
  for (unsigned left = value; const Symbol& s : kSymbols) {
    for (; left >= s.value; left -= s.value) standard += s.text;
  }
  return standard == lower ? value : 0;
}

std::string join_words(const Words& words) {
  std::string s;
  for (const auto& w : words) {
    if (!s.empty()) s += ' ';
    s += w;
  }
  return s;
}

}  // namespace talkface::core
