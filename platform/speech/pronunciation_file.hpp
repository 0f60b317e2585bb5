#pragma once
/// \file pronunciation_file.hpp
/// The user's pronunciation file (`pronunciations =`, `--pronunciations`): one word a line,
/// `WORD PH ON EMES`, in CMU phonemes (ARPAbet, upper or lower case, an optional stress digit
/// 0, 1 or 2 on vowels); `#` starts a comment. Its words override the lexicon and
/// letter-to-sound of either engine. Parsing is strict: every bad line is reported with
/// FILE:LINE and the reason, one per line of the message. Pure, except load_pronunciations.

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/text/phoneme.hpp"

namespace talkface::platform::speech {

/// A user's pronunciation of one word.
struct UserPronunciation {
  std::vector<core::Phoneme> phonemes;
  /// For Flite: the phones with their stress, as the file gives it (2 becomes 1); with no
  /// digits in the line, the first full vowel stressed as the talkface phonemizer does.
  std::string flite_phones;
  int line = 0;  ///< where the file says it
};

/// Word (lower case, as the normaliser writes it) → pronunciation.
using PronunciationTable = std::unordered_map<std::string, UserPronunciation>;

/// Parses the file's text; `name` labels errors ("FILE:3: unknown phoneme 'XQ' in 'tomato'").
core::Result<PronunciationTable> parse_pronunciations(std::string_view text, std::string_view name);

/// Reads and parses a file. Errors name the file (and line) and the reason.
core::Result<PronunciationTable> load_pronunciations(const std::string& path);

}  // namespace talkface::platform::speech
