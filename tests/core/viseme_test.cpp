#include "talkface/core/viseme.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace talkface::core {
namespace {

// The paper's table, row by row: each class and every phoneme it holds.
struct ClassRow {
  const char* name;
  std::vector<const char*> phonemes;
};

const std::vector<ClassRow> kPaperTable{
    {"CH", {"CH", "JH", "SH", "ZH"}}, {"K", {"K", "G", "N", "L"}}, {"T", {"T", "D", "S", "Z"}},
    {"P", {"P", "B", "M"}},           {"F", {"F", "V"}},           {"TH", {"TH", "DH"}},
    {"W", {"W", "R"}},                {"HH", {"HH"}},              {"Y", {"Y"}},
    {"NG", {"NG"}},                   {"EH", {"EH"}},              {"EY", {"EY"}},
    {"ER", {"ER"}},                   {"UH", {"UH"}},              {"AA", {"AA"}},
    {"AO", {"AO"}},                   {"AW", {"AW"}},              {"AY", {"AY"}},
    {"UW", {"UW"}},                   {"OW", {"OW"}},              {"OY", {"OY"}},
    {"IY", {"IY"}},                   {"IH", {"IH"}},              {"AE", {"AE"}},
    {"AH", {"AH"}},
};

TEST(VisemeTest, PaperTableMapsEveryPhonemeToItsClass) {
  std::set<std::string> seen;
  for (const auto& row : kPaperTable) {
    auto v = parse_viseme(row.name);
    ASSERT_TRUE(v) << row.name;
    EXPECT_EQ(viseme_name(*v), row.name);
    for (const char* ph : row.phonemes) {
      auto p = parse_phoneme(ph);
      ASSERT_TRUE(p) << ph;
      EXPECT_EQ(viseme_of(*p), *v) << ph << " should be in class " << row.name;
      EXPECT_TRUE(seen.insert(ph).second) << ph << " listed twice";
    }
  }
  EXPECT_EQ(seen.size(), 39u) << "the table must cover all 39 phonemes";
}

TEST(VisemeTest, TwentySixClassesWithClosedMouthLast) {
  EXPECT_EQ(kVisemeCount, 26);
  EXPECT_EQ(viseme_name(Viseme::CM), "CM");
  EXPECT_EQ(static_cast<int>(Viseme::CM), 25);
  for (int p = 0; p < kPhonemeCount; ++p)
    EXPECT_NE(viseme_of(static_cast<Phoneme>(p)), Viseme::CM) << "no phoneme is the rest mouth";
}

TEST(VisemeTest, ParseRejectsUnknownNames) {
  EXPECT_FALSE(parse_viseme("XX"));
  EXPECT_FALSE(parse_viseme(""));
  EXPECT_FALSE(parse_phoneme("Q"));
  EXPECT_EQ(parse_phoneme("AH0"), Phoneme::AH);
}

}  // namespace
}  // namespace talkface::core
