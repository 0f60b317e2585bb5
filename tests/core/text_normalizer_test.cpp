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
    {"123456789",
     "one hundred twenty three million four hundred fifty six thousand seven hundred "
     "eighty nine"},
    {"3000000000", "three billion"},
    {"-7 degrees", "minus seven degrees"},
    {"It is -3.5 out", "it is minus three point five out"},
    {"3.14", "three point one four"},
    {"0.5", "zero point five"},
    {".25", "point two five"},
    {"version 1.2.3", "version one point two point three"},
    {"007", "zero zero seven"},
    {"1234567890123456",
     "one two three four five six seven eight nine zero one two three four "
     "five six"},
    {"3-4", "three to four"},
    {"555-1234", "five five five , one two three four"},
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
    {"1234567890123456th",
     "one two three four five six seven eight nine zero one two three "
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
    {"$18446744073709551616.50",
     "one eight four four six seven four four zero seven three "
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
    {"a\x01"
     "b",
     "ab"},
    {"caf\xE9", "cafe"},                // Latin-1 byte repaired
    {"\x93quoted\x94", "quoted"},       // CP1252 curly quotes
    {"bad\x81zone", "bad zone"},        // undefined in CP1252: U+FFFD, a separator
    {"bad\xFF\xFEzone", "badythzone"},  // CP1252 ÿ þ are letters
    {"x\xC0\xAFy", "xa y"},             // overlong '/': À, then a stray macron
    {"non\xC2\xA0"
     "breaking",
     "non breaking"},  // NBSP
    {"soft\xC2\xAD"
     "hyphen",
     "softhyphen"},
    {"zero\xE2\x80\x8Bwidth", "zerowidth"},
};

TEST(TextNormalizerTest, DataTable) {
  for (const auto& c : kCases) {
    EXPECT_EQ(render(normalize_text(c.input)), c.expected) << "input: " << c.input;
  }
}

// What the voice says aloud: telephone numbers, ranges, Roman numerals, temperatures and
// acronyms with an s (issue 15), with the readings around them that must not change.
const std::vector<Case> kSpokenCases{
    // Telephone numbers: group by group, digit by digit, a short pause between groups.
    {"call 555-0123", "call five five five , zero one two three"},
    {"555-0123.", "five five five , zero one two three ."},
    {"555-123-4567", "five five five , one two three , four five six seven"},
    {"(555) 123-4567", "five five five , one two three , four five six seven"},
    {"(555)123-4567", "five five five , one two three , four five six seven"},
    {"555.123.4567", "five five five , one two three , four five six seven"},
    {"1-555-123-4567", "one , five five five , one two three , four five six seven"},
    {"1 (555) 123-4567", "one , five five five , one two three , four five six seven"},
    {"1-800-555-0199", "one , eight hundred , five five five , zero one nine nine"},
    {"(900) 555-0100", "nine hundred , five five five , zero one zero zero"},
    {"555-800-1234", "five five five , eight zero zero , one two three four"},
    {"+1 555 123 4567", "plus one , five five five , one two three , four five six seven"},
    {"+1-800-555-0199", "plus one , eight hundred , five five five , zero one nine nine"},
    {"+1 (555) 123-4567", "plus one , five five five , one two three , four five six seven"},
    {"+44 20 7946 0958", "plus four four , two zero , seven nine four six , zero nine five eight"},
    {"+15551234567", "plus one five five five one two three four five six seven"},
    {"+1 555 123 4567 3 times",
     "plus one , five five five , one two three , four five six seven "
     "three times"},
    {"Call 555-0123, or 555-0199",
     "call five five five , zero one two three , or five five five "
     ", zero one nine nine"},
    {"(555) 123-4567!", "five five five , one two three , four five six seven ."},
    {"(555) 123 4567", "five five five , one two three , four five six seven"},
    {"Tel: 555-0123.", "tel , five five five , zero one two three ."},
    // Not telephone numbers.
    {"+5 degrees", "plus five degrees"},
    {"+100000", "plus one hundred thousand"},
    {"2+2", "two plus two"},
    {"555.1234", "five hundred fifty five point one two three four"},
    {"555 123 4567",
     "five hundred fifty five one hundred twenty three four thousand five hundred "
     "sixty seven"},
    {"12-555-1234", "twelve five hundred fifty five twelve thirty four"},
    {"555-1234-5", "five hundred fifty five twelve thirty four five"},
    {"555-12345", "five hundred fifty five to twelve thousand three hundred forty five"},
    {"x555-1234", "x five hundred fifty five to twelve thirty four"},
    {"192.168.1.1", "one hundred ninety two point one six eight point one point one"},
    {"(see 555)", "see five hundred fifty five"},
    // Ranges: two numbers joined by '-' read "to"; a chain of three does not.
    {"2023-2024", "twenty twenty three to twenty twenty four"},
    {"3-4 people", "three to four people"},
    {"500-1000 people", "five hundred to one thousand people"},
    {"pages 10-20", "pages ten to twenty"},
    {"10:30-11:30", "ten thirty to eleven thirty"},
    {"5%-10%", "five percent to ten percent"},
    {"1.5-2.5 kg", "one point five to two point five kg"},
    {"ages 18-25.", "ages eighteen to twenty five ."},
    {"$5-10", "five dollars to ten"},
    {"1-2-3", "one two three"},
    {"1-800-FLOWERS", "one eight hundred FLOWERS"},
    {"in 1914-1918", "in nineteen fourteen to nineteen eighteen"},
    {"2024-05-06", "twenty twenty four zero five zero six"},
    {"-3-4", "minus three to four"},
    {"3 - 4", "three , four"},
    {"1990–1995", "nineteen ninety to nineteen ninety five"},
    {"COVID-19", "COVID nineteen"},
    {"mp3-4", "mp three to four"},
    // Roman numerals after regnal names: "the" and the ordinal.
    {"Henry VIII", "henry the eighth"},
    {"Louis XIV", "louis the fourteenth"},
    {"Elizabeth II", "elizabeth the second"},
    {"Henry I", "henry the first"},
    {"Henry V was king", "henry the fifth was king"},
    {"Pope John Paul II", "pope john paul the second"},
    {"Henry VIII, Edward VI and Mary I", "henry the eighth , edward the sixth and mary the first"},
    {"Pope Benedict XVI spoke", "pope benedict the sixteenth spoke"},
    {"Louis XVIII", "louis the eighteenth"},
    {"Henry VIII's wives", "henry the eighth's wives"},
    {"At Henry I's court", "at henry the first's court"},
    {"Henry I of England", "henry the first of england"},
    {"King John I was", "king john the first was"},
    {"Thanks John I owe you", "thanks john i owe you"},
    {"Elizabeth I and Mary", "elizabeth i and mary"},
    {"Henry the VIII", "henry the eighth"},
    {"the the VIII", "the the VIII"},
    {"King Charles III.", "king charles the third ."},
    {"HENRY VIII", "HENRY the eighth"},
    {"under Ramesses II", "under ramesses the second"},
    {"the Emperor Mehmed II", "the emperor mehmed the second"},
    // After counted nouns: the cardinal.
    {"World War II", "world war two"},
    {"World War I", "world war one"},
    {"WORLD WAR II", "WORLD WAR two"},
    {"Chapter IV", "chapter four"},
    {"Part I", "part one"},
    {"Act III, Scene II", "act three , scene two"},
    {"Super Bowl LVII", "super bowl fifty seven"},
    {"Type II diabetes", "type two diabetes"},
    {"Title IX", "title nine"},
    {"Volume XII", "volume twelve"},
    {"Chapter MCMXCIX", "chapter one thousand nine hundred ninety nine"},
    // Not numerals: the pronoun, initials, acronyms, other cases and forms.
    {"Then I went", "then i went"},
    {"I think so", "i think so"},
    {"When I was", "when i was"},
    {"Malcolm X", "malcolm x"},
    {"Generation X", "generation x"},
    {"Give IV fluids", "give IV fluids"},
    {"a VIII", "a VIII"},
    {"Henry viii", "henry viii"},
    {"Henry IIII", "henry IIII"},
    {"Henry IC", "henry IC"},
    {"DJ MIX", "DJ MIX"},
    {"Big MIX", "big MIX"},
    {"John CV", "john CV"},
    {"Washington DC", "washington DC"},
    {"John Smith MD", "john smith MD"},
    {"Part D", "part d"},
    {"George C. Marshall", "george c . marshall"},
    {"Henry, VIII", "henry , VIII"},
    {"Sony LCD", "sony LCD"},
    {"Apple II", "apple II"},  // a sentence start is not a name,
    // Temperatures.
    {"It's 72°F", "it's seventy two degrees fahrenheit"},
    {"72 °F", "seventy two degrees fahrenheit"},
    {"72° F.", "seventy two degrees fahrenheit ."},
    {"-5°C", "minus five degrees celsius"},
    {"1°C", "one degree celsius"},
    {"-1°F", "minus one degree fahrenheit"},
    {"0.5°C", "zero point five degrees celsius"},
    {"72°f", "seventy two degrees fahrenheit"},
    {"20℃", "twenty degrees celsius"},
    {"68℉", "sixty eight degrees fahrenheit"},
    {"30°", "thirty degrees"},
    {"1°", "one degree"},
    {"90° turn", "ninety degrees turn"},
    {"30° Celsius", "thirty degrees celsius"},
    {"90° Clockwise", "ninety degrees clockwise"},
    {"72F", "seventy two f"},
    {"°C", "degrees celsius"},
    {"°", "degrees"},
    {"2024°F", "two thousand twenty four degrees fahrenheit"},
    {"15-20°C", "fifteen to twenty degrees celsius"},
    // All-caps acronyms with a plural or possessive s: spelled, the s on the last letter.
    {"GPUs", "g p u's"},
    {"CEO's", "c e o's"},
    {"the GPU's fan", "the g p u's fan"},
    {"CDs and DVDs", "c d's and d v d's"},
    {"two PCs", "two p c's"},
    {"HTMLs", "h t m l's"},
    {"JPEGs", "j p e g's"},
    {"XYZ's", "x y z's"},
    {"NASA's rocket", "NASA'S rocket"},
    {"NATOs", "natos"},
    {"GPU", "GPU"},
    {"GPUS", "GPUS"},
    {"Is", "is"},
    {"ISs", "i s's"},
    // Regressions: what already worked reads the same.
    {"Dr. Smith paid $5.50 at 10:30", "doctor smith paid five dollars fifty cents at ten thirty"},
    {"the 21st of May, 1999", "the twenty first of may , nineteen ninety nine"},
    {"$5 million", "five million dollars"},
    {"10%", "ten percent"},
    {"St. Louis", "saint louis"},
    {"NASA is here", "NASA is here"},
    {"I saw a cat", "i saw a cat"},
    {"the 1990s", "the nineteen nineties"},
    {"No. 5", "number five"},
    {"1,000,000", "one million"},
    // Edge cases: nothing to say, control characters.
    {"...", ""},
    {"°°", "degrees degrees"},
    {"- - -", ""},
    {"\x01\x02\x7F", ""},
    {"555\x01-0123", "five five five , zero one two three"},
    {"Henry\tVIII", "henry the eighth"},
};

TEST(TextNormalizerTest, SpokenDataTable) {
  EXPECT_GE(kSpokenCases.size(), 100u);
  for (const auto& c : kSpokenCases) {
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
      {"café au lait", 6, "cafe", true},       // counted in code points, not bytes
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
      {123456789,
       "one hundred twenty three million four hundred fifty six thousand seven "
       "hundred eighty nine"},
      {2000000000, "two billion"},
      {-7, "minus seven"},
      {INT64_MIN,
       "minus nine quintillion two hundred twenty three quadrillion three hundred "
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
  auto ord = [](std::uint64_t n) {
    Words w;
    append_ordinal(n, w);
    return join_words(w);
  };
  auto year = [](std::uint32_t y) {
    Words w;
    append_year(y, w);
    return join_words(w);
  };
  auto dec = [](const char* s) {
    Words w;
    return append_decimal(s, w) ? join_words(w) : std::string("<invalid>");
  };
  const std::vector<std::pair<std::string, std::string>> table{
      {ord(1), "first"},
      {ord(2), "second"},
      {ord(3), "third"},
      {ord(5), "fifth"},
      {ord(8), "eighth"},
      {ord(9), "ninth"},
      {ord(11), "eleventh"},
      {ord(12), "twelfth"},
      {ord(20), "twentieth"},
      {ord(21), "twenty first"},
      {ord(100), "one hundredth"},
      {ord(1000000), "one millionth"},
      {year(1999), "nineteen ninety nine"},
      {year(1905), "nineteen oh five"},
      {year(1900), "nineteen hundred"},
      {year(2000), "two thousand"},
      {year(2005), "two thousand five"},
      {year(2010), "twenty ten"},
      {year(1066), "one thousand sixty six"},
      {dec("3.5"), "three point five"},
      {dec("-7"), "minus seven"},
      {dec("3.14"), "three point one four"},
      {dec(".5"), "point five"},
      {dec("0012"), "zero zero one two"},
      {dec("1."), "<invalid>"},
      {dec("1a"), "<invalid>"},
      {dec("-"), "<invalid>"},
      {plural_number_word("ninety"), "nineties"},
      {plural_number_word("six"), "sixes"},
      {plural_number_word("hundred"), "hundreds"},
  };
  for (const auto& [got, want] : table) EXPECT_EQ(got, want);
}

TEST(NumberWordsTest, RomanValues) {
  const std::vector<std::pair<const char*, unsigned>> table{
      {"I", 1},
      {"IV", 4},
      {"VIII", 8},
      {"ix", 9},
      {"XIV", 14},
      {"XL", 40},
      {"LVII", 57},
      {"XC", 90},
      {"CD", 400},
      {"MIX", 1009},
      {"MCMXCIX", 1999},
      {"MMMCMXCIX", 3999},
      {"MMMDCCCLXXXVIII", 3888},
      {"", 0},
      {"IIII", 0},
      {"IC", 0},
      {"VX", 0},
      {"LCD", 0},
      {"MMMM", 0},
      {"VV", 0},
      {"IIX", 0},
      {"XIIII", 0},
      {"ABC", 0},
      {"I'S", 0},
      {"MMMDCCCLXXXVIIII", 0},
  };
  for (const auto& [letters, value] : table) EXPECT_EQ(roman_value(letters), value) << letters;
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
  const std::vector<std::string> fragments{"1",
                                           "9",
                                           "0",
                                           ",",
                                           ".",
                                           "-",
                                           "$",
                                           "\xE2\x82\xAC",
                                           "%",
                                           ":",
                                           "'",
                                           "st",
                                           "nd",
                                           "s",
                                           "Dr",
                                           "St",
                                           "No",
                                           "e",
                                           "g",
                                           "U",
                                           " ",
                                           "!",
                                           "\xC3\xA9",
                                           "\xF0\x9F\x98\x80",
                                           "\xE2\x80\x99",
                                           "&",
                                           "#",
                                           "\xC2\xA2",
                                           "\xE2\x80\x93",
                                           "A",
                                           "\t",
                                           "\xFF",
                                           "1999",
                                           "million",
                                           "etc",
                                           "pm",
                                           "\xCC\x81",
                                           "(",
                                           ")",
                                           "+",
                                           "555",
                                           "\xC2\xB0",
                                           "F",
                                           "C",
                                           "VIII",
                                           "I",
                                           "MIX",
                                           "Henry",
                                           "War",
                                           "the",
                                           "GPU",
                                           "'s"};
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

// 5,000 characters of what a visitor may paste: cut where the bound of today cuts (1000 code
// points, at the last space), no crash, and what is said is what the kept part says alone.
TEST(TextNormalizerTest, LongSpokenTextIsCut) {
  std::string text;
  while (text.size() < 5000)
    text +=
        "Call 555-0123 at 72\xC2\xB0"
        "F, Henry VIII's GPUs. ";
  text.resize(5000);
  std::size_t code_points = 0, bound_byte = 0;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if ((static_cast<unsigned char>(text[k]) & 0xC0) == 0x80) continue;
    if (code_points++ == 1000) bound_byte = k;
  }
  const NormalizedText n = normalize_text(text);
  EXPECT_TRUE(n.truncated);
  EXPECT_EQ(n.input_chars, code_points);
  check_invariants(n, text);
  const std::string kept = text.substr(0, text.rfind(' ', bound_byte));
  EXPECT_EQ(render(n), render(normalize_text(kept)));
  EXPECT_FALSE(n.tokens.empty());
}

}  // namespace
}  // namespace talkface::core
