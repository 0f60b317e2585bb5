/// talkface-lts-train: trains the letter-to-sound model (graphone n-gram) from CMUdict.
///
///   talkface-lts-train --dict cmudict-en-us.dict --out lts.bin
///   talkface-lts-train --dict cmudict-en-us.dict --out lts-eval.bin
///                      --exclude-heldout --heldout-out lts-heldout.txt
///
/// --exclude-heldout leaves out the 5% held-out words (dictionary.hpp: is_heldout) and writes
/// them with every reference pronunciation, one "word PH PH ..." line per pronunciation.

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "dictionary.hpp"
#include "graphone_aligner.hpp"
#include "kneser_ney.hpp"
#include "model_writer.hpp"
#include "talkface/core/text/phoneme.hpp"

namespace talkface::lts_train {
namespace {

struct Options {
  std::string dict, out, heldout_out;
  bool exclude_heldout = false;
  bool variants = true;  ///< train on every pronunciation, not only the first
  bool reverse = false;  ///< model the graphone sequences right to left (for rescoring)
  AlignerOptions align;
  NgramOptions ngram;

};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "talkface-lts-train: %s\n"
               "usage: talkface-lts-train --dict FILE --out FILE [--exclude-heldout --heldout-out FILE]\n"
               "       [--order N] [--min-count K:C,...] [--iterations N] [--threads N]\n"
               "       [--penalty P] [--two-two] [--first-only] [--reverse]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  // Defaults chosen on the held-out split (docs/letter-to-sound.md): a 7-gram, unpruned,
  // trained on every pronunciation, with chunks of two letters or phones discouraged in EM.
  o.ngram.order = 7;
  o.align.multi_penalty = 0.4;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--dict") o.dict = next();
    else if (a == "--out") o.out = next();
    else if (a == "--heldout-out") o.heldout_out = next();
    else if (a == "--exclude-heldout") o.exclude_heldout = true;
    else if (a == "--first-only") o.variants = false;
    else if (a == "--reverse") o.reverse = true;
    else if (a == "--two-two") o.align.allow_two_two = true;
    else if (a == "--order") o.ngram.order = std::stoi(next());
    else if (a == "--iterations") o.align.iterations = std::stoi(next());
    else if (a == "--threads") o.align.threads = std::stoi(next());
    else if (a == "--penalty") o.align.multi_penalty = std::stod(next());
    else if (a == "--min-count") {
      o.ngram.min_count.assign(1, 0);
      std::string spec = next();
      for (std::size_t p = 0; p < spec.size();) {
        std::size_t comma = spec.find(',', p);
        std::string item = spec.substr(p, comma == std::string::npos ? std::string::npos : comma - p);
        std::size_t colon = item.find(':');
        if (colon == std::string::npos) usage("--min-count wants K:C pairs");
        std::size_t k = std::stoul(item.substr(0, colon));
        if (o.ngram.min_count.size() <= k) o.ngram.min_count.resize(k + 1, 1);
        o.ngram.min_count[k] = static_cast<std::uint32_t>(std::stoul(item.substr(colon + 1)));
        p = comma == std::string::npos ? spec.size() : comma + 1;
      }
    } else usage(("unknown argument " + a).c_str());
  }
  if (o.dict.empty() || o.out.empty()) usage("--dict and --out are required");
  if (o.exclude_heldout && o.heldout_out.empty()) usage("--exclude-heldout needs --heldout-out");
  return o;
}

void write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error(path + ": cannot write");
}

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto words = read_dictionary(o.dict);
  std::vector<TrainingPair> pairs;
  std::size_t held = 0;
  std::string heldout_text;
  for (const DictWord& w : words) {
    if (o.exclude_heldout && is_heldout(w.spelling)) {
      ++held;
      for (const auto& pron : w.pronunciations) {
        heldout_text += w.spelling;
        for (std::uint8_t p : pron) {
          heldout_text += ' ';
          heldout_text += core::phoneme_name(static_cast<core::Phoneme>(p - 1));
        }
        heldout_text += '\n';
      }
      continue;
    }
    for (const auto& pron : w.pronunciations) {
      pairs.push_back({&w.letters, &pron});
      if (!o.variants) break;
    }
  }
  std::fprintf(stderr, "lts_train: %zu words, %zu held out, %zu training pairs\n", words.size(), held,
               pairs.size());

  const auto aligned = align(pairs, o.align);
  // Graphone ids in key order, after the end (0) and start (1) tokens: deterministic.
  std::map<std::uint32_t, std::uint16_t> ids;
  for (const auto& seq : aligned)
    for (std::uint32_t k : seq) ids.emplace(k, 0);
  std::uint16_t next_id = 2;
  for (auto& [k, id] : ids) id = next_id++;
  // One id sequence per pair, empty where the pair has no alignment.
  std::vector<std::vector<std::uint16_t>> seqs(aligned.size());
  std::size_t failed = 0;
  for (std::size_t i = 0; i < aligned.size(); ++i) {
    failed += aligned[i].empty();
    for (std::uint32_t k : aligned[i]) seqs[i].push_back(ids[k]);
  }
  auto usable = [&] {
    std::vector<std::vector<std::uint16_t>> u;
    for (const auto& s : seqs)
      if (!s.empty()) u.push_back(o.reverse ? std::vector<std::uint16_t>(s.rbegin(), s.rend()) : s);
    return u;
  };
  const auto t1 = std::chrono::steady_clock::now();
  std::fprintf(stderr, "lts_train: %zu graphones, %zu pairs without alignment, aligned in %.1f s\n",
               ids.size(), failed, std::chrono::duration<double>(t1 - t0).count());
  const NgramTrie trie = train_kneser_ney(usable(), next_id, o.ngram);
  std::vector<std::array<std::uint8_t, 4>> rows;
  for (const auto& [k, id] : ids) {
    const Graphone g = Graphone::from_key(k);
    rows.push_back({g.letter1, g.letter2, g.phone1, g.phone2});
  }
  const auto b = write_model(o.ngram.order, o.ngram.cost_scale, rows, trie);
  const auto nodes = static_cast<std::uint32_t>(trie.token.size());
  write_file(o.out, b);
  if (o.exclude_heldout) {
    std::ofstream f(o.heldout_out, std::ios::trunc);
    f << heldout_text;
    if (!f) throw std::runtime_error(o.heldout_out + ": cannot write");
  }
  const auto t2 = std::chrono::steady_clock::now();
  std::string per;
  for (std::size_t k = 1; k < trie.per_order.size(); ++k) {
    per += ' ';
    per += std::to_string(trie.per_order[k]);
  }
  std::fprintf(stderr, "lts_train: order %d, n-grams per order%s; %u nodes, %zu bytes -> %s; %.1f s total\n",
               o.ngram.order, per.c_str(), nodes, b.size(), o.out.c_str(),
               std::chrono::duration<double>(t2 - t0).count());
  return 0;
}

}  // namespace
}  // namespace talkface::lts_train

int main(int argc, char** argv) {
  try {
    return talkface::lts_train::run(talkface::lts_train::parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "talkface-lts-train: %s\n", e.what());
    return 1;
  }
}
