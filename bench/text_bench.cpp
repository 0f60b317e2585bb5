// text_bench: the text half of the pipeline. Lexicon load (from memory and from the file), the
// app's load of both data files (mapped and searched in place, against read into the heap;
// and with the whole check `run` makes at start),
// text normalisation, and text → track for a 200-character sentence (target ≤ 200 µs here).
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#include "io/file_io.hpp"
#include "io/mapped_file.hpp"
#include "talkface/core/text/letter_to_sound.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/timing_model.hpp"
#include "talkface/core/text/track.hpp"

namespace {

using namespace talkface::core;

std::vector<std::uint8_t> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::vector<std::uint8_t> bytes(std::size_t(in.tellg()));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  return bytes;
}

const std::string kAssets = TALKFACE_BUILD_ASSETS_DIR;

// 200 characters with numbers, an abbreviation, an acronym, an unknown word and punctuation.
const std::string kSentence =
    "Dr. Smith paid $5.50 for 21 tickets to the kiosk at 10:30, and NASA's new talkface said: "
    "Hello there! Would you like to hear a story about the blorptastic zebras of 1999? Yes, please "
    "tell us it all.";

const Lexicon& lexicon() {
  static const Lexicon lex =
      Lexicon::from_bytes(slurp(kAssets + "/lexicon.bin"), "lexicon.bin").value();
  return lex;
}
const LetterToSound& lts() {
  static const LetterToSound m =
      LetterToSound::from_bytes(slurp(kAssets + "/lts.bin"), "lts.bin").value();
  return m;
}

void BM_LexiconLoadFromMemory(benchmark::State& state) {
  const auto bytes = slurp(kAssets + "/lexicon.bin");
  for (auto _ : state) {
    auto copy = bytes;  // from_bytes adopts its buffer; the copy is part of a real load
    auto lex = Lexicon::from_bytes(std::move(copy), "lexicon.bin");
    benchmark::DoNotOptimize(lex.ok());
  }
  state.counters["bytes"] = double(bytes.size());
}
BENCHMARK(BM_LexiconLoadFromMemory)->Unit(benchmark::kMillisecond);

void BM_LexiconLoadFromFile(benchmark::State& state) {
  for (auto _ : state) {
    auto lex = Lexicon::from_bytes(slurp(kAssets + "/lexicon.bin"), "lexicon.bin");
    benchmark::DoNotOptimize(lex.ok());
  }
}
BENCHMARK(BM_LexiconLoadFromFile)->Unit(benchmark::kMillisecond);

// Loads lexicon.bin and lts.bin once per iteration with `load(path)` (bytes, or a mapping),
// then checks both: `lexicon(bytes)` and `model(bytes)` build the two from what load returned.
template <class Load, class MakeLexicon, class MakeModel>
void load_both(benchmark::State& state, Load load, MakeLexicon lexicon, MakeModel model) {
  for (auto _ : state) {
    auto lex_data = load(kAssets + "/lexicon.bin");
    auto lts_data = load(kAssets + "/lts.bin");
    if (!lex_data || !lts_data) {
      state.SkipWithError("assets missing: build talkface_lexicon and talkface_lts_assets");
      return;
    }
    auto lex = lexicon(lex_data.value());
    auto lts_model = model(lts_data.value());
    if (!lex || !lts_model) {
      state.SkipWithError("data files rejected");
      return;
    }
    benchmark::DoNotOptimize(&lex.value());
    benchmark::DoNotOptimize(&lts_model.value());
  }
}

// What SpeechPipeline::load does: map lexicon.bin and lts.bin, check their headers and small
// tables, search in place (goal: both in 5 ms or less). Every iteration maps afresh, so the page
// faults are counted.
void BM_LoadBothMapped(benchmark::State& state) {
  using talkface::platform::MappedFile;
  load_both(
      state, [](const std::string& path) { return MappedFile::open(path); },
      [](const MappedFile& f) { return Lexicon::view(f.bytes(), "lexicon.bin"); },
      [](const MappedFile& f) { return LetterToSound::view(f.bytes(), "lts.bin"); });
}
BENCHMARK(BM_LoadBothMapped)->Unit(benchmark::kMillisecond);

// What `run` adds at start (SpeechPipeline::verify_data): both files read whole and checked,
// then their pages released.
void BM_LoadAndVerifyBothMapped(benchmark::State& state) {
  using talkface::platform::MappedFile;
  auto verified = [&state](auto made, const MappedFile& f) {
    if (made && !made.value().verify().ok()) state.SkipWithError("data files fail verify()");
    f.release_pages();
    return made;
  };
  load_both(
      state, [](const std::string& path) { return MappedFile::open(path); },
      [&](const MappedFile& f) { return verified(Lexicon::view(f.bytes(), "lexicon.bin"), f); },
      [&](const MappedFile& f) { return verified(LetterToSound::view(f.bytes(), "lts.bin"), f); });
}
BENCHMARK(BM_LoadAndVerifyBothMapped)->Unit(benchmark::kMillisecond);

// The same two files read whole into the heap first (the way before mapping), same checks.
// (Since load checks only headers, this is now the cost of the copy.)
void BM_LoadBothRead(benchmark::State& state) {
  using Bytes = std::vector<std::uint8_t>;
  load_both(
      state, [](const std::string& path) { return talkface::platform::read_file(path); },
      [](Bytes& b) { return Lexicon::from_bytes(std::move(b), "lexicon.bin"); },
      [](Bytes& b) { return LetterToSound::from_bytes(std::move(b), "lts.bin"); });
}
BENCHMARK(BM_LoadBothRead)->Unit(benchmark::kMillisecond);

void BM_LexiconLookup(benchmark::State& state) {
  const Lexicon& lex = lexicon();
  const char* words[] = {"hello", "kiosk", "grandmother", "the", "zebra", "qqqq"};
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(lex.first(words[i++ % 6]).size());
}
BENCHMARK(BM_LexiconLookup);

void BM_Normalize200(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(normalize_text(kSentence).tokens.size());
  state.counters["chars"] = double(kSentence.size());
}
BENCHMARK(BM_Normalize200)->Unit(benchmark::kMicrosecond);

void BM_TextToTrack200(benchmark::State& state) {
  const Lexicon& lex = lexicon();
  const LetterToSound& model = lts();
  std::size_t keys = 0;
  for (auto _ : state) {
    const Track track(time_utterance(phonemize(normalize_text(kSentence), lex, &model)));
    keys = track.keys().size();
    benchmark::DoNotOptimize(keys);
  }
  state.counters["chars"] = double(kSentence.size());
  state.counters["keys"] = double(keys);
}
BENCHMARK(BM_TextToTrack200)->Unit(benchmark::kMicrosecond);

void BM_TextToTrack200KnownWordsOnly(benchmark::State& state) {
  // The same sentence without its one unknown word: shows what letter-to-sound costs.
  std::string s = kSentence;
  s.replace(s.find("blorptastic"), 11, "fantastic");
  const Lexicon& lex = lexicon();
  for (auto _ : state) {
    const Track track(time_utterance(phonemize(normalize_text(s), lex, &lts())));
    benchmark::DoNotOptimize(track.keys().size());
  }
}
BENCHMARK(BM_TextToTrack200KnownWordsOnly)->Unit(benchmark::kMicrosecond);

// One sample of the track per frame, as render and run take it: the paper's pairwise blend
// (Arg 0) against the dominance model over up to 4 keys (Arg 1), over the 200-character
// sentence's track at 60 fps, so every kind of instant (targets, clusters, pauses) is timed.
void BM_TrackSample(benchmark::State& state) {
  const Track track(time_utterance(phonemize(normalize_text(kSentence), lexicon(), &lts())));
  const Coarticulation mode = state.range(0) ? Coarticulation::On : Coarticulation::Off;
  const int frames = int(track.duration() * 60);
  int i = 0;
  for (auto _ : state) {
    const VisemeBlend b = track.sample(double(i) / 60.0, mode);
    benchmark::DoNotOptimize(b);
    i = i + 1 < frames ? i + 1 : 0;
  }
  state.SetLabel(std::string(coarticulation_name(mode)));
}
BENCHMARK(BM_TrackSample)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
