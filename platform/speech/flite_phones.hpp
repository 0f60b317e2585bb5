#pragma once
/// \file flite_phones.hpp
/// Flite's US English phone set (lang/usenglish us_phoneset: the CMU dictionary's 39 phonemes
/// plus ax, axr, dx, el, em, en, hv, nx and the silences pau, h#, brth) to talkface's 39
/// phonemes or rest, and back. The table is in docs/speech.md. Pure.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "talkface/core/text/phoneme.hpp"

namespace talkface::platform::speech {

/// What a Flite phone shows on the face: one of the 39 phonemes, or rest (a silence).
struct MappedPhone {
  bool rest = false;
  core::Phoneme phoneme = core::Phoneme::AA;  ///< when !rest
};

/// Maps a Flite phone name, lower case, without a stress digit ("ax", "pau"). nullopt for a
/// name that is not in Flite's US English phone set.
std::optional<MappedPhone> map_flite_phone(std::string_view name);

/// The phone names of Flite's own US English phone set, as the library holds them.
std::vector<std::string> flite_phone_set();

/// The Flite phone of a phoneme: its ARPAbet name in lower case ("ah").
std::string flite_phone(core::Phoneme p);

/// A pronunciation as Flite's lexicon writes it: phones separated by spaces, vowels with stress
/// 1 (the vowel at `stressed`, or every vowel when `stressed` is -2 for a spelled word) or 0.
/// `stressed` -1: no vowel stressed.
std::string flite_pronunciation(const std::vector<core::Phoneme>& phonemes, int stressed);

}  // namespace talkface::platform::speech
