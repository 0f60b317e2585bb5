// Telephone numbers in running text, the part of TextScanner that reads "555-0123",
// "(555) 123-4567", "1-800-555-0199", "555.123.4567" and "+44 20 7946 0958". Read as numbers
// they came out as "five hundred fifty five twelve thirty four"; a person reads them group by
// group, digit by digit, with a breath between groups: "five five five, zero one two three".
// The shapes (docs/text-normalisation.md has the reasons):
// - North American 3-3-4, joined by '-' or by '.' (the same mark both times), or with the area
//   code in parentheses, where a space may join the rest too ("(555) 123-4567",
//   "(555)123-4567", "(555) 123 4567"); a leading 1 joined by '-', '.' or a space
//   ("1-800-555-0199", "1 (800) 555-0199").
// - A local 3-4 joined by '-' ("555-0123"), unless both groups end in 0 ("500-1000"): round
//   numbers on both sides are a range.
// - '+' and digit groups joined by single spaces, '-' or '.', one group perhaps in
//   parentheses: 8 to 15 digits in all, as E.164 allows, or 10 or more written as one run
//   ("+15551234567"), so that "+5" and "+100000" stay numbers. After the first two groups a
//   group of one digit ends the number ("+1 555 123 4567 3 times").
// Around it: no letter, digit, '-', '.' or '+' before; after, no letter or digit, and no '-',
// '.', ',' or ':' that a digit follows, so "2024-555-1234" and "555-1234-5" are not phone
// numbers. An area code N00 (800, 900: toll-free and premium lines) is said "eight hundred",
// as people say it.

#include <string>
#include <utility>
#include <vector>

#include "talkface/core/text/number_words.hpp"
#include "text_normalizer_scanner.hpp"

namespace talkface::core::detail {

/// A telephone number as written: its digit groups in order.
struct PhoneNumber {
  static constexpr std::size_t kNoArea = static_cast<std::size_t>(-1);
  bool plus = false;                ///< written with a leading '+'
  std::vector<std::string> groups;  ///< ASCII digits, each group as written
  std::size_t area = kNoArea;       ///< the group that is a North American area code
};

namespace {

constexpr std::size_t kMinInternationalDigits = 8;
constexpr std::size_t kMaxInternationalDigits = 15;  // E.164
constexpr std::size_t kMinUnbrokenDigits = 10;

bool is_phone_mark(char32_t c) { return c == '-' || c == '.'; }

/// "800" and "900" are said "eight hundred", "nine hundred"; other area codes digit by digit.
bool said_as_hundreds(const std::string& area) {
  return area.size() == 3 && area[0] >= '2' && area[1] == '0' && area[2] == '0';
}

}  // namespace

std::size_t TextScanner::scan_phone(std::size_t i) {
  const char32_t c = at(i);
  if (!(is_digit(c) || c == '(' || c == '+') || !phone_starts_clear(i)) return i;
  PhoneNumber p;
  std::size_t end = i;
  if (c == '+') {
    p.plus = true;
    end = scan_international(i + 1, p);
    if (end == i + 1) return i;
  } else {
    end = scan_north_american(i, p, /*local_allowed=*/true);
    if (end == i && c == '1' && (is_phone_mark(at(i + 1)) || at(i + 1) == ' ')) {
      p.groups.assign(1, "1");
      end = scan_north_american(i + 2, p, /*local_allowed=*/false);
      if (end == i + 2) return i;
    }
    if (end == i) return i;
  }
  if (!phone_ends_clear(end)) return i;
  say_phone(p);
  return end;
}

bool TextScanner::phone_starts_clear(std::size_t i) const {
  if (i == 0) return true;
  const char32_t prev = text_[i - 1];
  return !is_word_char(prev) && prev != '-' && prev != '.' && prev != '+';
}

bool TextScanner::phone_ends_clear(std::size_t k) const {
  const char32_t c = at(k);
  if (is_word_char(c)) return false;
  return !((is_phone_mark(c) || c == ',' || c == ':') && is_digit(at(k + 1)));
}

// Exactly `size` digits at j, not followed by another digit, appended to p as a group.
std::size_t TextScanner::scan_phone_group(std::size_t j, std::size_t size, PhoneNumber& p) const {
  std::string group;
  const std::size_t end = scan_digits(j, group);
  if (group.size() != size) return j;
  p.groups.push_back(std::move(group));
  return end;
}

// 3-3-4 or (3) 3-4, or 3-4 when local_allowed; p is changed only when the shape fits.
std::size_t TextScanner::scan_north_american(std::size_t j, PhoneNumber& p,
                                             bool local_allowed) const {
  PhoneNumber n = p;
  const bool parenthesised = at(j) == '(';
  const std::size_t area = n.groups.size();
  std::size_t k = scan_phone_group(parenthesised ? j + 1 : j, 3, n);
  if (n.groups.size() == area) return j;
  const char32_t mark = at(k);
  if (parenthesised ? mark != ')' : !is_phone_mark(mark)) return j;
  ++k;
  if (parenthesised && (at(k) == ' ' || is_phone_mark(at(k)))) ++k;
  const std::size_t exchange_end = scan_phone_group(k, 3, n);
  if (exchange_end == k) {
    if (parenthesised || !local_allowed || mark != '-') return j;
    const std::size_t end = scan_phone_group(k, 4, n);
    if (end == k || (n.groups[area].back() == '0' && n.groups.back().back() == '0')) return j;
    p = std::move(n);
    return end;
  }
  const char32_t second = at(exchange_end);
  if (parenthesised ? !(is_phone_mark(second) || second == ' ') : second != mark) return j;
  const std::size_t end = scan_phone_group(exchange_end + 1, 4, n);
  if (end == exchange_end + 1) return j;
  n.area = area;
  p = std::move(n);
  return end;
}

// The digits after '+'; returns j, leaving p without groups, when they are not a phone number.
std::size_t TextScanner::scan_international(std::size_t j, PhoneNumber& p) const {
  std::size_t digits = 0, end = j, k = j;
  bool parenthesis_used = false;
  for (;;) {
    const bool open = at(k) == '(' && !parenthesis_used && !p.groups.empty();
    std::string group;
    std::size_t e = scan_digits(open ? k + 1 : k, group);
    if (group.empty() || digits + group.size() > kMaxInternationalDigits) break;
    if (group.size() == 1 && p.groups.size() >= 2) break;
    if (open) {
      if (at(e) != ')') break;
      ++e;
      parenthesis_used = true;
    }
    digits += group.size();
    p.groups.push_back(std::move(group));
    end = e;
    k = e;
    if (at(k) == ' ' || is_phone_mark(at(k))) {
      ++k;
    } else if (!open) {
      break;  // no mark: only a closing parenthesis joins the next group directly
    }
  }
  const bool enough =
      p.groups.size() >= 2 ? digits >= kMinInternationalDigits : digits >= kMinUnbrokenDigits;
  if (!enough) {
    p.groups.clear();
    return j;
  }
  // "+1 555 123 4567": the North American plan, area code second.
  if (p.groups.size() == 4 && p.groups[0] == "1" && p.groups[1].size() == 3 &&
      p.groups[2].size() == 3 && p.groups[3].size() == 4)
    p.area = 1;
  return end;
}

void TextScanner::say_phone(const PhoneNumber& p) {
  if (p.plus) emit_word("plus");
  for (std::size_t g = 0; g < p.groups.size(); ++g) {
    if (g > 0) emit_pause(PauseKind::Short);
    const std::string& digits = p.groups[g];
    Words w;
    if (g == p.area && said_as_hundreds(digits)) {
      append_cardinal(static_cast<std::uint64_t>(digits[0] - '0') * 100, w);
    } else {
      append_digits(digits, w);
    }
    emit_number(w);
  }
}

}  // namespace talkface::core::detail
