#include "talkface/core/text/lexicon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <span>
#include <string>

#include "talkface/core/text/cmudict_reader.hpp"

namespace talkface::core {
namespace {

std::string joined(Pronunciation p) {
  std::string s;
  for (Phoneme ph : p) {
    if (!s.empty()) s += ' ';
    s += phoneme_name(ph);
  }
  return s;
}

// The lexicon the build compiled from Debian's CMUdict, loaded once for all cases.
const Lexicon& built_lexicon() {
  static const Lexicon lex = [] {
    const std::string path = std::string(TALKFACE_BUILD_ASSETS_DIR) + "/lexicon.bin";
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
    auto r = Lexicon::from_bytes(std::move(bytes), path);
    if (!r) {
      ADD_FAILURE() << r.error().message;
      return Lexicon::from_bytes(Lexicon::compile({{"a", {{Phoneme::AH}}}}), "fallback").value();
    }
    return std::move(r).value();
  }();
  return lex;
}

struct LookupCase {
  const char* word;
  const char* first;  // expected default pronunciation
};

const LookupCase kLookups[] = {
    {"hello", "HH AH L OW"},  {"HELLO", "HH AH L OW"}, {"Hello", "HH AH L OW"},
    {"the", "DH AH"},         {"don't", "D OW N T"},   {"o'clock", "AH K L AA K"},
    {"it's", "IH T S"},       {"face", "F EY S"},      {"talking", "T AO K IH NG"},
    {"zebra", "Z IY B R AH"}, {"'cause", "K AH Z"},    {"mother", "M AH DH ER"},
};

TEST(LexiconTest, KnownWordsCaseInsensitive) {
  const Lexicon& lex = built_lexicon();
  for (const auto& c : kLookups) {
    EXPECT_TRUE(lex.contains(c.word)) << c.word;
    EXPECT_EQ(joined(lex.first(c.word)), c.first) << c.word;
  }
}

TEST(LexiconTest, VariantsKeptDefaultFirst) {
  const Lexicon& lex = built_lexicon();
  const auto a = lex.lookup("a");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(joined(a[0]), "AH");
  EXPECT_EQ(joined(a[1]), "EY");
  const auto either = lex.lookup("either");
  ASSERT_GE(either.size(), 2u);
  EXPECT_EQ(joined(either[0]), "IY DH ER");
  EXPECT_EQ(joined(either[1]), "AY DH ER");
}

TEST(LexiconTest, WholeDictionaryIsThere) {
  const Lexicon& lex = built_lexicon();
  // 134,723 pronunciation lines in Debian's cmudict-en-us.dict, of 125,945 distinct words.
  EXPECT_EQ(lex.pronunciation_count(), 134723u);
  EXPECT_EQ(lex.word_count(), 125945u);
}

TEST(LexiconTest, UnknownWordsAreEmpty) {
  const Lexicon& lex = built_lexicon();
  for (const char* w : {"", "qzxv", "hellox", "hell o", "\xc3\xa9"}) {
    EXPECT_FALSE(lex.contains(w)) << w;
    EXPECT_TRUE(lex.first(w).empty()) << w;
    EXPECT_TRUE(lex.lookup(w).empty()) << w;
  }
}

TEST(LexiconTest, CompileRoundTrip) {
  auto bytes = Lexicon::compile({{"Beta", {{Phoneme::B, Phoneme::EY}}},
                                 {"alpha", {{Phoneme::AE, Phoneme::L}, {Phoneme::AA}}},
                                 {"beta", {{Phoneme::B, Phoneme::IY}}}});
  auto lex = Lexicon::from_bytes(std::move(bytes), "mem");
  ASSERT_TRUE(lex) << lex.error().message;
  EXPECT_EQ(lex.value().word_count(), 2u);
  const auto beta = lex.value().lookup("BETA");
  ASSERT_EQ(beta.size(), 2u);
  EXPECT_EQ(joined(beta[0]), "B EY");
  EXPECT_EQ(joined(beta[1]), "B IY");
  EXPECT_EQ(joined(lex.value().lookup("alpha")[1]), "AA");
}

// A view searches the caller's bytes in place (here at an odd address, as a mapping of a file
// inside a bigger one could be), survives a move of the Lexicon, and is checked as from_bytes is.
TEST(LexiconTest, ViewSearchesTheCallersBytesInPlace) {
  const auto compiled = Lexicon::compile(
      {{"alpha", {{Phoneme::AE, Phoneme::L}}}, {"beta", {{Phoneme::B, Phoneme::EY}}}});
  std::vector<std::uint8_t> buffer(compiled.size() + 1);
  std::copy(compiled.begin(), compiled.end(), buffer.begin() + 1);
  const std::span<const std::uint8_t> bytes = std::span(buffer).subspan(1);
  auto r = Lexicon::view(bytes, "mapped.bin");
  ASSERT_TRUE(r) << r.error().message;
  const Lexicon lex = std::move(r).value();
  const Pronunciation beta = lex.first("Beta");
  EXPECT_EQ(joined(beta), "B EY");
  const auto* first_phone = reinterpret_cast<const std::uint8_t*>(beta.data());
  EXPECT_TRUE(first_phone >= bytes.data() && first_phone < bytes.data() + bytes.size())
      << "the pronunciation points into the caller's bytes, not a copy";
  buffer[1] = 'X';
  auto bad = Lexicon::view(std::span(buffer).subspan(1), "mapped.bin");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("mapped.bin: corrupt lexicon: bad magic"), std::string::npos)
      << bad.error().message;
}

// Every kind of damage gives an error that names the file and says what is wrong.
struct CorruptCase {
  const char* what;
  void (*damage)(std::vector<std::uint8_t>&);
  const char* expect;
};

const CorruptCase kCorrupt[] = {
    {"empty", [](auto& b) { b.clear(); }, "too short"},
    {"magic", [](auto& b) { b[0] = 'X'; }, "bad magic"},
    {"version", [](auto& b) { b[4] = 9; }, "version 9"},
    {"truncated", [](auto& b) { b.resize(b.size() - 3); }, "header implies"},
    {"extra bytes", [](auto& b) { b.push_back(0); }, "header implies"},
    {"phone out of range", [](auto& b) { b.back() = 200; }, "phone byte out of range"},
    {"offset out of order", [](auto& b) { b[24 + 4] = 0xFF; }, "word offsets"},
};

// The error of loading (which reads the header) or else of verify() (which reads the rest);
// a lexicon that loads in spite of damage is searched first, which must stay inside its bytes
// and give only phonemes.
std::string load_or_verify_error(std::vector<std::uint8_t> bytes, const char* name) {
  auto r = Lexicon::from_bytes(std::move(bytes), name);
  if (!r) return r.error().message;
  for (const char* w : {"aa", "bb", "ab", "ba", "zz", ""})
    for (const Pronunciation& p : r.value().lookup(w))
      for (Phoneme ph : p) EXPECT_LT(int(ph), kPhonemeCount) << w;
  const Status v = r.value().verify();
  return v.ok() ? std::string() : v.error().message;
}

TEST(LexiconTest, CorruptBytesGiveNamedErrors) {
  const auto good = Lexicon::compile({{"aa", {{Phoneme::AA}}}, {"bb", {{Phoneme::B}}}});
  ASSERT_EQ(load_or_verify_error(good, "/data/lexicon.bin"), "");
  for (const auto& c : kCorrupt) {
    auto bytes = good;
    c.damage(bytes);
    const std::string e = load_or_verify_error(std::move(bytes), "/data/lexicon.bin");
    ASSERT_FALSE(e.empty()) << c.what;
    EXPECT_NE(e.find("/data/lexicon.bin"), std::string::npos) << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.what << ": " << e;
  }
}

TEST(LexiconTest, UnsortedWordsRejected) {
  auto bytes = Lexicon::compile({{"ab", {{Phoneme::AA}}}, {"ba", {{Phoneme::B}}}});
  // Swap the two words' strings in the pool ("abba" -> "baab").
  const std::size_t pool = bytes.size() - 4 - 2;  // 4 string bytes, 2 phone bytes
  std::swap(bytes[pool], bytes[pool + 2]);
  std::swap(bytes[pool + 1], bytes[pool + 3]);
  const std::string e = load_or_verify_error(std::move(bytes), "x.bin");
  EXPECT_NE(e.find("x.bin: corrupt lexicon: words not sorted"), std::string::npos) << e;
}

// What a damaged pronunciation reads as before verify() finds it: nothing, not a bad phoneme.
TEST(LexiconTest, DamagedPhoneReadsAsNoPronunciation) {
  auto bytes = Lexicon::compile({{"aa", {{Phoneme::AA}}}, {"bb", {{Phoneme::B}}}});
  bytes.back() = 200;  // bb's phone
  auto r = Lexicon::from_bytes(std::move(bytes), "x.bin");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(joined(r.value().first("aa")), "AA");
  EXPECT_TRUE(r.value().first("bb").empty());
  EXPECT_TRUE(r.value().lookup("bb").empty());
}

TEST(CmudictReaderTest, ParsesVariantsAndReportsBadLines) {
  auto ok = read_cmudict(";;; comment\nread R IY D\nread(2) R EH D\nbook B UH K\n", "d");
  ASSERT_TRUE(ok) << ok.error().message;
  ASSERT_EQ(ok.value().entries.size(), 2u);
  EXPECT_EQ(ok.value().entries[0].first, "read");
  EXPECT_EQ(ok.value().entries[0].second.size(), 2u);
  EXPECT_EQ(ok.value().lines, 3u);

  auto bad = read_cmudict("good G UH D\nbad B QQ D\n", "cmu.dict");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "cmu.dict:2: unknown phoneme 'QQ' for 'bad'");
  auto empty = read_cmudict("word\n", "cmu.dict");
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().message, "cmu.dict:1: no pronunciation for 'word'");
}

}  // namespace
}  // namespace talkface::core
