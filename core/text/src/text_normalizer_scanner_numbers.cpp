// Numbers in running text, the part of TextScanner that reads "-$1,234.50", "10:05", "21st",
// "1990s", "50¢", "10%", "5€", "72°F" and the dash of "3-4". It works in two steps, so that each
// character is read once: scan what is written, left to right, into a WrittenNumber (sign,
// currency, digit run, fractions, suffix, unit sign, scale word), then say it by the one rule that
// fits: a time (which is said as soon as it is seen), a year, an ordinal, money, or a plain number.
// The rules themselves are listed at the top of text_normalizer.cpp.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "talkface/core/text/number_words.hpp"
#include "text_normalizer_scanner.hpp"

namespace talkface::core::detail {

/// The most digits read as a cardinal; a longer integer is read digit by digit.
constexpr std::size_t kMaxCardinalDigits = 15;

/// An integer's digits as written, thousands separators dropped: "1,234" is {"1234", grouped}.
struct DigitRun {
  std::string digits;    ///< ASCII digits; empty when the number starts at '.' (".5", "$.50")
  bool grouped = false;  ///< written in well-formed groups of three ("1,000,000")
  /// The value; meaningful only when fits().
  std::uint64_t value = 0;

  bool fits() const { return !digits.empty() && digits.size() <= kMaxCardinalDigits; }
  /// No digits, or only zeros: "$.50" and "$0.50" have no whole units.
  bool zero() const { return digits.find_first_not_of('0') == std::string::npos; }
};

struct Currency {
  char32_t symbol;
  const char* one;
  const char* many;
  const char* sub_one;  ///< nullptr: no sub-unit, decimals read as "point"
  const char* sub_many;
};

/// What follows the digits of a plain number: "21st", or "1990s" and "80's".
enum class NumberSuffix : std::uint8_t { None, Ordinal, Plural };

/// A unit sign right after the number (a currency sign after it is kept as the currency).
enum class NumberSign : std::uint8_t { None, Percent, Cents, Degrees };

/// A number as written, before any of it is said.
struct WrittenNumber {
  bool negative = false;               ///< a leading '-'
  const Currency* currency = nullptr;  ///< before ("$5") or right after ("5€") the number
  DigitRun integer;
  std::vector<std::string> fractions;  ///< the digits after each '.': "1.2.3" has two
  NumberSuffix suffix = NumberSuffix::None;
  NumberSign sign = NumberSign::None;
  std::string scale;             ///< money only: "million" in "$5 million"; empty when none
  std::string_view temperature;  ///< Degrees: "fahrenheit" or "celsius"; empty for a bare °
};

namespace {

constexpr std::array<Currency, 4> kCurrencies{{
    {'$', "dollar", "dollars", "cent", "cents"},
    {0x20AC, "euro", "euros", "cent", "cents"},
    {0xA3, "pound", "pounds", "penny", "pence"},
    {0xA5, "yen", "yen", nullptr, nullptr},
}};

constexpr char32_t kCentSign = 0xA2;  // ¢

const Currency* currency_of(char32_t c) {
  for (const auto& cur : kCurrencies)
    if (cur.symbol == c) return &cur;
  return nullptr;
}

bool is_scale_word(std::string_view w) {
  return w == "thousand" || w == "million" || w == "billion" || w == "trillion";
}

std::uint64_t parse_u64(std::string_view digits) {
  std::uint64_t v = 0;
  for (char c : digits) v = v * 10 + static_cast<std::uint64_t>(c - '0');
  return v;
}

/// A standalone 4-digit integer 1100-2099 with nothing around it but a plural suffix.
bool is_year(const WrittenNumber& n) {
  const DigitRun& run = n.integer;
  return !n.negative && !run.grouped && n.currency == nullptr && n.fractions.empty() &&
         n.sign == NumberSign::None && n.suffix != NumberSuffix::Ordinal &&
         run.digits.size() == 4 && run.digits.front() != '0' && run.value >= 1100 &&
         run.value <= 2099;
}

/// How a written number is said; the first rule that fits.
enum class Reading : std::uint8_t { Year, Ordinal, Plain, Money };

Reading reading_of(const WrittenNumber& n) {
  if (is_year(n)) return Reading::Year;
  if (n.suffix == NumberSuffix::Ordinal && n.integer.fits()) return Reading::Ordinal;
  return n.currency == nullptr ? Reading::Plain : Reading::Money;
}

/// Said digit by digit: no value to agree a unit with.
constexpr std::uint64_t kDigitwise = static_cast<std::uint64_t>(-1);

/// Says an integer: a cardinal when it fits our reading (at most kMaxCardinalDigits digits, no
/// leading zero unless grouped), else digit by digit. Returns the value, or kDigitwise.
std::uint64_t say_integer(const DigitRun& run, Words& w) {
  if (!run.fits() || (!run.grouped && run.digits.size() > 1 && run.digits.front() == '0')) {
    append_digits(run.digits, w);
    return kDigitwise;
  }
  append_cardinal(run.value, w);
  return run.value;
}

void say_fractions(const std::vector<std::string>& fractions, Words& w) {
  for (const auto& f : fractions) {
    w.emplace_back("point");
    append_digits(f, w);
  }
}

/// "3.5", "50¢", "1,000": the integer (when written), the fractions and a cent sign.
void say_plain(const WrittenNumber& n, Words& w) {
  std::uint64_t v = 0;
  if (!n.integer.digits.empty()) v = say_integer(n.integer, w);
  say_fractions(n.fractions, w);
  if (n.sign == NumberSign::Cents) w.emplace_back(v == 1 && n.fractions.empty() ? "cent" : "cents");
}

/// "$5.50" as units and sub-units: "five dollars fifty cents", "ninety nine cents" ($0.99),
/// "five dollars" ($5.00), "zero dollars" ($0.00). One or two decimals, so "$1.5" is fifty cents.
void say_units_and_cents(const WrittenNumber& n, Words& w) {
  const Currency& cur = *n.currency;
  const std::string& f = n.fractions[0];
  const unsigned cents = static_cast<unsigned>((f[0] - '0') * 10 + (f.size() > 1 ? f[1] - '0' : 0));
  if (!n.integer.zero() || cents == 0) {
    const std::uint64_t v = n.integer.digits.empty() ? 0 : say_integer(n.integer, w);
    if (n.integer.digits.empty()) w.emplace_back("zero");
    w.emplace_back(v == 1 ? cur.one : cur.many);
  }
  if (cents != 0) {
    append_cardinal(cents, w);
    w.emplace_back(cents == 1 ? cur.sub_one : cur.sub_many);
  }
}

/// Money: sub-units where the currency has them and the decimals are cents, else the amount as
/// a plain number with the unit after it, and after a scale word ("five million dollars").
void say_money(const WrittenNumber& n, Words& w) {
  const Currency& cur = *n.currency;
  const bool has_scale = !n.scale.empty();
  if (cur.sub_one != nullptr && n.fractions.size() == 1 && n.fractions[0].size() <= 2 &&
      !has_scale) {
    say_units_and_cents(n, w);
    return;
  }
  std::uint64_t v = 0;
  if (!n.integer.digits.empty()) v = say_integer(n.integer, w);
  say_fractions(n.fractions, w);
  if (has_scale) w.push_back(n.scale);
  w.emplace_back(v == 1 && n.fractions.empty() && !has_scale ? cur.one : cur.many);
}

Words say_number(const WrittenNumber& n) {
  Words w;
  if (n.negative) w.emplace_back("minus");
  switch (reading_of(n)) {
    case Reading::Year: append_year(static_cast<std::uint32_t>(n.integer.value), w); break;
    case Reading::Ordinal: append_ordinal(n.integer.value, w); break;
    case Reading::Plain: say_plain(n, w); break;
    case Reading::Money: say_money(n, w); break;
  }
  if (n.suffix == NumberSuffix::Plural && !w.empty()) w.back() = plural_number_word(w.back());
  if (n.sign == NumberSign::Percent) w.emplace_back("percent");
  if (n.sign == NumberSign::Degrees) {
    w.emplace_back(n.integer.digits == "1" && n.fractions.empty() ? "degree" : "degrees");
    if (!n.temperature.empty()) w.emplace_back(n.temperature);
  }
  return w;
}

}  // namespace

bool TextScanner::starts_number(std::size_t i) const {
  const char32_t c = at(i);
  auto digits_at = [&](std::size_t k) {
    return is_digit(at(k)) || (at(k) == '.' && is_digit(at(k + 1)));
  };
  if (is_digit(c)) return true;
  if (currency_of(c) != nullptr)
    return at(i + 1) != '$' &&
           (digits_at(i + 1) || (currency_of(at(i + 1)) != nullptr && is_digit(at(i + 2))));
  const bool after_word = i > 0 && (is_word_char(text_[i - 1]) || text_[i - 1] == ')' ||
                                    text_[i - 1] == ']' || text_[i - 1] == '%');
  if (c == '.') return !after_word && is_digit(at(i + 1));
  if (c == '-')
    return !after_word &&
           (digits_at(i + 1) || (currency_of(at(i + 1)) != nullptr && digits_at(i + 2)));
  return false;
}

std::size_t TextScanner::scan_number(std::size_t i) {
  WrittenNumber n;
  std::size_t j = i;
  if (at(j) == '-') {
    n.negative = true;
    ++j;
  }
  n.currency = currency_of(at(j));
  if (n.currency != nullptr) ++j;
  j = scan_digit_run(j, n.integer);
  if (!n.negative && n.currency == nullptr) {
    if (const std::size_t end = scan_time(j, n.integer); end != j) return end;
  }
  j = scan_fractions(j, n);
  j = scan_suffix(j, n);
  j = scan_sign(j, n);
  j = scan_scale(j, n);
  emit_number(say_number(n));
  return j;
}

std::size_t TextScanner::scan_digits(std::size_t j, std::string& digits) const {
  while (is_digit(at(j))) digits += static_cast<char>(text_[j++]);
  return j;
}

std::size_t TextScanner::scan_digit_run(std::size_t j, DigitRun& run) const {
  j = scan_digits(j, run.digits);
  // Groups of three after a lead of one to three digits; a fourth digit ends the grouping
  // ("1,0000"), leaving the comma a pause.
  if (!run.digits.empty() && run.digits.size() <= 3) {
    while (at(j) == ',' && is_digit(at(j + 1)) && is_digit(at(j + 2)) && is_digit(at(j + 3)) &&
           !is_digit(at(j + 4))) {
      j = scan_digits(j + 1, run.digits);
      run.grouped = true;
    }
  }
  if (run.digits.size() <= kMaxCardinalDigits) run.value = parse_u64(run.digits);
  return j;
}

std::size_t TextScanner::scan_time(std::size_t j, const DigitRun& hours) {
  if (hours.grouped || hours.digits.empty() || hours.digits.size() > 2) return j;
  if (at(j) != ':' || !is_digit(at(j + 1)) || !is_digit(at(j + 2)) || is_digit(at(j + 3))) return j;
  const unsigned minutes = static_cast<unsigned>((at(j + 1) - '0') * 10 + (at(j + 2) - '0'));
  if (hours.value > 24 || minutes > 59) return j;
  j += 3;
  Words w;
  append_cardinal(hours.value, w);
  if (minutes == 0) {
    if (!am_pm_follows(j)) w.emplace_back("o'clock");
  } else if (minutes < 10) {
    w.emplace_back("oh");
    append_cardinal(minutes, w);
  } else {
    append_cardinal(minutes, w);
  }
  emit_number(w);
  return j;
}

bool TextScanner::am_pm_follows(std::size_t k) const {
  std::size_t end = 0;
  const std::string next = peek_word(k, &end);
  return next == "am" || next == "pm" ||
         ((next == "a" || next == "p") && at(end) == '.' && ascii_lower(at(end + 1)) == 'm');
}

std::size_t TextScanner::scan_fractions(std::size_t j, WrittenNumber& n) const {
  while (at(j) == '.' && is_digit(at(j + 1))) {
    n.fractions.emplace_back();
    j = scan_digits(j + 1, n.fractions.back());
    if (n.currency != nullptr) break;  // "$1.2.3": the rest is not money
  }
  return j;
}

std::size_t TextScanner::scan_suffix(std::size_t j, WrittenNumber& n) const {
  if (!n.fractions.empty() || n.currency != nullptr || n.integer.digits.empty()) return j;
  const char32_t a = ascii_lower(at(j)), b = ascii_lower(at(j + 1));
  const bool ordinal = (a == 's' && b == 't') || (a == 'n' && b == 'd') || (a == 'r' && b == 'd') ||
                       (a == 't' && b == 'h');
  if (ordinal && !is_word_char(at(j + 2))) {
    n.suffix = NumberSuffix::Ordinal;
    return j + 2;
  }
  if (a == 's' && !is_word_char(at(j + 1))) {
    n.suffix = NumberSuffix::Plural;
    return j + 1;
  }
  if (at(j) == '\'' && b == 's' && !is_word_char(at(j + 2))) {
    n.suffix = NumberSuffix::Plural;
    return j + 2;
  }
  return j;
}

std::size_t TextScanner::scan_sign(std::size_t j, WrittenNumber& n) const {
  if (at(j) == '%') {
    n.sign = NumberSign::Percent;
    return j + 1;
  }
  if (const std::size_t end = scan_degree_sign(j, n.temperature); end != j) {
    n.sign = NumberSign::Degrees;
    return end;
  }
  if (n.currency != nullptr) return j;
  if (const Currency* after = currency_of(at(j)); after != nullptr) {
    n.currency = after;  // "5€"
    return j + 1;
  }
  if (at(j) == kCentSign) {
    n.sign = NumberSign::Cents;
    return j + 1;
  }
  return j;
}

std::size_t TextScanner::scan_scale(std::size_t j, WrittenNumber& n) const {
  // Only money takes a scale word in ("$5 million"); after "9th£" the word is read as a word.
  if (reading_of(n) != Reading::Money) return j;
  std::size_t end = 0;
  std::string word = peek_word(j, &end);
  if (!is_scale_word(word)) return j;
  n.scale = std::move(word);
  return end;
}

// A lower-case c or f is the scale only right after the sign ("72°c"); a capital may follow
// a space ("72° F"). A letter after it ("30° Celsius", "90° Clockwise") is a word of its own.
std::size_t TextScanner::scan_degree_sign(std::size_t j, std::string_view& scale) const {
  std::size_t k = j;
  while (at(k) == ' ') ++k;
  if (at(k) == 0x2109 || at(k) == 0x2103) {  // ℉ ℃
    scale = at(k) == 0x2109 ? "fahrenheit" : "celsius";
    return k + 1;
  }
  if (at(k) != 0xB0) return j;
  const std::size_t after_sign = ++k;
  while (at(k) == ' ') ++k;
  const char32_t unit = at(k);
  const bool attached = k == after_sign;
  if (is_word_char(at(k + 1)) ||
      !(unit == 'F' || unit == 'C' || (attached && (unit == 'f' || unit == 'c')))) {
    scale = {};
    return after_sign;
  }
  scale = ascii_lower(unit) == 'f' ? "fahrenheit" : "celsius";
  return k + 1;
}

// "3-4", "2023-2024", "10:30-11:30", "5%-10%" are ranges, read "to"; a chain of three numbers
// or more ("1-2-3", "2024-05-06"), or of numbers and words ("1-800-FLOWERS"), is a code, a date
// or a compound, and its dashes only separate.
bool TextScanner::range_dash(std::size_t i) const {
  if (!prev_number_ || i == 0 || !(is_digit(text_[i - 1]) || text_[i - 1] == '%') ||
      !is_digit(at(i + 1)))
    return false;
  auto inside_number = [&](std::size_t k) {
    return is_digit(at(k)) || at(k) == '%' ||
           ((at(k) == '.' || at(k) == ',' || at(k) == ':') && k > 0 && is_digit(at(k - 1)) &&
            is_digit(at(k + 1)));
  };
  std::size_t end = i + 1;
  while (inside_number(end)) ++end;
  if (at(end) == '-' && is_word_char(at(end + 1))) return false;  // "1-800-FLOWERS" too
  std::size_t start = i;
  while (start > 0 && inside_number(start - 1)) --start;
  return !(start >= 2 && text_[start - 1] == '-' && is_digit(text_[start - 2]));
}

}  // namespace talkface::core::detail
