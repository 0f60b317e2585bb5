// The Flite voices: each built-in loads and speaks; streaming hands out the timing before the
// samples and the pieces make the whole; bad names and files fail with their reason.
#include "speech/flite_voice.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace sp = talkface::platform::speech;

namespace {

std::vector<sp::FliteWord> hello_world() {
  return {{"hello", "hh ah0 l ow1", ","}, {"world", "w er1 l d", "."}};
}

}  // namespace

TEST(FliteVoice, EveryBuiltInSpeaks) {
  for (const std::string& name : sp::FliteVoice::builtin_names()) {
    auto v = sp::FliteVoice::load(name);
    ASSERT_TRUE(v) << name << ": " << v.error().message;
    const sp::FliteSpeech s = v.value().synthesize(hello_world(), 1.0);
    EXPECT_EQ(s.audio.sample_rate, 16000) << name;
    ASSERT_FALSE(s.segments.empty()) << name;
    // Ends rise; the audio lasts as long as the segments, to within the trailing silence,
    // which the diphone voice (kal16) cuts short by about 0.1 s.
    double last = 0;
    for (const auto& seg : s.segments) {
      EXPECT_GE(seg.end, last) << name << " " << seg.phone;
      last = seg.end;
    }
    EXPECT_NEAR(s.audio.duration(), s.segments.back().end, 0.15) << name;
    ASSERT_EQ(s.word_ends.size(), 2u);
    EXPECT_GT(s.word_ends[1], s.word_ends[0]) << name;
  }
}

TEST(FliteVoice, TheGivenPhonesAreSaid) {
  auto v = sp::FliteVoice::load("slt");
  ASSERT_TRUE(v);
  // A made-up word with phones Flite's rules would never give it.
  const sp::FliteSpeech s = v.value().synthesize({{"zorgle", "m ow1 p", ""}}, 1.0);
  std::string phones;
  for (const auto& seg : s.segments)
    if (seg.word == 0) phones += seg.phone + " ";
  EXPECT_EQ(phones, "m ow p ");
}

TEST(FliteVoice, StreamingGivesTimingFirstAndPiecesThatMakeTheWhole) {
  auto v = sp::FliteVoice::load("slt");
  ASSERT_TRUE(v);
  std::vector<sp::FliteSegment> timing;
  std::vector<std::int16_t> pieces;
  int calls = 0;
  bool last_seen = false;
  sp::FliteListener l;
  l.on_timing = [&](const sp::FliteSpeech& t) {
    EXPECT_TRUE(pieces.empty());
    timing = t.segments;
  };
  l.on_samples = [&](std::span<const std::int16_t> s, int rate, bool last) {
    EXPECT_EQ(rate, 16000);
    EXPECT_FALSE(last_seen);
    last_seen = last;
    pieces.insert(pieces.end(), s.begin(), s.end());
    ++calls;
  };
  const sp::FliteSpeech s = v.value().synthesize(hello_world(), 1.0, l);
  EXPECT_GE(calls, 1);
  EXPECT_TRUE(last_seen);
  EXPECT_EQ(pieces, s.audio.samples);
  ASSERT_EQ(timing.size(), s.segments.size());
  for (std::size_t i = 0; i < timing.size(); ++i) {
    EXPECT_EQ(timing[i].phone, s.segments[i].phone);
    EXPECT_DOUBLE_EQ(timing[i].end, s.segments[i].end);
  }
}

TEST(FliteVoice, DurationStretchSlowsIt) {
  auto v = sp::FliteVoice::load("slt");
  ASSERT_TRUE(v);
  const double normal = v.value().synthesize(hello_world(), 1.0).segments.back().end;
  const double slow = v.value().synthesize(hello_world(), 1.5).segments.back().end;
  EXPECT_GT(slow, normal * 1.3);
}

TEST(FliteVoice, LexiconKnowsWordsAndRulesTheRest) {
  auto v = sp::FliteVoice::load("slt");
  ASSERT_TRUE(v);
  EXPECT_EQ(v.value().lexicon_phones("hello"), "hh ax0 l ow1");
  EXPECT_FALSE(v.value().lexicon_phones("zorblatt").empty());  // Flite's letter-to-sound rules
  EXPECT_FALSE(v.value().in_lexicon("zorblatt"));
}

TEST(FliteVoice, NoWordsNoSound) {
  auto v = sp::FliteVoice::load("slt");
  ASSERT_TRUE(v);
  const sp::FliteSpeech s = v.value().synthesize({}, 1.0);
  EXPECT_TRUE(s.segments.empty());
  EXPECT_TRUE(s.audio.samples.empty());
}

TEST(FliteVoice, UnknownNameListsTheVoices) {
  const auto v = sp::FliteVoice::load("robot");
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().message,
            "unknown voice 'robot' (built-in voices: slt, awb, rms, kal16; or a path to a "
            ".flitevox file)");
  EXPECT_TRUE(sp::FliteVoice::check_name("kal16").ok());
  EXPECT_TRUE(sp::FliteVoice::check_name("voices/x.flitevox").ok());
  EXPECT_FALSE(sp::FliteVoice::check_name("").ok());
}

TEST(FliteVoice, AFileThatIsNoVoiceFails) {
  const std::string path = testing::TempDir() + "/not_a_voice.flitevox";
  std::ofstream(path) << "not a voice";
  const auto v = sp::FliteVoice::load(path);
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().message, "voice " + path +
                                   ": not a Flite voice file that loads (.flitevox): it does not "
                                   "begin with Flite's header CMU_FLITE_CG_VOXDATA-v2.0");
  std::remove(path.c_str());
}

// flite_voice_load says only "null": the file's own errno is the reason.
TEST(FliteVoice, AMissingFileOrAFolderSaysWhy) {
  const std::string missing = testing::TempDir() + "/no_such_voice.flitevox";
  const auto m = sp::FliteVoice::load(missing);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "voice " + missing + ": cannot read it: No such file or directory");
  const auto d = sp::FliteVoice::load(testing::TempDir());  // a path: it has a '/'
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().message, "voice " + testing::TempDir() + ": cannot read it: Is a directory");
}
