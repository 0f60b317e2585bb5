#pragma once
/// \file text_normalizer_scanner.hpp
/// Private to the text normaliser: the scanner that turns canonical code points (see
/// canonical() in text_normalizer.cpp) into tokens. The rules are listed at the top of
/// text_normalizer.cpp.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "talkface/core/text/number_words.hpp"
#include "talkface/core/text/text_normalizer.hpp"

namespace talkface::core::detail {

/// Scans `text` once, left to right, appending to `out`. Holds references: both must outlive
/// the scanner. Work is linear in the text size.
class TextScanner {
 public:
  TextScanner(const std::vector<char32_t>& text, std::vector<TextToken>& out);
  void run();

 private:
  char32_t at(std::size_t k) const { return k < text_.size() ? text_[k] : char32_t{0}; }
  bool at_end(std::size_t k) const { return last_word_char_ == kNone || k > last_word_char_; }

  bool starts_number(std::size_t i) const;
  std::size_t scan_number(std::size_t i);
  std::size_t scan_time(std::size_t j, unsigned hours);
  std::size_t scan_word(std::size_t i);
  std::size_t scan_dotted(std::size_t i);
  std::size_t scan_symbol(std::size_t i);

  /// The lower-case ASCII word after spaces from k, and where it ends ("" when none).
  std::string peek_word(std::size_t k, std::size_t* end) const;
  bool next_word_capitalised(std::size_t k) const;
  bool next_is_digit(std::size_t k) const;
  std::size_t abbreviation_period(std::size_t j, bool can_end_sentence);

  void emit_word(std::string text, bool all_caps, bool capitalised);
  void emit_phrase(std::string_view words);
  void emit_number(const Words& words);
  void emit_pause(PauseKind kind);

  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const std::vector<char32_t>& text_;
  std::vector<TextToken>& out_;
  std::size_t last_word_char_ = kNone;  ///< index of the last letter or digit
  // Context of the previous token, for "St." and sentence-initial capitals.
  bool sentence_start_ = true;
  bool prev_capitalised_ = false;
  bool prev_sentence_initial_ = false;
  bool prev_number_ = false;
};

}  // namespace talkface::core::detail
