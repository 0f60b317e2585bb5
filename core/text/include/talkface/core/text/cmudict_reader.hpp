#pragma once
/// \file cmudict_reader.hpp
/// Reads CMUdict's plain-text form as Debian's pocketsphinx-en-us ships it: one pronunciation
/// a line, "word PH PH ...", variants as "word(2) ...", ";;;" comments. Used at build time by
/// tools/lexicon_compile; pure so that it is tested like the rest of the core.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/text/phoneme.hpp"

namespace talkface::core {

/// A word with its pronunciations in the dictionary's order (the default first).
using LexiconEntry = std::pair<std::string, std::vector<std::vector<Phoneme>>>;

struct CmudictContents {
  std::vector<LexiconEntry> entries;  ///< in file order; a word's variants merged into one entry
  std::size_t lines = 0;              ///< pronunciation lines read
};

/// Parses the whole text. Fails on the first malformed line, naming `name`, the line number and
/// the reason (unknown phoneme, missing pronunciation).
Result<CmudictContents> read_cmudict(std::string_view text, std::string_view name);

}  // namespace talkface::core
