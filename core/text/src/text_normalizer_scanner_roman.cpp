// Roman numerals after a name, the part of TextScanner that reads "Henry VIII" as "henry the
// eighth" and "World War II" as "world war two". Spelled, "VIII" was "V I I I"; but most
// all-caps words made of I V X L C D M are not numerals ("MIX", "CV", "DC", "MD", "CD"), and
// "I" is the pronoun. So a numeral is read only in capitals, in standard form (roman_value),
// right after a capitalised word (or an all-caps one, as in a headline), by these rules:
// - after a counted noun ("War", "Chapter", "Part", "Act", "Volume", "Super Bowl" ...): the
//   cardinal, "chapter four"; one letter only if it is I, V or X ("Part I", not "Part D");
// - after a regnal name in the table below ("Henry", "Louis", "Elizabeth", "Pius" ...): "the"
//   and the ordinal, "henry the eighth", "elizabeth the first", but only for numerals of I, V
//   and X (monarchs and popes stop below XL): "John CV" is a name and a CV. "I" only with a
//   title before the name or a clause end, 's or "of" after it (regnal_first);
// - after any other capitalised name that does not begin a sentence: the ordinal, for numerals
//   of two letters or more from I, V and X only ("Ramesses II" → ramesses the second); not a
//   single letter ("Malcolm X", "Generation X", "Then I went") and not at a sentence start
//   ("Give IV fluids").
// "Henry the VIII", as some write it, is read as "Henry VIII" (the "the" is said once).
// Everything else stays a word, so the lexicon or the spelling of acronyms says it.

#include <algorithm>
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "talkface/core/text/number_words.hpp"
#include "text_normalizer_scanner.hpp"

namespace talkface::core::detail {
namespace {

// Nouns counted by a number: "World War II" is world war two, "Act I" act one.
constexpr std::array<std::string_view, 29> kCountedNouns{
    "act",     "appendix", "article", "book",   "bowl",    "canto",  "chapter", "class",
    "episode", "figure",   "grade",   "level",  "lesson",  "mark",   "part",    "phase",
    "psalm",   "round",    "scene",   "season", "section", "series", "stage",   "step",
    "title",   "type",     "unit",    "volume", "war"};

// Titles before a regnal name, which make "I" after it the numeral.
constexpr std::array<std::string_view, 14> kTitles{
    "king",    "queen",  "pope",   "emperor",  "empress", "tsar",    "czar",
    "tsarina", "kaiser", "prince", "princess", "saint",   "pharaoh", "sultan"};

// Names monarchs and popes take with a number: "Louis XIV" is louis the fourteenth.
constexpr std::array<std::string_view, 52> kRegnalNames{
    "alexander", "alfonso",   "amenhotep", "anne",        "benedict", "boniface", "catherine",
    "charles",   "christian", "clement",   "constantine", "david",    "edward",   "elizabeth",
    "ferdinand", "francis",   "frederick", "george",      "gregory",  "gustav",   "haakon",
    "harold",    "henry",     "innocent",  "isabella",    "ivan",     "james",    "john",
    "leo",       "leopold",   "louis",     "ludwig",      "mary",     "napoleon", "nicholas",
    "olaf",      "otto",      "paul",      "peter",       "philip",   "pius",     "ptolemy",
    "ramesses",  "richard",   "robert",    "rudolf",      "sixtus",   "stephen",  "thutmose",
    "urban",     "victor",    "william"};

template <std::size_t N>
bool listed(const std::array<std::string_view, N>& table, std::string_view word) {
  return std::find(table.begin(), table.end(), word) != table.end();
}

enum class RomanReading : std::uint8_t { Word, Ordinal, Cardinal };

/// How a numeral is read after `name` (the previous word, lower case), by the rules above.
RomanReading roman_reading(std::string_view name, bool name_starts_sentence, bool name_in_capitals,
                           std::string_view numeral) {
  const bool small = numeral.find_first_not_of("ivx") == std::string_view::npos;
  const bool single = numeral.size() == 1;
  if (single && !small) return RomanReading::Word;  // C, D, L, M alone: an initial
  if (listed(kCountedNouns, name)) return RomanReading::Cardinal;
  if (!small) return RomanReading::Word;
  if (listed(kRegnalNames, name)) return RomanReading::Ordinal;
  if (single || name_starts_sentence || name_in_capitals) return RomanReading::Word;
  return RomanReading::Ordinal;
}

/// "Henry the VIII": the name two words back, and "the" already said.
bool after_regnal_the(const std::vector<TextToken>& out) {
  const std::size_t n = out.size();
  return n >= 2 && out[n - 1].text == "the" && out[n - 2].kind == TextToken::Kind::Word &&
         listed(kRegnalNames, out[n - 2].text);
}

}  // namespace

// "I" after a regnal name is still the pronoun ("Thanks John I owe you") unless a title comes
// before the name ("King John I was") or the numeral ends a clause, takes 's or "of"
// ("Elizabeth I.", "Henry I's", "Henry I of England").
bool TextScanner::regnal_first(std::size_t end, bool possessive) const {
  const std::size_t n = out_.size();
  if (possessive || (n >= 2 && listed(kTitles, out_[n - 2].text))) return true;
  std::size_t k = end;
  while (at(k) == ' ') ++k;
  const char32_t c = at(k);
  if (at_end(k) || c == ',' || c == '.' || c == ';' || c == ':' || c == '!' || c == '?' ||
      c == ')' || c == 0x2026 || c == 0x2013 || c == 0x2014)
    return true;
  return peek_word(k, nullptr) == "of";
}

bool TextScanner::say_roman(std::string_view word, bool possessive, std::size_t end) {
  if (out_.empty() || out_.back().kind != TextToken::Kind::Word) return false;
  const TextToken& name = out_.back();
  const bool the_said = after_regnal_the(out_);
  if (!prev_capitalised_ && !name.all_caps && !the_said) return false;
  const std::string_view numeral = possessive ? word.substr(0, word.size() - 2) : word;
  const unsigned value = roman_value(numeral);
  if (value == 0) return false;
  const RomanReading reading =
      the_said ? roman_reading(out_[out_.size() - 2].text, false, false, numeral)
               : roman_reading(name.text, prev_sentence_initial_, name.all_caps, numeral);
  if (reading == RomanReading::Word) return false;
  if (numeral == "i" && !the_said && !regnal_first(end, possessive)) return false;
  Words w;
  if (reading == RomanReading::Ordinal) {
    if (!the_said) w.emplace_back("the");
    append_ordinal(value, w);
  } else {
    append_cardinal(value, w);
  }
  if (possessive) w.back() += "'s";
  emit_number(w);
  return true;
}

}  // namespace talkface::core::detail
