#pragma once
/// \file dictionary.hpp
/// Reading CMUdict (Debian's cmudict-en-us.dict: "word PH PH ...", variants "word(2) ...") and
/// the fixed held-out split of the letter-to-sound evaluation.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace talkface::lts_train {

/// One distinct word and its pronunciations in file order (the first is the default).
/// Letters are coded 1..27 (lts_format::letter_code); phones 1..39 (Phoneme + 1).
struct DictWord {
  std::string spelling;
  std::vector<std::uint8_t> letters;
  std::vector<std::vector<std::uint8_t>> pronunciations;
};

/// Reads the dictionary; skips words with characters other than a-z and apostrophes and lines
/// with unknown phonemes. Throws std::runtime_error naming the file when it cannot be read.
std::vector<DictWord> read_dictionary(const std::string& path);

/// The seed of the held-out split. Changing it changes the evaluation set.
inline constexpr std::uint64_t kHeldoutSeed = 0x7a1cfaceull;

/// True for the 5% of words held out of the evaluation model: splitmix64(FNV-1a 64 of the
/// spelling, XOR kHeldoutSeed) mod 1000 < 50. Depends only on the spelling, so the split is the
/// same on every machine and for every dictionary order.
bool is_heldout(std::string_view spelling);

}  // namespace talkface::lts_train
