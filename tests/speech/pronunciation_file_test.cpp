// The user's pronunciation file: good lines, and every bad line named with FILE:LINE.
#include "speech/pronunciation_file.hpp"

#include <gtest/gtest.h>

namespace sp = talkface::platform::speech;
using P = talkface::core::Phoneme;

TEST(PronunciationFile, ParsesWordsCommentsAndStress) {
  const auto t = sp::parse_pronunciations(
      "# names the lexicon gets wrong\n"
      "Nguyen  W IH1 N   # stress given\n"
      "\n"
      "tomato t ah m aa t ow\r\n"
      "don't D OW N T\n",
      "p.txt");
  ASSERT_TRUE(t) << t.error().message;
  ASSERT_EQ(t.value().size(), 3u);
  const auto& n = t.value().at("nguyen");
  EXPECT_EQ(n.phonemes, (std::vector<P>{P::W, P::IH, P::N}));
  EXPECT_EQ(n.flite_phones, "w ih1 n");
  EXPECT_EQ(n.line, 2);
  // No digits: the first full vowel is stressed, as core::phonemize infers it.
  EXPECT_EQ(t.value().at("tomato").flite_phones, "t ah0 m aa1 t ow0");
  EXPECT_EQ(t.value().at("don't").flite_phones, "d ow1 n t");
}

TEST(PronunciationFile, SecondaryStressIsStressForFlite) {
  const auto t = sp::parse_pronunciations("a EY2\n", "p.txt");
  ASSERT_TRUE(t);
  EXPECT_EQ(t.value().at("a").flite_phones, "ey1");
}

TEST(PronunciationFile, EveryBadLineIsNamed) {
  struct Case {
    const char* text;
    const char* error;
  };
  for (const Case& c : {
           Case{"w0rd AH\n", "p.txt:1: 'w0rd' is not a word (letters and apostrophes)"},
           Case{"\nlonely\n", "p.txt:2: 'lonely' has no phonemes (WORD PH ON EMES)"},
           Case{"foo F XX\n", "p.txt:1: unknown phoneme 'XX' in 'foo'"},
           Case{"foo F UW3\n", "p.txt:1: unknown phoneme 'UW3' in 'foo'"},
           Case{"foo F1 UW\n", "p.txt:1: stress digit on the consonant 'F1' in 'foo'"},
           Case{"foo F UW\nFOO F AO\n", "p.txt:2: 'foo' is given twice (first on line 1)"},
           Case{"''' AH\n", "p.txt:1: ''''' is not a word"},
       }) {
    const auto t = sp::parse_pronunciations(c.text, "p.txt");
    ASSERT_FALSE(t) << c.text;
    EXPECT_NE(t.error().message.find(c.error), std::string::npos)
        << c.text << " gave: " << t.error().message;
  }
}

TEST(PronunciationFile, AllErrorsOneALine) {
  const auto t = sp::parse_pronunciations("a XX\nb YY\ngood G UH D\n", "p.txt");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("p.txt:1:"), std::string::npos);
  EXPECT_NE(t.error().message.find("\np.txt:2:"), std::string::npos);
}

TEST(PronunciationFile, ControlBytesAreNotEchoed) {
  const auto t = sp::parse_pronunciations(std::string("x\x01y AH\n"), "p.txt");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("'x?y'"), std::string::npos) << t.error().message;
}

TEST(PronunciationFile, MissingFileNamesIt) {
  const auto t = sp::load_pronunciations("/no/such/pron.txt");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("/no/such/pron.txt"), std::string::npos);
}
