#pragma once
/// \file text_normalizer_scanner.hpp
/// Private to the text normaliser: the scanner that turns canonical code points (see
/// canonical() in text_normalizer.cpp) into tokens. The rules are listed at the top of
/// text_normalizer.cpp.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "talkface/core/text/number_words.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/utf8.hpp"

namespace talkface::core::detail {

inline bool is_digit(char32_t c) { return c >= '0' && c <= '9'; }
inline bool is_letter(char32_t c) { return fold_letter(c).ascii != nullptr; }
inline bool is_word_char(char32_t c) { return is_digit(c) || is_letter(c) || is_combining_mark(c); }
inline char32_t ascii_lower(char32_t c) { return c >= 'A' && c <= 'Z' ? c + ('a' - 'A') : c; }

/// How a word was written, for the phonemizer's spelling of all-caps words and for the context
/// rules of "St." and sentence-initial capitals. Words the scanner makes up ("doctor",
/// "twenty") are Plain.
enum class WordCase : std::uint8_t { Plain, Capitalised, AllCaps };

// Defined in text_normalizer_scanner_numbers.cpp and text_normalizer_scanner_phone.cpp.
struct DigitRun;
struct WrittenNumber;
struct PhoneNumber;

/// Scans `text` once, left to right, appending to `out`. Holds references: both must outlive
/// the scanner. Work is linear in the text size.
class TextScanner {
 public:
  TextScanner(const std::vector<char32_t>& text, std::vector<TextToken>& out);
  void run();

 private:
  char32_t at(std::size_t k) const { return k < text_.size() ? text_[k] : char32_t{0}; }
  bool at_end(std::size_t k) const { return last_word_char_ == kNone || k > last_word_char_; }

  // Numbers (text_normalizer_scanner_numbers.cpp). Each scan_ step reads one part of a number
  // from j and returns where it ends (j when the part is not there).
  bool starts_number(std::size_t i) const;
  std::size_t scan_number(std::size_t i);
  std::size_t scan_digits(std::size_t j, std::string& digits) const;
  std::size_t scan_digit_run(std::size_t j, DigitRun& run) const;
  /// Says "10:30" at once; returns j when the text at j does not complete a time after `hours`.
  std::size_t scan_time(std::size_t j, const DigitRun& hours);
  bool am_pm_follows(std::size_t k) const;
  std::size_t scan_fractions(std::size_t j, WrittenNumber& n) const;
  std::size_t scan_suffix(std::size_t j, WrittenNumber& n) const;
  std::size_t scan_sign(std::size_t j, WrittenNumber& n) const;
  std::size_t scan_scale(std::size_t j, WrittenNumber& n) const;
  /// "°F", "°C", "℉", "℃" or a bare "°" at j, spaces before the sign allowed; sets the
  /// temperature scale word ("" for a bare °) and returns the end, or j when no degree sign.
  std::size_t scan_degree_sign(std::size_t j, std::string_view& scale) const;
  /// A '-' at i between two numbers, neither part of a longer chain ("3-4", not "1-2-3").
  bool range_dash(std::size_t i) const;

  // Telephone numbers (text_normalizer_scanner_phone.cpp): said group by group, digit by
  // digit; scan_phone returns i when the text at i is not one.
  std::size_t scan_phone(std::size_t i);
  bool phone_starts_clear(std::size_t i) const;
  bool phone_ends_clear(std::size_t k) const;
  std::size_t scan_phone_group(std::size_t j, std::size_t size, PhoneNumber& p) const;
  std::size_t scan_international(std::size_t j, PhoneNumber& p) const;
  std::size_t scan_north_american(std::size_t j, PhoneNumber& p, bool local_allowed) const;
  void say_phone(const PhoneNumber& p);

  // Roman numerals after a name (text_normalizer_scanner_roman.cpp): "Henry VIII" → henry the
  // eighth, "World War II" → world war two. Emits and returns true when `word` (lower case,
  // written in capitals, ending at `end`) reads as a numeral after the previous word.
  bool say_roman(std::string_view word, bool possessive, std::size_t end);
  bool regnal_first(std::size_t end, bool possessive) const;
  /// An all-caps acronym with a plural or possessive s ("GPUs", "CEO's"), spelled: g p u's.
  /// Returns false, emitting nothing, when `word` is not one or reads as a word ("NASA's").
  bool spell_acronym_with_s(std::string_view word);

  std::size_t scan_word(std::size_t i);
  std::size_t scan_dotted(std::size_t i);
  std::size_t scan_symbol(std::size_t i);

  /// The lower-case ASCII word after spaces from k, and where it ends ("" when none).
  std::string peek_word(std::size_t k, std::size_t* end) const;
  bool next_word_capitalised(std::size_t k) const;
  bool next_is_digit(std::size_t k) const;
  std::size_t abbreviation_period(std::size_t j, bool can_end_sentence);

  void emit_word(std::string text, WordCase written = WordCase::Plain);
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
