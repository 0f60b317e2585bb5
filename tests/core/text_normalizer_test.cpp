#include "talkface/core/text/text_normalizer.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "talkface/core/text/number_words.hpp"

namespace talkface::core {
namespace {

// Tokens as one string: words separated by spaces, all-caps words in capitals, a short pause
// as "," and a long one as ".".
std::string render(const NormalizedText& n) {
  std::string s;
  for (const auto& t : n.tokens) {
    if (!s.empty()) s += ' ';
    if (t.kind == TextToken::Kind::Pause) {
      s += t.pause == PauseKind::Long ? "." : ",";
    } else if (t.all_caps) {
      for (char c : t.text) s += static_cast<char>(c >= 'a' && c <= 'z' ? c - 32 : c);
    } else {
      s += t.text;
    }
  }
  return s;
}

struct Case {
  const char* input;
  const char* expected;
};

const std::vector<Case> kCases{
    // Case folding, single letters, plain punctuation.
    {"Hello, World!", "hello , world ."},
    {"I saw a cat", "i saw a cat"},
    {"", ""},
    {"   ", ""},
    // Integers, thousands separators, negatives, decimals.
    {"0", "zero"},
    {"I have 13 cats", "i have thirteen cats"},
    {"101 dalmatians", "one hundred one dalmatians"},
    {"1,000,000", "one million"},
    {"2,500 people", "two thousand five hundred people"},
    {"1,2,3", "one , two , three"},
    {"1,000,0000", "one thousand , zero zero zero zero"},  // a fourth digit ends the groups
    {"12345", "twelve thousand three hundred forty five"},
    {"123456789", "one hundred twenty three million four hundred fifty six thousand seven hundred "
                  "eighty nine"},
    {"3000000000", "three billion"},
    {"-7 degrees", "minus seven degrees"},
    {"It is -3.5 out", "it is minus three point five out"},
    {"3.14", "three point one four"},
    {"0.5", "zero point five"},
    {".25", "point two five"},
    {"version 1.2.3", "version one point two point three"},
    {"007", "zero zero seven"},
    {"1234567890123456", "one two three four five six seven eight nine zero one two three four "
                         "five six"},
    {"3-4", "three four"},
    {"555-1234", "five hundred fifty five twelve thirty four"},  // known limit: read as a year
    {"1990–1995", "nineteen ninety to nineteen ninety five"},
    // Years.
    {"1999", "nineteen ninety nine"},
    {"in 1905", "in nineteen oh five"},
    {"1900", "nineteen hundred"},
    {"2005", "two thousand five"},
    {"2024", "twenty twenty four"},
    {"1066", "one thousand sixty six"},
    {"2100", "two thousand one hundred"},
    {"1,999", "one thousand nine hundred ninety nine"},
    {"the 1990s", "the nineteen nineties"},
    {"the 80's", "the eighties"},
    // Ordinals.
    {"1st 2nd 3rd 4th", "first second third fourth"},
    {"21st", "twenty first"},
    {"12th", "twelfth"},
    {"100th", "one hundredth"},
    {"the 1999th", "the one thousand nine hundred ninety ninth"},
    {"1,000th", "one thousandth"},
    {"1234567890123456th", "one two three four five six seven eight nine zero one two three "
                           "four five six"},
    {"1900s", "nineteen hundreds"},
    // Times.
    {"10:30", "ten thirty"},
    {"at 9:05", "at nine oh five"},
    {"10:00", "ten o'clock"},
    {"10:00 pm", "ten pm"},
    {"10:00 a.m.", "ten a m ."},
    {"24:00", "twenty four o'clock"},
    {"25:30", "twenty five , thirty"},  // no hour 25: a number, a pause, a number
    {"9:60", "nine , sixty"},
    {"10:300", "ten , three hundred"},
    {"-10:30", "minus ten , thirty"},
    // Currency and percent.
    {"$5", "five dollars"},
    {"$1", "one dollar"},
    {"$5.50", "five dollars fifty cents"},
    {"$1.01", "one dollar one cent"},
    {"$0.99", "ninety nine cents"},
    {"$.50", "fifty cents"},
    {"$5.00", "five dollars"},
    {"$1,000,000", "one million dollars"},
    {"$5 million", "five million dollars"},
    {"$2.5 billion", "two point five billion dollars"},
    {"$5.125", "five point one two five dollars"},
    {"-$3", "minus three dollars"},
    {"€20", "twenty euros"},
    {"€1.50", "one euro fifty cents"},
    {"5€", "five euros"},
    {"£1.01", "one pound one penny"},
    {"£3.20", "three pounds twenty pence"},
    {"¥500", "five hundred yen"},
    {"50¢", "fifty cents"},
    {"10%", "ten percent"},
    {"3.5% rise", "three point five percent rise"},
    {"10 %", "ten percent"},
    {"1¢", "one cent"},
    {"1.5¢", "one point five cents"},
    {"$1.5", "one dollar fifty cents"},
    {"$0.00", "zero dollars"},
    {"$1 million", "one million dollars"},
    {"$1,000.50", "one thousand dollars fifty cents"},
    {"$1.2.3", "one dollar twenty cents . three"},  // one decimal run is money, the rest not
    {"¥1.50", "one point five zero yen"},
    {"£0.01", "one penny"},
    {"-$.50 off", "minus fifty cents off"},
    {"5th€ million", "fifth million"},  // an ordinal is not money: no scale taken in
    {"1999%", "one thousand nine hundred ninety nine percent"},
    {"-1999", "minus one thousand nine hundred ninety nine"},
    // Past the cardinal reading (more than 15 digits) the amount is digits; before, the whole
    // units wrapped around uint64 and 2^64 dollars were taken for none ("fifty cents").
    {"$18446744073709551616.50", "one eight four four six seven four four zero seven three "
                                 "seven zero nine five five one six one six dollars fifty cents"},
    // Abbreviations.
    {"Dr. Smith", "doctor smith"},
    {"Mr. and Mrs. Jones", "mister and missus jones"},
    {"Ms. Lee", "miz lee"},
    {"Mr Brown", "mister brown"},
    {"St. Louis", "saint louis"},
    {"In St. Louis", "in saint louis"},
    {"Baker St.", "baker street ."},
    {"I live on Baker St. It is nice.", "i live on baker street . it is nice ."},
    {"42 St. is busy", "forty two street is busy"},
    {"the st. was wet", "the street was wet"},
    {"apples, pears, etc.", "apples , pears , et cetera ."},
    {"apples etc. Then pears", "apples et cetera . then pears"},
    {"apples etc. and pears", "apples et cetera and pears"},
    {"cats vs. dogs", "cats versus dogs"},
    {"cats vs dogs", "cats versus dogs"},
    {"fruit, e.g. apples", "fruit , for example apples"},
    {"that is, i.e. this", "that is , that is this"},
    {"No. 5", "number five"},
    {"No.5", "number five"},
    {"No. I won't.", "no . i won't ."},
    {"Say no.", "say no ."},
    {"the U.S.A. is big", "the u s a is big"},
    {"at 5 p.m.", "at five p m ."},
    {"Acme Inc. Next", "acme incorporated . next"},
    {"Prof. Plum", "professor plum"},
    {"Dr.", "doctor ."},
    {"on Jan. 5th", "on january fifth"},
    {"Sept. 11", "september eleven"},
    {"I met Jan. He", "i met jan . he"},
    // Symbols.
    {"salt & pepper", "salt and pepper"},
    {"AT&T", "AT and t"},
    {"2+2=4", "two plus two equals four"},
    {"C++", "c plus plus"},
    {"me@example.com", "me at example dot com"},
    {"#1", "number one"},
    {"3×4", "three times four"},
    {"30°", "thirty degrees"},
    // Apostrophes.
    {"don't", "don't"},
    {"it’s", "it's"},
    {"5 o'clock", "five o'clock"},
    {"'quoted'", "quoted"},
    {"the dogs' bowls", "the dogs bowls"},
    {"rock 'n' roll", "rock n roll"},
    // Hyphens and dashes.
    {"well-known", "well known"},
    {"state-of-the-art", "state of the art"},
    {"wait - what", "wait , what"},
    {"wait—what", "wait , what"},
    {"wait -- what", "wait , what"},
    {"COVID-19", "COVID nineteen"},
    // Diacritics and case folding beyond ASCII.
    {"café", "cafe"},
    {"naïve", "naive"},
    {"Ångström", "angstrom"},
    {"Straße", "strasse"},
    {"Æsop", "aesop"},
    {"smørrebrød", "smorrebrod"},
    {"ÉCOLE", "ECOLE"},
    {"É", "e"},
    {"Łódź", "lodz"},
    {"Œuvre", "oeuvre"},
    {"façade", "facade"},
    {"cafe\xCC\x81", "cafe"},  // e + combining acute
    {"ﬁne", "fine"},
    {"ｆｕｌｌ", "full"},
    // All caps.
    {"XYZ", "XYZ"},
    {"NASA is here", "NASA is here"},
    {"NASA's rocket", "NASA'S rocket"},
    {"A cat", "a cat"},
    {"iPhone", "iphone"},
    {"OK.", "OK ."},
    // Emoji and other symbols.
    {"I ❤ you", "i you"},
    {"hi😀there", "hi there"},
    {"👍🏽 yes", "yes"},
    {"Привет world", "world"},
    {"a * b", "a b"},
    // Pauses: collapse, leading, trailing, kinds, quotes and brackets.
    {"Wait... what?!", "wait . what ."},
    {"Hi , . there", "hi . there"},
    {"one; two: three", "one , two , three"},
    {"...hello", "hello"},
    {", hello", "hello"},
    {"hello,", "hello ,"},
    {"hello…", "hello ."},
    {"He said \"hi\" (twice).", "he said hi twice ."},
    {"[note] {x} <y>", "note x y"},
    {"\"Stop!\" she said.", "stop . she said ."},
    {"¿Qué?", "que ."},
    // Control characters, tabs, newlines, NUL, invalid UTF-8.
    {"tab\there", "tab here"},
    {"line\nbreak\r\nend", "line break end"},
    {"a\x01" "b", "ab"},
    {"caf\xE9", "cafe"},                        // Latin-1 byte repaired
    {"\x93quoted\x94", "quoted"},               // CP1252 curly quotes
    {"bad\x81zone", "bad zone"},              // undefined in CP1252: U+FFFD, a separator
    {"bad\xFF\xFEzone", "badythzone"},         // CP1252 ÿ þ are letters
    {"x\xC0\xAFy", "xa y"},                     // overlong '/': À, then a stray macron
    {"non\xC2\xA0" "breaking", "non breaking"},  // NBSP
    {"soft\xC2\xAD" "hyphen", "softhyphen"},
    {"zero\xE2\x80\x8Bwidth", "zerowidth"},
};

TEST(TextNormalizerTest, DataTable) {
  for (const auto& c : kCases) {
    EXPECT_EQ(render(normalize_text(c.input)), c.expected) << "input: " << c.input;
  }
}

TEST(TextNormalizerTest, NulBytesAreDropped) {
  const std::string s("a\0b c\0", 6);
  EXPECT_EQ(render(normalize_text(s)), "ab c");
}

TEST(TextNormalizerTest, CountsCodePointsAfterRepair) {
  EXPECT_EQ(normalize_text("café").input_chars, 4u);
  EXPECT_EQ(normalize_text("caf\xE9").input_chars, 4u);
  EXPECT_EQ(normalize_text("😀").input_chars, 1u);
  EXPECT_FALSE(normalize_text("café").truncated);
}

TEST(TextNormalizerTest, TruncatesAtTheLastWordBoundary) {
  struct Trunc {
    const char* input;
    std::size_t max_chars;
    const char* expected;
    bool truncated;
  };
  const std::vector<Trunc> table{
      {"hello world again", 100, "hello world again", false},
      {"hello world again", 17, "hello world again", false},
      {"hello world again", 16, "hello world", true},
      {"hello world again", 11, "hello world", true},
      {"hello world again", 10, "hello", true},
      {"hello world again", 5, "hello", true},
      {"hello world again", 4, "hell", true},  // one word longer than the bound: hard cut
      {"café au lait", 6, "cafe", true},         // counted in code points, not bytes
      {"abc", 0, "", true},
  };
  for (const auto& t : table) {
    NormalizeOptions o;
    o.max_chars = t.max_chars;
    const NormalizedText n = normalize_text(t.input, o);
    EXPECT_EQ(render(n), t.expected) << t.input << " @" << t.max_chars;
    EXPECT_EQ(n.truncated, t.truncated) << t.input << " @" << t.max_chars;
  }
  // The default bound is 1000 code points.
  std::string long_text;
  for (int k = 0; k < 300; ++k) long_text += "word ";  // 1500 code points
  const NormalizedText n = normalize_text(long_text);
  EXPECT_TRUE(n.truncated);
  EXPECT_EQ(n.input_chars, 1500u);
  EXPECT_EQ(n.tokens.size(), 200u);
}

TEST(NumberWordsTest, Cardinals) {
  struct Row {
    std::int64_t n;
    const char* words;
  };
  const std::vector<Row> table{
      {0, "zero"},
      {13, "thirteen"},
      {20, "twenty"},
      {42, "forty two"},
      {100, "one hundred"},
      {101, "one hundred one"},
      {999, "nine hundred ninety nine"},
      {1000, "one thousand"},
      {1001, "one thousand one"},
      {1000000, "one million"},
      {1000001, "one million one"},
      {123456789, "one hundred twenty three million four hundred fifty six thousand seven "
                  "hundred eighty nine"},
      {2000000000, "two billion"},
      {-7, "minus seven"},
      {INT64_MIN, "minus nine quintillion two hundred twenty three quadrillion three hundred "
                  "seventy two trillion thirty six billion eight hundred fifty four million "
                  "seven hundred seventy five thousand eight hundred eight"},
  };
  for (const auto& r : table) {
    Words w;
    append_signed_cardinal(r.n, w);
    EXPECT_EQ(join_words(w), r.words) << r.n;
  }
}

TEST(NumberWordsTest, OrdinalsYearsDecimals) {
  auto ord = [](std::uint64_t n) { Words w; append_ordinal(n, w); return join_words(w); };
  auto year = [](std::uint32_t y) { Words w; append_year(y, w); return join_words(w); };
  auto dec = [](const char* s) {
    Words w;
    return append_decimal(s, w) ? join_words(w) : std::string("<invalid>");
  };
  const std::vector<std::pair<std::string, std::string>> table{
      {ord(1), "first"},        {ord(2), "second"},        {ord(3), "third"},
      {ord(5), "fifth"},        {ord(8), "eighth"},        {ord(9), "ninth"},
      {ord(11), "eleventh"},    {ord(12), "twelfth"},      {ord(20), "twentieth"},
      {ord(21), "twenty first"}, {ord(100), "one hundredth"}, {ord(1000000), "one millionth"},
      {year(1999), "nineteen ninety nine"}, {year(1905), "nineteen oh five"},
      {year(1900), "nineteen hundred"},     {year(2000), "two thousand"},
      {year(2005), "two thousand five"},    {year(2010), "twenty ten"},
      {year(1066), "one thousand sixty six"},
      {dec("3.5"), "three point five"},     {dec("-7"), "minus seven"},
      {dec("3.14"), "three point one four"}, {dec(".5"), "point five"},
      {dec("0012"), "zero zero one two"},   {dec("1."), "<invalid>"},
      {dec("1a"), "<invalid>"},             {dec("-"), "<invalid>"},
      {plural_number_word("ninety"), "nineties"}, {plural_number_word("six"), "sixes"},
      {plural_number_word("hundred"), "hundreds"},
  };
  for (const auto& [got, want] : table) EXPECT_EQ(got, want);
}

// Invariants on arbitrary input: every word non-empty, only a-z and ', apostrophes only
// between letters; no leading pause; no two pauses in a row.
void check_invariants(const NormalizedText& n, const std::string& input) {
  for (std::size_t k = 0; k < n.tokens.size(); ++k) {
    const TextToken& t = n.tokens[k];
    if (t.kind == TextToken::Kind::Pause) {
      ASSERT_NE(k, 0u) << "leading pause for input of " << input.size() << " bytes";
      ASSERT_NE(n.tokens[k - 1].kind, TextToken::Kind::Pause) << "two pauses in a row";
      continue;
    }
    ASSERT_FALSE(t.text.empty());
    for (std::size_t p = 0; p < t.text.size(); ++p) {
      const char c = t.text[p];
      if (c == '\'') {
        ASSERT_TRUE(p > 0 && p + 1 < t.text.size()) << t.text;
      } else {
        ASSERT_TRUE(c >= 'a' && c <= 'z') << t.text;
      }
    }
  }
  ASSERT_LE(n.input_chars, input.size());
}

TEST(TextNormalizerTest, RandomBytesKeepInvariants) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 300);
  for (int iter = 0; iter < 3000; ++iter) {
    std::string s(static_cast<std::size_t>(len(rng)), '\0');
    for (auto& ch : s) ch = static_cast<char>(byte(rng));
    NormalizeOptions o;
    o.max_chars = 200;
    const NormalizedText n = normalize_text(s, o);
    check_invariants(n, s);
    if (HasFatalFailure()) return;
  }
}

TEST(TextNormalizerTest, RandomFragmentsKeepInvariants) {
  // Random bytes rarely form numbers or abbreviations; shuffled fragments reach those paths.
  const std::vector<std::string> fragments{
      "1",  "9",   "0",  ",",  ".",  "-",  "$",  "\xE2\x82\xAC", "%", ":",  "'",  "st", "nd",
      "s",  "Dr",  "St", "No", "e",  "g",  "U",  " ",            "!", "\xC3\xA9",
      "\xF0\x9F\x98\x80",
      "\xE2\x80\x99", "&", "#", "\xC2\xA2", "\xE2\x80\x93", "A", "\t", "\xFF", "1999", "million",
      "etc", "pm", "\xCC\x81"};
  std::mt19937 rng(777);
  std::uniform_int_distribution<std::size_t> pick(0, fragments.size() - 1);
  std::uniform_int_distribution<int> len(0, 40);
  for (int iter = 0; iter < 5000; ++iter) {
    std::string s;
    for (int k = len(rng); k > 0; --k) s += fragments[pick(rng)];
    check_invariants(normalize_text(s), s);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace talkface::core
