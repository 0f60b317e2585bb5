// align_bench: make-face's alignment on a minute of sound (docs/make-face.md, Alignment): the
// MFCCs of the recording (aubio), and the banded DTW of Flite's slt reading against it. The
// "recording" is Flite's rms reading the same text at 140 words a minute, as in
// flite_alignment_test; the text is 176 words, about a minute of slt at its own pace.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "align/banded_dtw.hpp"
#include "align/mfcc.hpp"
#include "speech_pipeline.hpp"

namespace {

using namespace talkface;
using namespace talkface::platform::align;

constexpr const char* kMinute =
    "Welcome to the science museum, where every exhibit on this floor invites you to touch, "
    "listen and ask questions about what you see around you. The planetarium show starts at "
    "half past two, and the dinosaur hall stays open until six this evening for families. If "
    "you need help finding your way, just type your question here and I will answer it. On the "
    "second floor you will find the history of flight, from the first gliders made of wood and "
    "cloth to the engines that carried people to the moon. Children can build a paper plane and "
    "test it in the wind tunnel, while their parents read about the pilots who crossed the "
    "oceans. The cafe next to the main stairs serves soup, sandwiches and fresh juice until "
    "five. Please keep your ticket with you, since some rooms ask for it at the door. Lockers "
    "for coats and bags are near the entrance, and they take any small coin. We hope you enjoy "
    "your visit, and that you leave with more questions than you brought.";

platform::SpeechAudio read_aloud(const std::string& voice, double wpm) {
  app::SpeechOptions o;
  o.voice = voice;
  auto p = app::SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR, o);
  if (!p) {
    std::fprintf(stderr, "align_bench: %s\n", p.error().message.c_str());
    std::exit(1);
  }
  core::TimingOptions t;
  t.words_per_minute = wpm;
  platform::SpeechAudio all;
  for (const std::string& chunk : app::SpeechPipeline::chunks(kMinute)) {
    const auto s = p.value().speak(chunk, {}, t);
    all.sample_rate = s.audio.sample_rate;
    all.samples.insert(all.samples.end(), s.audio.samples.begin(), s.audio.samples.end());
  }
  return all;
}

struct Sounds {
  platform::SpeechAudio synthetic = read_aloud("slt", 165);
  platform::SpeechAudio recording = read_aloud("rms", 140);
};
const Sounds& sounds() {
  static const Sounds s;
  return s;
}

MfccFeatures mfcc(const platform::SpeechAudio& a, const char* name) {
  auto f = compute_mfcc(a.samples, a.sample_rate, name);
  if (!f) {
    std::fprintf(stderr, "align_bench: %s\n", f.error().message.c_str());
    std::exit(1);
  }
  return std::move(f).value();
}

void BM_MfccOfTheRecording(benchmark::State& state) {
  const auto& r = sounds().recording;
  for (auto _ : state) benchmark::DoNotOptimize(mfcc(r, "recording").values.data());
  state.counters["sound_s"] = r.duration();
}
BENCHMARK(BM_MfccOfTheRecording)->Unit(benchmark::kMillisecond);

void BM_BandedDtw(benchmark::State& state) {
  const auto q = mfcc(sounds().synthetic, "synthetic");
  const auto r = mfcc(sounds().recording, "recording");
  DtwOptions o;
  o.band_frames = std::size_t(state.range(0));
  double cost = 0;
  for (auto _ : state) {
    const auto p = banded_dtw(q, r, o);
    benchmark::DoNotOptimize(p.value().steps.data());
    cost = p.value().mean_cost;
  }
  state.counters["synthetic_s"] = sounds().synthetic.duration();
  state.counters["recording_s"] = sounds().recording.duration();
  state.counters["mean_cost"] = cost;
}
// 1,000 frames is the default band; 200 and the whole reference for comparison.
BENCHMARK(BM_BandedDtw)->Arg(200)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

// Both sounds' MFCCs and the default band's DTW: the alignment as make-face will run it.
void BM_WholeAlignment(benchmark::State& state) {
  for (auto _ : state) {
    const auto q = mfcc(sounds().synthetic, "synthetic");
    const auto r = mfcc(sounds().recording, "recording");
    const auto p = banded_dtw(q, r);
    benchmark::DoNotOptimize(p.value().steps.data());
  }
}
BENCHMARK(BM_WholeAlignment)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
