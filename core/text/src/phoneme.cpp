#include "talkface/core/text/phoneme.hpp"

#include <array>

namespace talkface::core {
namespace {

struct PhonemeInfo {
  std::string_view name;
  Manner manner;
};

// Indexed by Phoneme; manners follow the usual ARPAbet classification.
constexpr std::array<PhonemeInfo, kPhonemeCount> kInfo{{
    {"AA", Manner::Vowel},     {"AE", Manner::Vowel},     {"AH", Manner::Vowel},
    {"AO", Manner::Vowel},     {"AW", Manner::Vowel},     {"AY", Manner::Vowel},
    {"B", Manner::Stop},       {"CH", Manner::Affricate}, {"D", Manner::Stop},
    {"DH", Manner::Fricative}, {"EH", Manner::Vowel},     {"ER", Manner::Vowel},
    {"EY", Manner::Vowel},     {"F", Manner::Fricative},  {"G", Manner::Stop},
    {"HH", Manner::Aspirate},  {"IH", Manner::Vowel},     {"IY", Manner::Vowel},
    {"JH", Manner::Affricate}, {"K", Manner::Stop},       {"L", Manner::Liquid},
    {"M", Manner::Nasal},      {"N", Manner::Nasal},      {"NG", Manner::Nasal},
    {"OW", Manner::Vowel},     {"OY", Manner::Vowel},     {"P", Manner::Stop},
    {"R", Manner::Liquid},     {"S", Manner::Fricative},  {"SH", Manner::Fricative},
    {"T", Manner::Stop},       {"TH", Manner::Fricative}, {"UH", Manner::Vowel},
    {"UW", Manner::Vowel},     {"V", Manner::Fricative},  {"W", Manner::Glide},
    {"Y", Manner::Glide},      {"Z", Manner::Fricative},  {"ZH", Manner::Fricative},
}};

}  // namespace

std::string_view phoneme_name(Phoneme p) { return kInfo[static_cast<int>(p)].name; }

std::optional<Phoneme> parse_phoneme(std::string_view name) {
  if (!name.empty() && name.back() >= '0' && name.back() <= '2') name.remove_suffix(1);
  for (int i = 0; i < kPhonemeCount; ++i)
    if (kInfo[i].name == name) return static_cast<Phoneme>(i);
  return std::nullopt;
}

bool is_vowel(Phoneme p) { return phoneme_manner(p) == Manner::Vowel; }

Manner phoneme_manner(Phoneme p) { return kInfo[static_cast<int>(p)].manner; }

}  // namespace talkface::core
