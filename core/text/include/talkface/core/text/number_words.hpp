#pragma once
/// \file number_words.hpp
/// English number names for the text normaliser, in American style: no "and" ("one hundred
/// one"), compounds as separate words ("twenty three", since words are plain a-z), the short
/// scale (billion = 10^9). Every function appends words to a caller-owned list.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace talkface::core {

/// A list of words, each lower-case a-z (and apostrophes for "o'clock").
using Words = std::vector<std::string>;

/// Cardinal number: 0 → "zero", 101 → "one hundred one", 2000000000 → "two billion". Covers
/// the whole of uint64 (up to "eighteen quintillion ...").
void append_cardinal(std::uint64_t n, Words& out);

/// Signed cardinal: -7 → "minus seven".
void append_signed_cardinal(std::int64_t n, Words& out);

/// Ordinal number: 1 → "first", 21 → "twenty first", 100 → "one hundredth", 12 → "twelfth".
void append_ordinal(std::uint64_t n, Words& out);

/// A year read in pairs where people do so: 1100–1999 and 2010–2099 ("nineteen ninety nine",
/// "nineteen oh five", "nineteen hundred", "twenty twenty four"); any other value (including
/// 2000–2009: "two thousand five") reads as a cardinal.
void append_year(std::uint32_t year, Words& out);

/// Each character of a digit string as its own word: "0123" → "zero one two three".
/// Characters other than ASCII digits are skipped.
void append_digits(std::string_view digits, Words& out);

/// The plural of a number word, for decades and counts ("nineties", "sixes", "hundreds").
std::string plural_number_word(std::string_view word);

/// A plain decimal numeral: optional '-', ASCII digits, optional '.' and digits ("-7", "3.5",
/// ".25", "0012"). Integer part: a cardinal, except that a part with a leading zero ("007") or
/// longer than 15 digits is read digit by digit; fraction: "point" and digit by digit
/// ("three point one four"). Returns false, leaving out untouched, when the text is not of
/// this form.
bool append_decimal(std::string_view numeral, Words& out);

/// The value of a Roman numeral in standard form, in either case: "VIII" → 8, "xiv" → 14,
/// "MCMXCIX" → 1999, up to 3999. Returns 0 for anything else: an empty string, another letter,
/// or a form no one writes ("IIII", "IC", "VX", "LCD").
unsigned roman_value(std::string_view letters);

/// Words joined by single spaces (for tests and logs).
std::string join_words(const Words& words);

}  // namespace talkface::core
