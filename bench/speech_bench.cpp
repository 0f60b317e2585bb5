// speech_bench: Enter → first sample, as the kiosk's synthesis thread meets it: the text cut
// into chunks (SpeechPipeline::chunks), the first chunk spoken with Flite, timed to the first
// audio piece Flite's streaming hands out (that is when the device can start). A 5-word text and
// a 60-word text of three sentences (issue 15: goal ≤ 80 ms, moonshot ≤ 30 ms). Also each voice's
// own speech rate at duration_stretch 1, which speech_pipeline_flite.cpp's table holds.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "speech_pipeline.hpp"

namespace {

using talkface::app::SpeechPipeline;
using Clock = std::chrono::steady_clock;

constexpr const char* kFiveWords = "Hello, how are you today?";
constexpr const char* kSixtyWords =
    "Welcome to the science museum, where every exhibit on this floor invites you to touch, "
    "listen and ask questions about what you see around you. The planetarium show starts at "
    "half past two, and the dinosaur hall stays open until six this evening for families. If "
    "you need help finding your way, just type your question here and I will answer it.";

const SpeechPipeline& pipeline(const std::string& voice) {
  static std::map<std::string, SpeechPipeline> loaded;
  auto it = loaded.find(voice);
  if (it == loaded.end()) {
    talkface::app::SpeechOptions o;
    o.voice = voice;
    auto p = SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR, o);
    if (!p) {
      std::fprintf(stderr, "speech_bench: %s\n", p.error().message.c_str());
      std::exit(1);
    }
    it = loaded.emplace(voice, std::move(p).value()).first;
  }
  return it->second;
}

// From the text to the first piece of the first chunk's audio; the rest of the chunk is made
// after the timer stops, as it would be while the first piece plays.
void first_sample(benchmark::State& state, const char* text, const std::string& voice) {
  const SpeechPipeline& p = pipeline(voice);
  for (auto _ : state) {
    const auto start = Clock::now();
    Clock::time_point first{};
    const auto chunks = SpeechPipeline::chunks(text);
    p.speak(chunks.front(), {}, {}, [&](const talkface::app::AudioPiece& piece) {
      if (first == Clock::time_point{}) first = Clock::now();
      benchmark::DoNotOptimize(piece.samples.data());
    });
    state.SetIterationTime(std::chrono::duration<double>(first - start).count());
  }
}

// The whole of a text, every chunk, against the seconds of speech it makes (real-time factor).
void whole_text(benchmark::State& state, const char* text, const std::string& voice) {
  const SpeechPipeline& p = pipeline(voice);
  double speech_s = 0;
  std::size_t words = 0;
  for (auto _ : state) {
    speech_s = 0;
    words = 0;
    for (const auto& chunk : SpeechPipeline::chunks(text)) {
      const auto s = p.speak(chunk, {}, {});
      speech_s += s.audio.duration();
      words += s.utterance.words.size();
    }
  }
  state.counters["speech_s"] = speech_s;
  state.counters["wpm_at_165"] = speech_s > 0 ? double(words) * 60.0 / speech_s : 0;
}

}  // namespace

BENCHMARK_CAPTURE(first_sample, slt_5_words, kFiveWords, "slt")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(first_sample, slt_60_words, kSixtyWords, "slt")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(first_sample, kal16_5_words, kFiveWords, "kal16")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(first_sample, kal16_60_words, kSixtyWords, "kal16")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(whole_text, slt_60_words, kSixtyWords, "slt")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(whole_text, awb_60_words, kSixtyWords, "awb")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(whole_text, rms_60_words, kSixtyWords, "rms")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(whole_text, kal16_60_words, kSixtyWords, "kal16")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
