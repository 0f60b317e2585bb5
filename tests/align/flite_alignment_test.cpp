// The alignment on real speech: the same sentences said by Flite's slt at its own pace and by
// rms at 140 words a minute (another voice, another sex, another pace, as a speaker is to slt).
// slt's phone boundaries carried through the path land near rms's own (Flite's times are the
// ground truth), and a script that is not what was said costs clearly more.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "align/banded_dtw.hpp"
#include "align/mfcc.hpp"
#include "align/time_map.hpp"
#include "speech_pipeline.hpp"

using namespace talkface;
using namespace talkface::platform::align;

namespace {

constexpr const char* kScript =
    "The quick brown fox jumps over the lazy dog. Please bring my yellow umbrella back "
    "tomorrow, when the weather is better. Five thick wooden boxes were shipped to the north "
    "of the island.";
constexpr const char* kOtherScript =
    "A museum guide will show you the planets, the oceans and the old steam engines. We open "
    "at nine every morning, and children under twelve come in for free with their parents.";

app::SpokenText say(const std::string& voice, const char* text, double wpm) {
  app::SpeechOptions o;
  o.voice = voice;
  auto p = app::SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR, o);
  EXPECT_TRUE(p.ok()) << p.error().message;
  core::TimingOptions t;
  t.words_per_minute = wpm;
  return p.value().speak(text, {}, t);
}

MfccFeatures features(const app::SpokenText& s, const char* name) {
  auto f = compute_mfcc(s.audio.samples, s.audio.sample_rate, name);
  EXPECT_TRUE(f.ok()) << f.error().message;
  return std::move(f).value();
}

// The phone boundaries: every segment's end but the last (the end of the sound).
std::vector<double> boundaries(const app::SpokenText& s) {
  std::vector<double> b;
  for (std::size_t i = 0; i + 1 < s.voice_segments.size(); ++i)
    b.push_back(s.voice_segments[i].end);
  return b;
}

struct Spoken {
  app::SpokenText slt, rms, slt_other;
  MfccFeatures slt_f, rms_f, slt_other_f;
};

const Spoken& spoken() {
  static const Spoken s = [] {
    Spoken r;
    r.slt = say("slt", kScript, 165);
    r.rms = say("rms", kScript, 140);
    r.slt_other = say("slt", kOtherScript, 165);
    r.slt_f = features(r.slt, "slt");
    r.rms_f = features(r.rms, "rms");
    r.slt_other_f = features(r.slt_other, "slt other");
    return r;
  }();
  return s;
}

}  // namespace

TEST(FliteAlignment, SltsPhonesLandOnRmssPhones) {
  const Spoken& s = spoken();
  // The same words given the same phones: both voices' segments name the same phones.
  ASSERT_EQ(s.slt.voice_segments.size(), s.rms.voice_segments.size());
  for (std::size_t i = 0; i < s.slt.voice_segments.size(); ++i)
    ASSERT_EQ(s.slt.voice_segments[i].phone, s.rms.voice_segments[i].phone) << i;
  // rms at 140 words a minute is the slower reading, as a speaker reading aloud often is.
  EXPECT_GT(s.rms.audio.duration(), 1.05 * s.slt.audio.duration());

  const auto path = banded_dtw(s.slt_f, s.rms_f);
  ASSERT_TRUE(path.ok()) << path.error().message;
  const auto map = TimeMap::from_path(path.value(), s.slt_f, s.rms_f);
  ASSERT_TRUE(map.ok()) << map.error().message;
  const auto mapped = map.value().map(boundaries(s.slt));
  const auto truth = boundaries(s.rms);
  std::vector<double> error_ms;
  for (std::size_t i = 0; i < truth.size(); ++i)
    error_ms.push_back(1000 * std::abs(mapped[i] - truth[i]));
  std::vector<double> sorted = error_ms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double p90 = sorted[sorted.size() * 9 / 10];
  const double worst = sorted.back();
  std::printf(
      "alignment slt -> rms@140: %zu boundaries, %.2f s -> %.2f s, median %.1f ms, "
      "90th %.1f ms, worst %.1f ms, mean cost %.4f\n",
      truth.size(), s.slt.audio.duration(), s.rms.audio.duration(), median, p90, worst,
      path.value().mean_cost);
  RecordProperty("median_ms", int(median));
  RecordProperty("worst_ms", int(worst));
  // Measured 11.7 ms median, 186.9 ms worst (120 boundaries). aeneas-style aligners reach 20-40 ms
  // median on read speech; 40 ms is four frames, and a phone boundary misplaced by that is
  // still inside its phone (a key is picked at a phone's middle). The worst case is a pause's
  // edge, where silence matches silence anywhere: 250 ms keeps a boundary in its word.
  EXPECT_LE(median, 40.0);
  EXPECT_LE(worst, 250.0);
}

// A recording as make-face gets one: the speaker sits still for 1.5 s before reading and 1 s
// after, and the room's hiss (seeded noise some 40 dB under the voice) runs under all of it.
TEST(FliteAlignment, ARecordingWithAStillStartAndRoomNoise) {
  const Spoken& s = spoken();
  const int rate = s.rms.audio.sample_rate;
  const double lead_s = 1.5;
  std::vector<std::int16_t> rec(std::size_t(lead_s * rate), 0);
  rec.insert(rec.end(), s.rms.audio.samples.begin(), s.rms.audio.samples.end());
  rec.resize(rec.size() + std::size_t(rate), 0);
  std::mt19937 rng(18);
  std::normal_distribution<double> hiss(0, 30);
  for (std::int16_t& x : rec)
    x = std::int16_t(std::clamp(std::lround(x + hiss(rng)), -32768L, 32767L));
  const auto rec_f = compute_mfcc(rec, rate, "recording");
  ASSERT_TRUE(rec_f.ok()) << rec_f.error().message;
  const auto path = banded_dtw(s.slt_f, rec_f.value());
  ASSERT_TRUE(path.ok()) << path.error().message;
  const auto map = TimeMap::from_path(path.value(), s.slt_f, rec_f.value());
  ASSERT_TRUE(map.ok()) << map.error().message;
  const auto mapped = map.value().map(boundaries(s.slt));
  const auto truth = boundaries(s.rms);
  std::vector<double> error_ms;
  for (std::size_t i = 0; i < truth.size(); ++i)
    error_ms.push_back(1000 * std::abs(mapped[i] - (truth[i] + lead_s)));
  std::sort(error_ms.begin(), error_ms.end());
  const double median = error_ms[error_ms.size() / 2], worst = error_ms.back();
  std::printf(
      "alignment slt -> rms@140 after 1.5 s of hiss: median %.1f ms, worst %.1f ms, "
      "mean cost %.4f\n",
      median, worst, path.value().mean_cost);
  // Measured 11.1 ms median, 186.9 ms worst: the bounds of the clean case hold.
  EXPECT_LE(median, 40.0);
  EXPECT_LE(worst, 250.0);
}

TEST(FliteAlignment, AScriptThatWasNotSaidCostsClearlyMore) {
  const Spoken& s = spoken();
  const auto match = banded_dtw(s.slt_f, s.rms_f);
  const auto mismatch = banded_dtw(s.slt_other_f, s.rms_f);
  ASSERT_TRUE(match.ok() && mismatch.ok());
  std::printf("mean cost: matching script %.4f, other script %.4f (ratio %.2f)\n",
              match.value().mean_cost, mismatch.value().mean_cost,
              mismatch.value().mean_cost / match.value().mean_cost);
  // Measured 0.228 against 0.330 (ratio 1.45): a 30 % margin is what make-face's "the script
  // does not match" error can rely on between two voices this different.
  EXPECT_GT(mismatch.value().mean_cost, 1.3 * match.value().mean_cost);
}

TEST(FliteAlignment, TooLittleSoundIsRefused) {
  const Spoken& s = spoken();
  const std::vector<std::int16_t> few(s.rms.audio.samples.begin(),
                                      s.rms.audio.samples.begin() + 200);
  const auto f = compute_mfcc(few, s.rms.audio.sample_rate, "recording.mp4");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().message,
            "recording.mp4: the sound is 200 samples, shorter than one MFCC frame (480 samples)");
}
