#pragma once
/// \file lexicon.hpp
/// The pronunciation lexicon: CMUdict compiled at build time (tools/lexicon_compile) into a
/// compact, sorted binary form that is searched in place: the app maps the file
/// (platform::MappedFile) and hands the bytes to Lexicon::view, so nothing is copied and loading
/// reads only the header. Lookups bound every offset they read, so a damaged file gives wrong
/// answers but never a read outside it; verify() reads it all and finds the damage, once (the
/// kiosk at start).
///
/// Binary layout (all integers little-endian u32, arrays packed, no padding):
///   magic "TFLX", version (1), word_count W, pron_count P, string_bytes S, phone_bytes F
///   word_offset[W + 1]   byte offsets into the string pool; words sorted bytewise, lower case
///   pron_first[W + 1]    index of each word's first pronunciation; variants follow in order
///   pron_offset[P + 1]   byte offsets into the phone pool
///   strings[S]           the words, not terminated
///   phones[F]            one byte per phoneme (the Phoneme enum value)

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/text/phoneme.hpp"

namespace talkface::core {

/// One pronunciation: a view into the lexicon's memory, valid while the Lexicon lives.
using Pronunciation = std::span<const Phoneme>;

/// A loaded lexicon. Immutable; lookups are thread-safe and allocate nothing.
class Lexicon {
 public:
  static constexpr std::uint32_t kVersion = 1;

  /// Checks the header and size of compiled lexicon bytes and adopts them (tests, fuzzers,
  /// tools). `name` (the file's path) labels errors: "NAME: corrupt lexicon: REASON".
  static Result<Lexicon> from_bytes(std::vector<std::uint8_t> bytes, std::string_view name);

  /// Checks lexicon bytes as from_bytes does and searches them in place, without copying: `bytes`
  /// (typically a read-only mapping of lexicon.bin) are owned by the caller and must outlive the
  /// Lexicon and every move of it. Any alignment.
  static Result<Lexicon> view(std::span<const std::uint8_t> bytes, std::string_view name);

  /// The whole check, reading every byte: offsets in order and inside their pools, every phone
  /// byte a phoneme, words sorted and unique. Errors as from_bytes's.
  Status verify() const;

  /// Serialises (word, pronunciations) entries into the binary form. Entries need not be
  /// sorted; words are lower-cased; a word given twice keeps the variants of both in order.
  static std::vector<std::uint8_t> compile(
      const std::vector<std::pair<std::string, std::vector<std::vector<Phoneme>>>>& entries);

  /// All pronunciations of a word, the dictionary's default first; empty if unknown.
  /// Case-insensitive for ASCII letters; the curly apostrophe is not folded here (the text
  /// normaliser does that).
  std::vector<Pronunciation> lookup(std::string_view word) const;

  /// The default (first) pronunciation, or an empty span if the word is unknown.
  Pronunciation first(std::string_view word) const;

  bool contains(std::string_view word) const { return find(word) >= 0; }
  std::size_t word_count() const { return word_count_; }
  std::size_t pronunciation_count() const { return pron_count_; }

 private:
  Lexicon() = default;
  static Result<Lexicon> check(std::vector<std::uint8_t> owned, std::span<const std::uint8_t> bytes,
                               std::string_view name);
  long find(std::string_view word) const;  // index of the word, or -1
  std::string_view word_at(std::size_t i) const;
  Pronunciation pron_at(std::size_t p) const;

  std::vector<std::uint8_t> owned_;      // from_bytes: the adopted bytes; empty for a view
  std::span<const std::uint8_t> bytes_;  // the lexicon, in owned_ or the caller's memory
  std::uint32_t word_count_ = 0;
  std::uint32_t pron_count_ = 0;
  std::uint32_t string_bytes_ = 0;
  std::uint32_t phone_bytes_ = 0;
  std::string name_;                // labels verify()'s errors
  std::size_t word_offset_at_ = 0;  // byte positions of the arrays inside bytes_
  std::size_t pron_first_at_ = 0;
  std::size_t pron_offset_at_ = 0;
  std::size_t strings_at_ = 0;
  std::size_t phones_at_ = 0;
};

}  // namespace talkface::core
