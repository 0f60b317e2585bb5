#pragma once
/// \file text_normalizer.hpp
/// Text normalisation: UTF-8 text as a visitor types it becomes a sequence of words (lower-case
/// ASCII letters and apostrophes, ready for the lexicon) and pauses. Numbers, currency,
/// percentages, abbreviations and symbols are expanded to words; diacritics are folded; emoji
/// and other symbols are dropped; invalid UTF-8, control characters and NUL bytes are replaced
/// or dropped, never a crash. Pure and allocation-bounded by the input size.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace talkface::core {

/// Pause lengths: `, ; :` give a short pause, `. ! ?` a long one.
enum class PauseKind : std::uint8_t { Short, Long };

/// One token of normalised text.
struct TextToken {
  enum class Kind : std::uint8_t { Word, Pause };
  Kind kind = Kind::Word;
  /// Kind::Word: lower-case ASCII letters a-z and apostrophes ("don't", "o'clock"); never empty.
  std::string text;
  /// Kind::Word: the word was written all in capitals, two letters or more ("XYZ"); the
  /// phonemizer spells such a word letter by letter when the dictionary does not know it.
  bool all_caps = false;
  /// Kind::Pause: its length.
  PauseKind pause = PauseKind::Short;
};

struct NormalizeOptions {
  /// Input longer than this many characters (code points) is cut at the last word boundary
  /// before the bound.
  std::size_t max_chars = 1000;
};

struct NormalizedText {
  std::vector<TextToken> tokens;  ///< no two pauses in a row; no leading pause
  bool truncated = false;         ///< the input was cut at max_chars
  std::size_t input_chars = 0;    ///< code points in the input (after UTF-8 repair)
};

/// Normalises UTF-8 text. Never fails: bad bytes are replaced or dropped.
NormalizedText normalize_text(std::string_view utf8, const NormalizeOptions& options = {});

}  // namespace talkface::core
