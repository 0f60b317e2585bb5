#pragma once
/// \file utf8.hpp
/// UTF-8 decoding that never fails, the one UTF-8 encoder, and the letter fold table of the text
/// normaliser: a Latin letter with diacritics (Latin-1 Supplement, Latin Extended-A and a few more)
/// becomes plain lower-case ASCII, and its case is reported so that all-caps words can be
/// recognised.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace talkface::core {

/// Decodes UTF-8 into code points, repairing as it goes: a byte that does not start a valid,
/// shortest-form sequence (stray continuation byte, overlong form, surrogate, beyond U+10FFFF,
/// truncated sequence) is read as one Windows-1252 character, since text that is not UTF-8 is
/// most often Latin-1/CP1252 ("caf\xE9" becomes "café"). The five bytes CP1252 leaves undefined
/// become U+FFFD. Each input byte is consumed exactly once, so the output has at most as many
/// code points as the input has bytes.
std::vector<char32_t> decode_utf8_lossy(std::string_view bytes);

/// The longest UTF-8 sequence of one code point, in bytes.
inline constexpr std::size_t kUtf8MaxBytes = 4;

/// U+FFFD REPLACEMENT CHARACTER: what the encoder writes for a value UTF-8 cannot hold, and
/// what the decoder gives for the bytes CP1252 leaves undefined.
inline constexpr char32_t kReplacementChar = 0xFFFD;

/// Encodes one code point as shortest-form UTF-8 into `out` and returns the number of bytes
/// written (1–4); bytes past it are left as they were. A surrogate (U+D800–U+DFFF) or a value
/// beyond U+10FFFF, which no UTF-8 sequence may hold, is written as U+FFFD (3 bytes), so the
/// output is always valid UTF-8 and decode_utf8_lossy reads back exactly the code point, or
/// U+FFFD for those. Allocation-free and without state: fit for the per-frame path.
std::size_t encode_utf8(char32_t c, std::span<char, kUtf8MaxBytes> out);

/// Appends the UTF-8 of `c` to `out` by encode_utf8's rule (U+FFFD for what UTF-8 cannot
/// hold). Allocates only as the string grows.
void append_utf8(std::string& out, char32_t c);

/// What a code point folds to when it is a letter.
struct LetterFold {
  /// Lower-case ASCII letters ("e" for 'É', "ss" for 'ß', "ae" for 'Æ'); nullptr when the
  /// code point is not a foldable letter. Points to static storage.
  const char* ascii = nullptr;
  /// The code point is an upper-case (or title-case) letter.
  bool upper = false;
};

/// Folds one letter: ASCII letters, Latin-1 Supplement, Latin Extended-A, the Latin ligatures
/// U+FB00–U+FB06 and a few Latin Extended-B letters (ƒ, Romanian ș ț, capital ẞ). Everything
/// else (digits, symbols, other scripts) gives {nullptr, false}.
LetterFold fold_letter(char32_t c);

/// True for combining diacritical marks (U+0300–U+036F, U+1AB0–U+1AFF, U+1DC0–U+1DFF,
/// U+20D0–U+20FF, U+FE20–U+FE2F): decomposed "e\u0301" folds to "e" by dropping the mark.
bool is_combining_mark(char32_t c);

}  // namespace talkface::core
