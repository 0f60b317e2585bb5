#pragma once
/// \file letter_to_sound.hpp
/// Letter-to-sound rules for words that are not in the dictionary: a model trained at build
/// time from CMUdict (tools/lts_train) and loaded from its compact binary form.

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
  /// Parses a model written by tools/lts_train. `name` (a file name) only labels errors.
  /// Takes ownership of the bytes.
  static Result<LetterToSound> from_bytes(std::vector<std::uint8_t> bytes, std::string_view name);

  /// The phonemes of a word of lower-case letters a-z and apostrophes; other characters are
  /// ignored. Empty for a word with no letters.
  std::vector<Phoneme> pronounce(std::string_view word) const;

  LetterToSound(LetterToSound&&) noexcept;
  LetterToSound& operator=(LetterToSound&&) noexcept;
  ~LetterToSound();

 private:
  struct Model;
  explicit LetterToSound(std::unique_ptr<Model> model);
  std::unique_ptr<Model> model_;
};

}  // namespace talkface::core
