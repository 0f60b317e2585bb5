#pragma once
/// \file lts_model_format.hpp
/// The binary layout of the letter-to-sound model, shared by its writer (tools/lts_train) and
/// its reader (LetterToSound). The file is laid out as the decoder searches it, so loading is
/// mapping the file and checking it once: nothing is decoded into heap structures.
/// All integers little-endian; every array starts at an offset that is a multiple of its
/// element's size (the node records at a multiple of 16, one cache line never split).
///
///   offset 0   char[8]  magic "TFLTSMDL"
///          8   u32      version (kVersion)
///         12   u32      order n of the graphone n-gram (1..kMaxOrder)
///         16   u32      graphone count G (ids 0 = end of word, 1 = start of word, 2.. real)
///         20   u32      trie node count N (node 0 is the root, the empty history)
///         24   u32      cost scale: a cost c means probability 10^(-c / scale)
///         28   u32      reserved, 0
///         32   G x u8[4] graphones: letter1, letter2, phone1, phone2
///                        (letters 1..26 = a..z, 27 = apostrophe, 0 = none;
///                         phones 1..39 = Phoneme + 1, 0 = none);
///                        real graphones sorted by (letter1, letter2), at most 64 sharing
///                        the same letters (the decoder takes each letter chunk as one id range)
///              zero bytes up to the next multiple of 16 (nodes_offset)
///              N x NodeRecord (16 bytes each), breadth first; children of a node are
///                        contiguous, sorted by token, after their parent
///              u32      checksum() of every byte before it
///
/// The trie holds the n-grams of a backoff model (interpolated modified Kneser-Ney written in
/// backoff form, as ARPA files do): p(g | h) = stored cost if the n-gram h g is a node, else
/// bow(h) + p(g | h minus its oldest graphone).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace talkface::core::lts_format {

inline constexpr char kMagic[8] = {'T', 'F', 'L', 'T', 'S', 'M', 'D', 'L'};
/// 2: node records with stored suffix links, laid out for the search (1 was token, cost,
/// backoff and child_begin arrays that the loader re-laid in the heap).
inline constexpr std::uint32_t kVersion = 2;
inline constexpr std::uint32_t kMaxOrder = 12;
inline constexpr std::size_t kHeaderSize = 32;
inline constexpr std::uint32_t kEndToken = 0;
inline constexpr std::uint32_t kStartToken = 1;
inline constexpr int kLetterCount = 27;  ///< a..z and the apostrophe, coded 1..27
inline constexpr std::uint16_t kMaxCost = 0xFFFF;

/// One trie node as stored and as searched: 16 bytes, so that scoring touches one cache line
/// per node. Read with std::memcpy (node_at), which needs neither alignment nor a Node object
/// in the mapped bytes; the layout is the host's, so the host must be little-endian.
struct NodeRecord {
  std::uint32_t child_begin;  ///< first child; children are [child_begin, + child_count)
  /// For a node with children: its suffix link (the history minus its oldest graphone), the
  /// backoff target. For a leaf: the longest suffix that has children, i.e. the decoder state
  /// after this n-gram (a leaf is never a history).
  std::uint32_t link;
  std::uint16_t token;        ///< graphone id of the node's newest graphone
  std::uint16_t cost;         ///< -log10 p(token | parent history) * scale
  std::uint16_t backoff;      ///< -log10 bow(node as a history) * scale; 0 for a leaf
  std::uint16_t child_count;  ///< children below this node
};
static_assert(sizeof(NodeRecord) == 16);
static_assert(std::endian::native == std::endian::little,
              "the model's node records are little-endian; a big-endian port must swap them");

/// Byte offset of the node records for G graphones.
constexpr std::size_t nodes_offset(std::uint32_t graphone_count) {
  return (kHeaderSize + 4 * std::size_t{graphone_count} + 15) / 16 * 16;
}

/// Byte offset of the checksum (the file is 4 bytes longer).
constexpr std::size_t checksum_offset(std::uint32_t graphone_count, std::uint32_t node_count) {
  return nodes_offset(graphone_count) + sizeof(NodeRecord) * std::size_t{node_count};
}

/// Node `i` of the records starting at `nodes`.
inline NodeRecord node_at(const std::uint8_t* nodes, std::uint32_t i) {
  NodeRecord n;
  std::memcpy(&n, nodes + sizeof(NodeRecord) * std::size_t{i}, sizeof n);
  return n;
}

/// Letter code 1..27 of a character, or 0 for anything else.
constexpr int letter_code(char c) {
  if (c >= 'a' && c <= 'z') return c - 'a' + 1;
  if (c == '\'') return 27;
  return 0;
}

/// The model's checksum: FNV-1a 64 in four interleaved lanes over little-endian u64 words
/// (word k feeds lane k % 4; bytes after the last whole 32-byte block feed lane 0 one by one),
/// the lanes then hashed into one and folded to 32 bits. Four lanes because one FNV chain is
/// a multiply per byte (about 15 ms for 18 MB) and the check runs at every load; four
/// independent word chains run at memory speed.
inline std::uint32_t checksum(const std::uint8_t* data, std::size_t size) {
  constexpr std::uint64_t kPrime = 0x100000001b3ull;
  std::uint64_t lane[4] = {0xcbf29ce484222325ull, 0xcbf29ce484222325ull ^ 1,
                           0xcbf29ce484222325ull ^ 2, 0xcbf29ce484222325ull ^ 3};
  std::size_t at = 0;
  for (; at + 32 <= size; at += 32) {
    std::uint64_t w[4];
    std::memcpy(w, data + at, 32);
    for (int k = 0; k < 4; ++k) lane[k] = (lane[k] ^ w[k]) * kPrime;
  }
  for (; at < size; ++at) lane[0] = (lane[0] ^ data[at]) * kPrime;
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::uint64_t v : lane)
    for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xFF)) * kPrime;
  return static_cast<std::uint32_t>(h ^ (h >> 32));
}

}  // namespace talkface::core::lts_format
