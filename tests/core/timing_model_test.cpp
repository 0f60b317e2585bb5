#include "talkface/core/text/timing_model.hpp"

#include <gtest/gtest.h>

#include "talkface/core/text/track.hpp"

namespace talkface::core {
namespace {

// Builds normalised text by hand so that these tests need neither the normaliser nor files.
NormalizedText words(std::initializer_list<const char*> list) {
  NormalizedText t;
  for (const char* w : list) {
    TextToken tok;
    if (std::string_view(w) == "," || std::string_view(w) == ".") {
      tok.kind = TextToken::Kind::Pause;
      tok.pause = std::string_view(w) == "," ? PauseKind::Short : PauseKind::Long;
    } else {
      tok.text = w;
    }
    t.tokens.push_back(tok);
  }
  return t;
}

const Lexicon& small_lexicon() {
  using P = Phoneme;
  static const Lexicon lex =
      Lexicon::from_bytes(Lexicon::compile({{"hello", {{P::HH, P::AH, P::L, P::OW}}},
                                            {"world", {{P::W, P::ER, P::L, P::D}}},
                                            {"cat", {{P::K, P::AE, P::T}}},
                                            {"cab", {{P::K, P::AE, P::B}}},
                                            {"calves", {{P::K, P::AE, P::V, P::Z}}},
                                            {"the", {{P::DH, P::AH}}}}),
                          "test")
          .value();
  return lex;
}

TimedUtterance timed(const NormalizedText& t, double wpm = 165) {
  TimingOptions o;
  o.words_per_minute = wpm;
  return time_utterance(phonemize(t, small_lexicon(), nullptr), o);
}

TEST(TimingModelTest, SegmentsAreContiguousAndIncreasing) {
  const auto t = timed(words({"hello", ",", "the", "world", "."}));
  ASSERT_FALSE(t.segments.empty());
  double at = t.segments.front().start;
  EXPECT_DOUBLE_EQ(at, TimingOptions{}.lead_in);
  for (const auto& s : t.segments) {
    EXPECT_DOUBLE_EQ(s.start, at);
    EXPECT_GT(s.end, s.start);
    at = s.end;
  }
  EXPECT_NEAR(t.duration, at + TimingOptions{}.tail, 1e-12);
}

TEST(TimingModelTest, PausesWherePunctuationIs) {
  const auto t = timed(words({"hello", ",", "world", ".", "hello"}));
  std::vector<double> pauses;
  for (const auto& s : t.segments)
    if (s.kind == TimedSegment::Kind::Pause) pauses.push_back(s.end - s.start);
  ASSERT_EQ(pauses.size(), 2u);
  EXPECT_GT(pauses[1], pauses[0]) << "a full stop pauses longer than a comma";
  // Phonemes of "hello" (4), a pause, "world" (4), a pause, "hello" (4).
  ASSERT_EQ(t.segments.size(), 14u);
  EXPECT_EQ(t.segments[4].kind, TimedSegment::Kind::Pause);
  EXPECT_EQ(t.segments[9].kind, TimedSegment::Kind::Pause);
}

TEST(TimingModelTest, DurationScalesWithRate) {
  const auto text = words({"hello", "world", ",", "the", "cat"});
  TimingOptions o;
  const auto slow = timed(text, 100), fast = timed(text, 200);
  const double speech_slow = slow.duration - o.lead_in - o.tail;
  const double speech_fast = fast.duration - o.lead_in - o.tail;
  EXPECT_NEAR(speech_slow / speech_fast, 2.0, 1e-9);
}

TEST(TimingModelTest, KlattRulesShapeVowels) {
  auto vowel_ms = [](const char* word) {
    const auto t = timed(words({word}));
    for (const auto& s : t.segments)
      if (s.kind == TimedSegment::Kind::Phoneme && is_vowel(s.phoneme)) return (s.end - s.start) * 1000;
    return 0.0;
  };
  // Post-vocalic voicing: a vowel is shorter before a voiceless stop than before a voiced one,
  // longest before a voiced fricative (Klatt's rule 9).
  EXPECT_LT(vowel_ms("cat"), vowel_ms("cab"));
  EXPECT_LT(vowel_ms("cab"), vowel_ms("calves"));
  // Phrase-final lengthening: the same vowel is longer before a pause than inside a phrase.
  // Klatt's rules stretch only its compressible part (inherent minus minimum), by 1.4 / 0.6
  // before the post-vocalic rule, so the whole vowel grows by about 40 % here.
  const auto t = timed(words({"cat", "cat"}));
  const double first = t.segments[1].end - t.segments[1].start;
  const double last = t.segments[4].end - t.segments[4].start;
  EXPECT_GT(last, first * 1.3);
}

TEST(TimingModelTest, EmptyTextIsRestOnly) {
  const auto t = timed(words({}));
  EXPECT_TRUE(t.segments.empty());
  const Track track(t);
  ASSERT_EQ(track.cues().size(), 1u);
  EXPECT_EQ(track.cues()[0].viseme, Viseme::CM);
  for (const auto& k : track.keys()) EXPECT_EQ(k.viseme, Viseme::CM);
  const auto only_pauses = timed(words({",", "."}));
  for (const auto& s : only_pauses.segments) EXPECT_EQ(s.kind, TimedSegment::Kind::Pause);
}

TEST(TrackTest, StartsAndEndsAtRestWithIncreasingKeys) {
  const Track track(timed(words({"hello", ",", "world", "."})));
  ASSERT_GE(track.keys().size(), 4u);
  EXPECT_EQ(track.keys().front().viseme, Viseme::CM);
  EXPECT_EQ(track.keys().back().viseme, Viseme::CM);
  EXPECT_DOUBLE_EQ(track.keys().front().time, 0.0);
  EXPECT_DOUBLE_EQ(track.keys().back().time, track.duration());
  for (std::size_t i = 1; i < track.keys().size(); ++i)
    EXPECT_GE(track.keys()[i].time, track.keys()[i - 1].time);
  // Cues tile [0, duration] with no gap.
  double at = 0;
  for (const auto& c : track.cues()) {
    EXPECT_DOUBLE_EQ(c.start, at);
    at = c.end;
  }
  EXPECT_DOUBLE_EQ(at, track.duration());
}

TEST(TrackTest, SampleHitsEveryTargetExactly) {
  const Track track(timed(words({"hello", "world"})));
  for (std::size_t i = 1; i + 1 < track.keys().size(); ++i) {
    const auto& k = track.keys()[i];
    const TrackSample s = track.sample(k.time);
    // At a key's time the face shows that key: either as A with c = 0, or as B with c = 1.
    const bool shows = (s.a == k.viseme && s.c == 0.f) || (s.b == k.viseme && s.c == 1.f);
    EXPECT_TRUE(shows) << "key " << i << " " << viseme_name(k.viseme);
  }
  const TrackSample end = track.sample(track.duration() + 5);
  EXPECT_EQ(end.a, Viseme::CM);
  EXPECT_EQ(end.c, 0.f);
}

TEST(TrackTest, SampleMovesSmoothlyBetweenTargets) {
  const Track track(timed(words({"hello"})));
  const auto& keys = track.keys();
  // Between HH's target and AH's target, c rises monotonically from 0 to 1.
  std::size_t i = 2;
  ASSERT_LT(i + 1, keys.size());
  float last = -1;
  for (int k = 0; k <= 20; ++k) {
    const double t = keys[i].time + (keys[i + 1].time - keys[i].time) * (k / 20.0) * 0.999;
    const TrackSample s = track.sample(t);
    EXPECT_EQ(s.a, keys[i].viseme);
    EXPECT_EQ(s.b, keys[i + 1].viseme);
    EXPECT_GE(s.c, last);
    last = s.c;
  }
}

}  // namespace
}  // namespace talkface::core
