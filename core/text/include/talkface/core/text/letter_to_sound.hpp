#pragma once
/// \file letter_to_sound.hpp
/// Letter-to-sound rules for words that are not in the dictionary: a model trained at build
/// time from CMUdict (tools/lts_train). Its file is laid out as the decoder searches it
/// (lts_model_format.hpp), so loading is mapping it: the loader checks the header, the size and
/// the small tables (graphones, the root's children), and the search bounds every read it makes
/// of the trie, so a damaged file can give odd pronunciations but never a read outside it or a
/// loop. verify() checks everything else (the checksum and every node), once: the kiosk does
/// it at start; a one-shot command that reads a handful of nodes does not pay for it.

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/text/phoneme.hpp"

namespace talkface::core {

/// A trained letter-to-sound model. Immutable after load; safe to share between threads.
class LetterToSound {
 public:
  /// Checks a model's header and small tables (above) and adopts the bytes (tests, fuzzers,
  /// tools). `name` (a file name) only labels errors: "NAME: REASON".
  static Result<LetterToSound> from_bytes(std::vector<std::uint8_t> bytes, std::string_view name);

  /// Checks a model and searches it in place, without copying: `bytes` (typically a read-only
  /// mapping of lts.bin, platform::MappedFile) are owned by the caller and must outlive the
  /// model and every move of it. Any alignment. The checks are those of from_bytes.
  static Result<LetterToSound> view(std::span<const std::uint8_t> bytes, std::string_view name);

  /// The whole check, reading every byte: the checksum, then the trie's structure (child
  /// ranges tile the nodes breadth first, tokens sorted and in range, every history linked to
  /// its suffix). Errors are "NAME: REASON" with the name given at load.
  Status verify() const;

  /// The phonemes of a word of lower-case letters a-z and apostrophes; other characters are
  /// ignored. Empty for a word with no letters.
  std::vector<Phoneme> pronounce(std::string_view word) const;

  LetterToSound(LetterToSound&&) noexcept;
  LetterToSound& operator=(LetterToSound&&) noexcept;
  ~LetterToSound();

 private:
  struct Model;
  explicit LetterToSound(std::unique_ptr<Model> model);
  // The load-time checks of from_bytes and view; `owned` is empty for a view, else it holds
  // `bytes`.
  static Result<LetterToSound> check(std::vector<std::uint8_t> owned,
                                     std::span<const std::uint8_t> bytes, std::string_view name);
  std::unique_ptr<Model> model_;
};

}  // namespace talkface::core
