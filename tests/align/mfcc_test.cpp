// MFCCs through aubio: the refusals (a table), the frame grid, and loudness reaching c0 only.
#include "align/mfcc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using talkface::platform::align::compute_mfcc;
using talkface::platform::align::MfccOptions;

namespace {

std::vector<std::int16_t> tone(double hz, double seconds, double amplitude, int rate = 16000) {
  std::vector<std::int16_t> s(std::size_t(seconds * rate));
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = std::int16_t(amplitude * 32767 * std::sin(2 * std::numbers::pi * hz * double(i) / rate));
  return s;
}

struct Refusal {
  const char* what;
  std::size_t samples;
  int rate;
  MfccOptions options;
  const char* message;
};

}  // namespace

TEST(Mfcc, RefusesWhatItCannotMeasure) {
  MfccOptions hop_over_window;
  hop_over_window.hop_s = 0.05;
  MfccOptions one_coefficient;
  one_coefficient.coefficients = 1;
  const Refusal table[] = {
      {"empty", 0, 16000, {}, "rec.wav: the sound is empty (no samples)"},
      {"shorter than one frame",
       300,
       16000,
       {},
       "rec.wav: the sound is 300 samples, shorter than one MFCC frame (480 samples)"},
      {"just under the first frame", 479, 16000, {}, "shorter than one MFCC frame"},
      {"8 kHz", 16000, 8000, {}, "rec.wav: sample rate 8000 Hz: MFCCs need 16000 to 192000 Hz"},
      {"no rate", 16000, 0, {}, "sample rate 0 Hz"},
      {"hop over window", 16000, 16000, hop_over_window, "0 < hop <= window"},
      {"one coefficient", 16000, 16000, one_coefficient, "2 <= coefficients <= filters"},
  };
  for (const Refusal& r : table) {
    const std::vector<std::int16_t> s(r.samples, 100);
    const auto f = compute_mfcc(s, r.rate, "rec.wav", r.options);
    ASSERT_FALSE(f.ok()) << r.what;
    EXPECT_NE(f.error().message.find(r.message), std::string::npos)
        << r.what << ": " << f.error().message;
  }
}

TEST(Mfcc, FramesEveryHopInsideTheSound) {
  // 25 ms = 400 samples, 10 ms = 160: frame 0 ends at sample 480 (the first whole window on the
  // hop grid), then one frame a hop.
  const auto s = tone(440, 1.0, 0.3);
  const auto f = compute_mfcc(s, 16000, "tone");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f.value().window, 400u);
  EXPECT_EQ(f.value().hop, 160u);
  EXPECT_EQ(f.value().coefficients, 13u);
  EXPECT_EQ(f.value().frames(), 16000u / 160 - 2);
  EXPECT_DOUBLE_EQ(f.value().frame_time(0), (480 - 200) / 16000.0);
  EXPECT_DOUBLE_EQ(f.value().frame_time(10) - f.value().frame_time(0), 0.1);
  EXPECT_DOUBLE_EQ(f.value().duration_s(), 1.0);
  // The shortest sound that makes a frame makes exactly one.
  const auto one = compute_mfcc(std::vector<std::int16_t>(480, 1000), 16000, "short");
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_EQ(one.value().frames(), 1u);
  // 48 kHz: the same times in three times the samples.
  const auto hi = compute_mfcc(tone(440, 1.0, 0.3, 48000), 48000, "tone48");
  ASSERT_TRUE(hi.ok()) << hi.error().message;
  EXPECT_EQ(hi.value().hop, 480u);
  EXPECT_DOUBLE_EQ(hi.value().hop_s(), 0.01);
}

TEST(Mfcc, LoudnessMovesOnlyC0AndTheSpectrumMovesTheRest) {
  // White noise has energy in every band (a pure tone would leave bands to the int16 rounding
  // noise, which does not grow with the tone): four times louder raises every band's log alike.
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> noise(8000);
  for (double& x : noise) x = g(rng);
  const auto scaled = [&](double a, double tone_hz) {
    std::vector<std::int16_t> s(noise.size());
    for (std::size_t i = 0; i < s.size(); ++i)
      s[i] = std::int16_t(std::lround(
          1000 * a *
          (noise[i] + 4 * std::sin(2 * std::numbers::pi * tone_hz * double(i) / 16000))));
    return s;
  };
  const auto quiet = compute_mfcc(scaled(1, 0), 16000, "quiet");
  const auto loud = compute_mfcc(scaled(4, 0), 16000, "loud");
  const auto toned = compute_mfcc(scaled(1, 1000), 16000, "toned");
  ASSERT_TRUE(quiet.ok() && loud.ok() && toned.ok());
  const std::size_t k = 20;  // a frame well inside
  const auto q = quiet.value().frame(k), l = loud.value().frame(k), t = toned.value().frame(k);
  // The DCT puts a constant added to every band's log into c0 alone.
  EXPECT_GT(l[0] - q[0], 1.0f);
  double loud_rest = 0, tone_rest = 0;
  for (std::size_t c = 1; c < q.size(); ++c) {
    loud_rest += std::abs(l[c] - q[c]);
    tone_rest += std::abs(t[c] - q[c]);
  }
  EXPECT_LT(loud_rest, 0.01 * tone_rest) << loud_rest << " vs " << tone_rest;
}

TEST(Mfcc, DigitalSilenceAndQuietHissGiveTheSameFloorFrames) {
  // A tone at half scale, then 0.3 s of zeros (Flite's pauses), then 0.3 s of hiss 70 dB under
  // the tone (a quiet room): both pauses are floored 60 dB under the peak, into one frame.
  std::vector<std::int16_t> s = tone(500, 0.3, 0.5);
  s.resize(s.size() + 4800, 0);
  std::mt19937 rng(3);
  std::normal_distribution<double> hiss(0, 5);
  for (int i = 0; i < 4800; ++i) s.push_back(std::int16_t(std::lround(hiss(rng))));
  const auto f = compute_mfcc(s, 16000, "pauses");
  ASSERT_TRUE(f.ok()) << f.error().message;
  const auto zeros = f.value().frame(45), room = f.value().frame(75);
  for (std::size_t c = 0; c < zeros.size(); ++c) EXPECT_NEAR(zeros[c], room[c], 1e-4) << c;
  // The tone's frames are not the floor's (its bands stand 3 decades above it).
  EXPECT_GT(f.value().frame(10)[0] - zeros[0], 1.0f);
}
