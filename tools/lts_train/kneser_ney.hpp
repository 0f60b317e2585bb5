#pragma once
/// \file kneser_ney.hpp
/// An interpolated modified Kneser-Ney n-gram (Chen & Goodman's three discounts per order)
/// over graphone ids, count-pruned, renormalised, and laid out as the breadth-first trie of
/// lts_model_format.hpp.

#include <cstdint>
#include <vector>

namespace talkface::lts_train {

struct NgramOptions {
  int order = 8;
  /// An n-gram of order k >= 2 is kept only if it was seen at least min_count[k] times
  /// (index k; missing entries mean 1, keep all).
  std::vector<std::uint32_t> min_count;
  double cost_scale = 4096.0;
};

/// The trie as written to the model file (see lts_model_format.hpp).
struct NgramTrie {
  std::vector<std::uint16_t> token, cost, backoff;
  std::vector<std::uint32_t> child_begin;  ///< node_count + 1 entries
  std::vector<std::size_t> per_order;      ///< n-grams kept per order (index = order)
};

/// Trains on `sequences` (graphone ids >= 2; ids 0/1 are the end/start tokens and are added
/// here). `vocab` is the number of graphone ids including 0 and 1.
NgramTrie train_kneser_ney(const std::vector<std::vector<std::uint16_t>>& sequences,
                           std::uint32_t vocab, const NgramOptions& options);

}  // namespace talkface::lts_train
