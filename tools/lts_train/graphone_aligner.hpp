#pragma once
/// \file graphone_aligner.hpp
/// Letter-to-phone alignment by EM over a unigram of graphones (joint letter/phone chunks of
/// 1..2 letters and 0..2 phones), as in Bisani & Ney's joint-sequence models and Phonetisaurus'
/// many-to-many aligner, then the Viterbi segmentation of each word into graphones.

#include <cstdint>
#include <vector>

#include "dictionary.hpp"

namespace talkface::lts_train {

/// A graphone as four codes: letters (1..27, 0 = none) and phones (1..39, 0 = none).
struct Graphone {
  std::uint8_t letter1 = 0, letter2 = 0, phone1 = 0, phone2 = 0;
  /// Dense key in [0, kGraphoneKeys).
  std::uint32_t key() const { return ((letter1 * 28u + letter2) * 40u + phone1) * 40u + phone2; }
  static Graphone from_key(std::uint32_t k);
};
inline constexpr std::uint32_t kGraphoneKeys = 28u * 28u * 40u * 40u;

/// One training pair: the letters and one pronunciation of a word.
struct TrainingPair {
  const std::vector<std::uint8_t>* letters;
  const std::vector<std::uint8_t>* phones;
};

struct AlignerOptions {
  int iterations = 12;
  int threads = 2;
  bool allow_two_two = false;  ///< allow 2 letters : 2 phones chunks
  /// Multiplies the probability of every chunk with more than one letter or phone at each
  /// M-step, to keep EM from preferring the fewest, largest chunks (the unigram's bias).
  double multi_penalty = 1.0;
};

/// Aligns every pair; returns each pair's graphone keys (empty if the pair has no alignment
/// under the allowed chunk shapes, e.g. one letter read as four phones).
std::vector<std::vector<std::uint32_t>> align(const std::vector<TrainingPair>& pairs,
                                              const AlignerOptions& options);

}  // namespace talkface::lts_train
