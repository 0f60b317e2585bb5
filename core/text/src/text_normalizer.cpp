// Text normalisation: typed UTF-8 → words (a-z and ') and pauses.
//
// Rules and the judgement calls behind them (docs/text-normalisation.md has the user's view):
// - Input: decoded by decode_utf8_lossy (bad bytes are read as Windows-1252, so Latin-1 text
//   still works). Tabs, newlines and other line/space separators (NBSP, U+2000-U+200A, U+3000)
//   are spaces; NUL, other control characters, soft hyphens, zero-width characters, BOMs and
//   variation selectors are dropped without separating. Curly ’ ‘, ʼ, ` and ´ are the
//   apostrophe; U+2212 and U+2010/U+2011 are '-'; fullwidth ASCII (U+FF01-U+FF5E) is ASCII.
// - Truncation: more than max_chars code points (counted after repair, before dropping) are cut
//   at the last space at or before the bound; a single word longer than the bound is cut hard.
// - Words: letters fold through fold_letter (É → e, ß → ss, Æ → ae, Ø → o); combining marks are
//   dropped inside a word. An apostrophe stays only between two letters (don't, o'clock);
//   elsewhere it is a quote and is dropped. Anything else (hyphen, digit, symbol, another script)
//   ends the word, so "well-known" → well known, "mp3" → mp three. Letters of scripts outside
//   the fold table (Greek, Cyrillic, CJK) are dropped like symbols.
// - all_caps: two or more capital letters and no lower-case ones, except a possessive 's
//   ("NASA's"). Single letters are plain words. An all-caps acronym with a plural or
//   possessive s is spelled as single letters with the s on the last ("GPUs", "CEO's" → g p
//   u's, c e o's), which the lexicon says as letters and a "z"; one that reads as a word (four
//   letters or more, two vowels, no run of three consonants: "NASA's") stays one word.
// - Pauses: , ; : and dashes (— – or a free-standing '-') are Short; . ! ? … are Long. A run of
//   pauses with no word between collapses into one, the longer; no leading pause; a trailing
//   one stays. Quotes, brackets and other symbols are dropped.
// - '.' between a letter or digit and a letter ("example.com") reads "dot".
// - Numbers: integers up to 15 digits as cardinals (longer, or with a leading zero like "007",
//   digit by digit); "1,000,000" only with well-formed groups of three (else the comma is a
//   pause); decimals "three point one four" (version-like "1.2.3" repeats "point"); a '-' not
//   preceded by a letter or digit before a number is "minus"; ordinals 1st 2nd 3rd 4th, 21st
//   (any of st/nd/rd/th is accepted after any number); plurals "1990s" / "80's" → nineteen
//   nineties / eighties; times H:MM / HH:MM (hour ≤ 24) → "ten thirty", "ten oh five",
//   "ten o'clock" (no o'clock before am/pm); en dash between digits → "to", and so is a '-'
//   joining two numbers ("3-4", "2023-2024"), but not in a chain of three ("1-2-3",
//   "2024-05-06") or before a word ("1-800-FLOWERS").
// - Telephone numbers (text_normalizer_scanner_phone.cpp has the shapes): 3-4 and 3-3-4 groups
//   joined by '-' (or 3-3-4 by '.'), "(555) 123-4567", with a leading 1 or '+': each group digit
//   by digit with a short pause between ("five five five , zero one two three"); an area code
//   800 or 900 is "eight hundred". A 3-4 of round numbers ("500-1000") is a range.
// - Roman numerals (text_normalizer_scanner_roman.cpp has the rules and tables): in capitals
//   and standard form right after a capitalised name: "Henry VIII" → henry the eighth (regnal
//   names, and other names not at a sentence start, with numerals of I V X only), "World War
//   II" → world war two (counted nouns). A lone "I" is the pronoun unless a regnal name comes
//   before it; acronyms made of Roman letters ("MIX", "CV", "DC", "MD") stay words.
// - Degrees: "72°F", "72 °F", "72° F", "72°f", "68℉" → seventy two degrees fahrenheit; °C and
//   ℃ celsius; "1°" one degree; a bare ° degrees. "72F" (no sign) stays "seventy two f": a
//   seat, a flat or a size as often as a temperature.
// - Years: a standalone 4-digit integer 1100-2099 (no sign, commas, decimals, currency, %,
//   ordinal suffix) reads as a year: 1999 → nineteen ninety nine, 1905 → nineteen oh five,
//   1900 → nineteen hundred, 2005 → two thousand five, 2024 → twenty twenty four. Outside that
//   range (1066, 2100, 3000) it is a cardinal. "1999 people" is therefore read as a year too:
//   without grammar we cannot tell, and years are the more common 4-digit number in speech.
// - Currency (table in text_normalizer_scanner_numbers.cpp): $ € £ ¥ before (or right after) a
//   number: $1 → one dollar, $5.50 → five dollars fifty cents, $0.99 → ninety nine cents,
//   $5.00 → five dollars; three or more decimals read as a decimal ("five point one two five
//   dollars"); a scale word moves the unit after it ("$5 million" → five million dollars).
//   £ uses penny/pence, ¥ has no sub-unit. 50¢ → fifty cents. Percent: 10% → ten percent.
// - Abbreviations (table in text_normalizer_scanner.cpp): with a period in any case; Mr Mrs Ms
//   Mx Dr St also without a period when written capitalised, vs. also bare. "No." is "number"
//   only before a digit (else it is the word no and a full stop); month abbreviations (Jan. ...
//   Dec., Sept.) only with a period and before a digit, since "Jan." may be a name. "St." is
//   street after a number or after a capitalised word that does not begin the sentence
//   ("Baker St."), saint before a capitalised word ("St. Louis"), else street. Dotted forms:
//   e.g., i.e. expand; other dotted runs of single letters (U.S.A., a.m.) become single
//   letters. The period of an abbreviation is not a
//   pause unless nothing but punctuation follows it, or the abbreviation can end a sentence
//   (etc., Inc., Jr., street ...) and the next word is capitalised.
// - Symbols read as words: & and, + plus, @ at, = equals, × times, ÷ divided by, % percent,
//   ° degrees, '#' before a digit number, '+' before a number that is not a phone number.

#include "talkface/core/text/text_normalizer.hpp"

#include <array>

#include "talkface/core/text/number_words.hpp"
#include "talkface/core/utf8.hpp"
#include "text_normalizer_scanner.hpp"

namespace talkface::core {
namespace {

constexpr char32_t kDrop = 0xFFFFFFFFu;

// Maps a decoded code point to the scanner's alphabet (see the rules at the top).
char32_t canonical(char32_t c) {
  if (c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') return ' ';
  if (c < 0x20 || c == 0x7F) return kDrop;
  if (c == 0x85 || c == 0xA0 || (c >= 0x2000 && c <= 0x200A) || c == 0x2028 || c == 0x2029 ||
      c == 0x202F || c == 0x205F || c == 0x3000)
    return ' ';
  if ((c >= 0x80 && c <= 0x9F) || c == 0xAD || (c >= 0x200B && c <= 0x200F) || c == 0x2060 ||
      c == 0xFEFF || (c >= 0xFE00 && c <= 0xFE0F) || (c >= 0xE0100 && c <= 0xE01EF) ||
      (c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069))
    return kDrop;
  if (c == 0x2019 || c == 0x2018 || c == 0x02BC || c == '`' || c == 0xB4 || c == 0x2032)
    return '\'';
  if (c == 0x2212 || c == 0x2010 || c == 0x2011) return '-';
  if (c >= 0xFF01 && c <= 0xFF5E) return c - 0xFEE0;
  return c;
}

}  // namespace

NormalizedText normalize_text(std::string_view utf8, const NormalizeOptions& options) {
  NormalizedText result;
  std::vector<char32_t> decoded = decode_utf8_lossy(utf8);
  result.input_chars = decoded.size();
  std::size_t end = decoded.size();
  if (end > options.max_chars) {
    result.truncated = true;
    auto space_at = [&](std::size_t k) { return canonical(decoded[k]) == ' '; };
    std::size_t cut = options.max_chars;  // hard cut when no space is found
    for (std::size_t k = options.max_chars; k > 0; --k) {
      if (space_at(k) || space_at(k - 1)) {
        cut = k;
        break;
      }
    }
    end = cut;
  }
  std::vector<char32_t> text;
  text.reserve(end);
  for (std::size_t k = 0; k < end; ++k) {
    const char32_t c = canonical(decoded[k]);
    if (c != kDrop) text.push_back(c);
  }
  detail::TextScanner scanner(text, result.tokens);
  scanner.run();
  return result;
}

}  // namespace talkface::core
