#pragma once
/// \file viseme.hpp
/// The 26 viseme classes of Noh & Neumann over the 39 CMUdict phonemes, exactly as the paper
/// lists them. Each class is named by its first phoneme; class 26 is CM, the closed mouth of
/// rest and pauses.

#include <cstdint>
#include <optional>
#include <string_view>

#include "talkface/core/text/phoneme.hpp"

namespace talkface::core {

/// A viseme class, numbered as in the paper (minus one).
enum class Viseme : std::uint8_t {
  CH,
  K,
  T,
  P,
  F,
  TH,
  W,
  HH,
  Y,
  NG,
  EH,
  EY,
  ER,
  UH,
  AA,
  AO,
  AW,
  AY,
  UW,
  OW,
  OY,
  IY,
  IH,
  AE,
  AH,
  CM
};

inline constexpr int kVisemeCount = 26;

/// The class of a phoneme (table of the paper, section 3).
Viseme viseme_of(Phoneme p);

/// The class name ("CH", ..., "CM").
std::string_view viseme_name(Viseme v);

/// Parses a class name as viseme_name prints it.
std::optional<Viseme> parse_viseme(std::string_view name);

}  // namespace talkface::core
