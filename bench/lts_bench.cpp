/// lts_bench: letter-to-sound decoding time per word, on the held-out words (the words a model
/// has not seen, as unknown words at run time are) with lts-eval.bin, and on a few long words
/// with the shipped lts.bin. Needs the talkface_lts_assets target built.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "talkface/core/text/letter_to_sound.hpp"

namespace {

using talkface::core::LetterToSound;

const std::string kAssets = TALKFACE_BUILD_ASSETS_DIR;

const LetterToSound* load(const std::string& file) {
  std::ifstream f(kAssets + "/" + file, std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  auto r = LetterToSound::from_bytes(std::move(bytes), file);
  if (!r.ok()) {
    std::fprintf(stderr, "lts_bench: %s\n", r.error().message.c_str());
    return nullptr;
  }
  return new LetterToSound(std::move(r).value());  // lives for the whole run
}

std::vector<std::string> heldout_words() {
  std::ifstream in(kAssets + "/lts-heldout.txt");
  std::vector<std::string> words;
  std::string line;
  while (std::getline(in, line)) {
    std::string w = line.substr(0, line.find(' '));
    if (words.empty() || words.back() != w) words.push_back(w);
  }
  return words;
}

void BM_PronounceHeldout(benchmark::State& state) {
  static const LetterToSound* lts = load("lts-eval.bin");
  static const std::vector<std::string> words = heldout_words();
  if (!lts || words.empty()) {
    state.SkipWithError("assets missing: build talkface_lts_assets");
    return;
  }
  std::size_t i = 0, phones = 0, letters = 0;
  for (auto _ : state) {
    const std::string& w = words[i++ % words.size()];
    auto p = lts->pronounce(w);
    phones += p.size();
    letters += w.size();
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["letters/word"] =
      benchmark::Counter(static_cast<double>(letters) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_PronounceHeldout)->Unit(benchmark::kMicrosecond);

void BM_PronounceLong(benchmark::State& state) {
  static const LetterToSound* lts = load("lts.bin");
  if (!lts) {
    state.SkipWithError("assets missing: build talkface_lts_assets");
    return;
  }
  const std::vector<std::string> words{"antidisestablishmentarianism", "floccinaucinihilipilification",
                                       "supercalifragilisticexpialidocious"};
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(lts->pronounce(words[i++ % words.size()]).data());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_PronounceLong)->Unit(benchmark::kMicrosecond);

void BM_Load(benchmark::State& state) {
  std::ifstream f(kAssets + "/lts.bin", std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  for (auto _ : state) {
    auto r = LetterToSound::from_bytes(bytes, "lts.bin");
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(&r.value());
  }
}
BENCHMARK(BM_Load)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
