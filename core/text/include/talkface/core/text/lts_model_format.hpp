#pragma once
/// \file lts_model_format.hpp
/// The binary layout of the letter-to-sound model, shared by its writer (tools/lts_train) and
/// its reader (LetterToSound::from_bytes). All integers little-endian, no padding.
///
///   offset 0   char[8]  magic "TFLTSMDL"
///          8   u32      version (kLtsVersion)
///         12   u32      order n of the graphone n-gram (1..kLtsMaxOrder)
///         16   u32      graphone count G (ids 0 = end of word, 1 = start of word, 2.. real)
///         20   u32      trie node count N (node 0 is the root, the empty history)
///         24   u32      cost scale: a cost c means probability 10^(-c / scale)
///         28   u32      reserved, 0
///         32   G x u8[4] graphones: letter1, letter2, phone1, phone2
///                        (letters 1..26 = a..z, 27 = apostrophe, 0 = none;
///                         phones 1..39 = Phoneme + 1, 0 = none);
///                        real graphones sorted by (letter1, letter2), at most 64 sharing
///                        the same letters (the decoder takes each letter chunk as one id range)
///              N x u16  token (graphone id) of each node
///              N x u16  cost of the node's n-gram, -log10 p(token | parent history) * scale
///              N x u16  backoff cost of the node as a history, -log10 bow * scale
///              (N+1) x u32 child_begin: children of node i are [child_begin[i], child_begin[i+1]),
///                        sorted by token; nodes are stored breadth first
///              u32      FNV-1a 32 of every byte before it
///
/// The trie holds the n-grams of a backoff model (interpolated modified Kneser-Ney written in
/// backoff form, as ARPA files do): p(g | h) = stored cost if the n-gram h g is a node, else
/// bow(h) + p(g | h minus its oldest graphone).

#include <cstddef>
#include <cstdint>

namespace talkface::core::lts_format {

inline constexpr char kMagic[8] = {'T', 'F', 'L', 'T', 'S', 'M', 'D', 'L'};
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::uint32_t kMaxOrder = 12;
inline constexpr std::size_t kHeaderSize = 32;
inline constexpr std::uint32_t kEndToken = 0;
inline constexpr std::uint32_t kStartToken = 1;
inline constexpr int kLetterCount = 27;  ///< a..z and the apostrophe, coded 1..27
inline constexpr std::uint16_t kMaxCost = 0xFFFF;

/// Letter code 1..27 of a character, or 0 for anything else.
constexpr int letter_code(char c) {
  if (c >= 'a' && c <= 'z') return c - 'a' + 1;
  if (c == '\'') return 27;
  return 0;
}

/// FNV-1a 32, the model's checksum.
constexpr std::uint32_t fnv1a32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 16777619u;
  }
  return h;
}

}  // namespace talkface::core::lts_format
