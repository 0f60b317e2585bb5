#pragma once
/// \file model_writer.hpp
/// The trained n-gram trie and graphone table written as lts.bin (lts_model_format.hpp): node
/// records with their suffix links, so that the decoder searches the file as it is mapped.

#include <array>
#include <cstdint>
#include <vector>

#include "kneser_ney.hpp"

namespace talkface::lts_train {

/// The file's bytes. `graphones` are the rows of ids 2.. (letter1, letter2, phone1, phone2),
/// sorted by their letters; ids 0 and 1 (end and start of word) are added here. Throws
/// std::logic_error if the trie lacks an n-gram its backoff needs.
std::vector<std::uint8_t> write_model(int order, double cost_scale,
                                      const std::vector<std::array<std::uint8_t, 4>>& graphones,
                                      const NgramTrie& trie);

}  // namespace talkface::lts_train
