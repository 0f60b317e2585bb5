#pragma once
/// \file phoneme.hpp
/// The 39 ARPAbet phonemes of CMUdict (no stress digits: Debian's cmudict-en-us.dict has none).

#include <cstdint>
#include <optional>
#include <string_view>

namespace talkface::core {

/// One of CMUdict's 39 phonemes, in alphabetical order of their ARPAbet names.
enum class Phoneme : std::uint8_t {
  AA,
  AE,
  AH,
  AO,
  AW,
  AY,
  B,
  CH,
  D,
  DH,
  EH,
  ER,
  EY,
  F,
  G,
  HH,
  IH,
  IY,
  JH,
  K,
  L,
  M,
  N,
  NG,
  OW,
  OY,
  P,
  R,
  S,
  SH,
  T,
  TH,
  UH,
  UW,
  V,
  W,
  Y,
  Z,
  ZH
};

inline constexpr int kPhonemeCount = 39;

/// The ARPAbet name ("AA", "ZH").
std::string_view phoneme_name(Phoneme p);

/// Parses an ARPAbet name, upper case, with or without a trailing stress digit ("AH0").
std::optional<Phoneme> parse_phoneme(std::string_view name);

/// True for the 15 vowels (including the diphthongs and ER).
bool is_vowel(Phoneme p);

/// Manner classes used by the timing model.
enum class Manner : std::uint8_t {
  Vowel,
  Stop,
  Affricate,
  Fricative,
  Nasal,
  Liquid,
  Glide,
  Aspirate
};
Manner phoneme_manner(Phoneme p);

}  // namespace talkface::core
