// The app's speech pipeline with the Flite engine: the track is timed by Flite's segments, one
// pronunciation per word with its source, chunks for the kiosk, streaming pieces, volume.
#include "speech_pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "speech/flite_phones.hpp"

using namespace talkface;
using app::SpeechPipeline;

namespace {

SpeechPipeline load(app::SpeechOptions o = {}) {
  auto p = SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR, o);
  if (!p) ADD_FAILURE() << p.error().message;
  return std::move(p).value();
}

app::SpokenText say(const SpeechPipeline& p, std::string_view text, double wpm = 165) {
  core::TimingOptions t;
  t.words_per_minute = wpm;
  return p.speak(text, {}, t);
}

}  // namespace

TEST(SpeechPipeline, CueEndsAreFlitesSegmentEnds) {
  const auto p = load();
  const auto s = say(p, "Hello, world. The quick brown fox jumps over the lazy dog!");
  const auto& cues = s.track.cues();
  const auto& segs = s.voice_segments;
  // One cue per segment: the leading silence is the lead-in cue, the trailing one the tail.
  ASSERT_EQ(cues.size(), segs.size());
  for (std::size_t i = 0; i < cues.size(); ++i) {
    EXPECT_DOUBLE_EQ(cues[i].end, segs[i].end) << i << " " << segs[i].phone;
    const auto m = platform::speech::map_flite_phone(segs[i].phone);
    ASSERT_TRUE(m) << segs[i].phone;
    if (m->rest) {
      EXPECT_FALSE(cues[i].phoneme) << i;
    } else {
      ASSERT_TRUE(cues[i].phoneme) << i;
      EXPECT_EQ(*cues[i].phoneme, m->phoneme) << i;
      EXPECT_EQ(cues[i].word, segs[i].word) << i;
    }
  }
  EXPECT_DOUBLE_EQ(s.track.duration(), segs.back().end);
  EXPECT_EQ(s.audio.sample_rate, 16000);
  EXPECT_NEAR(s.audio.duration(), s.track.duration(), 0.05);
}

TEST(SpeechPipeline, EachWordSaysWhereItsPronunciationCameFrom) {
  const auto p = load();
  const auto s = say(p, "Hello XYZ zorblatt");
  ASSERT_EQ(s.utterance.words.size(), 3u);
  EXPECT_EQ(s.utterance.words[0].source, core::PronunciationSource::VoiceLexicon);
  EXPECT_EQ(s.utterance.words[1].source, core::PronunciationSource::Spelled);
  EXPECT_EQ(s.utterance.words[2].source, core::PronunciationSource::LetterToSound);
  // What the phonemes say is what the voice said.
  std::vector<core::Phoneme> said;
  for (const auto& c : s.track.cues())
    if (c.word == 2 && c.phoneme) said.push_back(*c.phoneme);
  EXPECT_EQ(said, s.utterance.words[2].phonemes);
}

// A dictionary word Flite's lexicon lacks goes to Flite's rules only where they agree with the
// dictionary: "don't" and the spelled "u's" of "GPUs" are the dictionary's, and the voice says
// them so.
TEST(SpeechPipeline, DictionaryWordsFlitesRulesGetWrongKeepTheDictionarys) {
  const auto p = load();
  const auto s = say(p, "Don't buy GPUs");
  ASSERT_EQ(s.utterance.words.size(), 5u);  // don't buy g p u's
  using P = core::Phoneme;
  EXPECT_EQ(s.utterance.words[0].phonemes, (std::vector<P>{P::D, P::OW, P::N, P::T}));
  EXPECT_EQ(s.utterance.words[0].source, core::PronunciationSource::Dictionary);
  EXPECT_EQ(s.utterance.words[4].phonemes, (std::vector<P>{P::Y, P::UW, P::Z}));
  std::vector<P> said;
  for (const auto& c : s.track.cues())
    if (c.word == 0 && c.phoneme) said.push_back(*c.phoneme);
  EXPECT_EQ(said, s.utterance.words[0].phonemes);
}

TEST(SpeechPipeline, UserPronunciationsOverrideBothEngines) {
  const std::string path = testing::TempDir() + "/pron.txt";
  std::ofstream(path) << "hello M AA1 P\n";
  app::SpeechOptions o;
  o.pronunciations = path;
  for (auto engine : {app::SpeechEngine::Flite, app::SpeechEngine::None}) {
    o.engine = engine;
    const auto p = load(o);
    const auto s = say(p, "hello");
    ASSERT_EQ(s.utterance.words.size(), 1u);
    EXPECT_EQ(s.utterance.words[0].source, core::PronunciationSource::User);
    std::vector<core::Phoneme> said;
    for (const auto& c : s.track.cues())
      if (c.phoneme) said.push_back(*c.phoneme);
    EXPECT_EQ(said,
              (std::vector<core::Phoneme>{core::Phoneme::M, core::Phoneme::AA, core::Phoneme::P}));
  }
}

TEST(SpeechPipeline, NoneIsSilentWithKlattTiming) {
  app::SpeechOptions o;
  o.engine = app::SpeechEngine::None;
  const auto p = load(o);
  const auto s = say(p, "Hello world.");
  EXPECT_TRUE(s.audio.samples.empty());
  EXPECT_EQ(s.audio.sample_rate, 0);
  EXPECT_TRUE(s.voice_segments.empty());
  EXPECT_GT(s.track.duration(), 0.5);
}

TEST(SpeechPipeline, WpmMapsOntoDurationStretch) {
  const auto p = load();
  const double normal = say(p, "one two three four five six", 165).track.duration();
  const double slow = say(p, "one two three four five six", 110).track.duration();
  EXPECT_GT(slow, normal * 1.3);
}

// Flite's clustergen voices excite unvoiced sounds with random noise, so two syntheses differ
// sample by sample: the volume is compared as the ratio of the RMS levels.
TEST(SpeechPipeline, VolumeScalesTheSamples) {
  const auto rms = [](const std::vector<std::int16_t>& v) {
    double sum = 0;
    for (std::int16_t x : v) sum += double(x) * x;
    return v.empty() ? 0.0 : std::sqrt(sum / double(v.size()));
  };
  const auto loud = say(load(), "hello there, how are you");
  app::SpeechOptions o;
  o.volume = 50;
  const auto half = say(load(o), "hello there, how are you");
  o.volume = 0;
  const auto mute = say(load(o), "hello there, how are you");
  ASSERT_GT(rms(loud.audio.samples), 100.0);
  EXPECT_NEAR(rms(half.audio.samples) / rms(loud.audio.samples), 0.5, 0.05);
  EXPECT_EQ(rms(mute.audio.samples), 0.0);
  EXPECT_FALSE(mute.audio.samples.empty());
}

// A live set (the control socket's): one call in another voice and volume, as a pipeline
// loaded with them would say it, and the next call in the pipeline's own again.
TEST(SpeechPipeline, VoicingOverridesVoiceAndVolumeForOneCall) {
  const auto p = load();
  app::SpeechOptions o;
  o.voice = "awb";
  o.volume = 50;
  const auto awb_half = say(load(o), "hello there, how are you");
  auto awb = platform::speech::FliteVoice::load("awb");
  ASSERT_TRUE(awb.ok()) << awb.error().message;
  core::TimingOptions t;
  const auto live = p.speak("hello there, how are you", {}, t, {}, {&awb.value(), 50});
  // The voice's own timing is deterministic (its noise is not: see above).
  ASSERT_EQ(live.audio.samples.size(), awb_half.audio.samples.size());
  EXPECT_EQ(live.voice_segments.size(), awb_half.voice_segments.size());
  EXPECT_DOUBLE_EQ(live.track.duration(), awb_half.track.duration());
  const auto own = say(p, "hello there, how are you");
  EXPECT_NE(own.audio.samples.size(), live.audio.samples.size());
  EXPECT_DOUBLE_EQ(own.track.duration(), say(load(), "hello there, how are you").track.duration());
}

TEST(SpeechPipeline, PiecesComeWithTheTrackAndMakeTheAudio) {
  const auto p = load();
  std::vector<std::int16_t> got;
  std::size_t expect_first = 0;
  double track_duration = -1;
  bool last = false;
  const auto s =
      p.speak("Streaming hands the sound out early.", {}, {}, [&](const app::AudioPiece& piece) {
        EXPECT_EQ(piece.first_sample, expect_first);
        EXPECT_FALSE(last);
        expect_first += piece.samples.size();
        got.insert(got.end(), piece.samples.begin(), piece.samples.end());
        last = piece.last;
        track_duration = piece.track.duration();
      });
  EXPECT_TRUE(last);
  EXPECT_EQ(got, s.audio.samples);
  EXPECT_DOUBLE_EQ(track_duration, s.track.duration());
}

TEST(SpeechPipeline, OddTextIsRestNeverACrash) {
  const auto p = load();
  for (const std::string& text :
       {std::string(), std::string("?!... ,,;"), std::string("\x01\x02"), std::string(5000, 'a')}) {
    const auto s = say(p, text);
    EXPECT_GE(s.track.duration(), 0.0);
    EXPECT_FALSE(s.track.cues().empty());
  }
}

TEST(SpeechChunks, SentencesAndClausesOfAtMostTwelveWords) {
  const auto c = SpeechPipeline::chunks(
      "Hello there. This sentence is long enough that it has to be split, because it runs on "
      "and on past twelve words; it has clauses. Short!");
  // Clauses are joined while they fit: 8 + 3 words make one chunk.
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0], "hello there.");
  EXPECT_EQ(c[1], "this sentence is long enough that it has to be split.");
  EXPECT_EQ(c[2], "because it runs on and on past twelve words, it has clauses.");
  EXPECT_EQ(c[3], "short.");
}

TEST(SpeechChunks, AClauseWithoutMarksIsCutEvenly) {
  std::string text;
  for (int i = 0; i < 30; ++i) text += "word ";
  const auto c = SpeechPipeline::chunks(text);
  ASSERT_EQ(c.size(), 3u);  // 30 words: 10 + 10 + 10, not 12 + 12 + 6
  for (const auto& chunk : c) EXPECT_EQ(std::count(chunk.begin(), chunk.end(), ' '), 9) << chunk;
}

TEST(SpeechChunks, ChunksNormaliseToTheSameWords) {
  const std::string text =
      "Dr. Smith paid $5 for NASA tech at 10:30, then XYZ said 21st-century things; "
      "it's 72% done. Don't stop!";
  std::vector<std::string> whole;
  for (const auto& t : core::normalize_text(text).tokens)
    if (t.kind == core::TextToken::Kind::Word) whole.push_back(t.text + (t.all_caps ? "^" : ""));
  std::vector<std::string> joined;
  for (const auto& chunk : SpeechPipeline::chunks(text))
    for (const auto& t : core::normalize_text(chunk).tokens)
      if (t.kind == core::TextToken::Kind::Word) joined.push_back(t.text + (t.all_caps ? "^" : ""));
  EXPECT_EQ(joined, whole);
}

TEST(SpeechChunks, NothingToSayGivesNoChunks) {
  EXPECT_TRUE(SpeechPipeline::chunks("").empty());
  EXPECT_TRUE(SpeechPipeline::chunks("?!... ,,;").empty());
}
