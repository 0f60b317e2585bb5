#include "talkface/core/viseme.hpp"

#include <array>

namespace talkface::core {
namespace {

constexpr std::array<std::string_view, kVisemeCount> kNames{
    "CH", "K",  "T",  "P",  "F",  "TH", "W",  "HH", "Y",  "NG", "EH", "EY", "ER",
    "UH", "AA", "AO", "AW", "AY", "UW", "OW", "OY", "IY", "IH", "AE", "AH", "CM"};

// The paper's table (section 3), indexed by Phoneme (alphabetical ARPAbet order):
// (1) CH JH SH ZH (2) K G N L (3) T D S Z (4) P B M (5) F V (6) TH DH (7) W R (8) HH (9) Y
// (10) NG and one class for each vowel.
constexpr std::array<Viseme, kPhonemeCount> kClassOf{
    Viseme::AA, Viseme::AE, Viseme::AH, Viseme::AO, Viseme::AW, Viseme::AY,  // AA..AY
    Viseme::P,                                                               // B
    Viseme::CH,                                                              // CH
    Viseme::T,                                                               // D
    Viseme::TH,                                                              // DH
    Viseme::EH, Viseme::ER, Viseme::EY,                                      // EH ER EY
    Viseme::F,                                                               // F
    Viseme::K,                                                               // G
    Viseme::HH,                                                              // HH
    Viseme::IH, Viseme::IY,                                                  // IH IY
    Viseme::CH,                                                              // JH
    Viseme::K,  Viseme::K,                                                   // K L
    Viseme::P,                                                               // M
    Viseme::K,                                                               // N
    Viseme::NG,                                                              // NG
    Viseme::OW, Viseme::OY,                                                  // OW OY
    Viseme::P,                                                               // P
    Viseme::W,                                                               // R
    Viseme::T,                                                               // S
    Viseme::CH,                                                              // SH
    Viseme::T,                                                               // T
    Viseme::TH,                                                              // TH
    Viseme::UH, Viseme::UW,                                                  // UH UW
    Viseme::F,                                                               // V
    Viseme::W,                                                               // W
    Viseme::Y,                                                               // Y
    Viseme::T,                                                               // Z
    Viseme::CH,                                                              // ZH
};

}  // namespace

Viseme viseme_of(Phoneme p) { return kClassOf[static_cast<int>(p)]; }

std::string_view viseme_name(Viseme v) { return kNames[static_cast<int>(v)]; }

std::optional<Viseme> parse_viseme(std::string_view name) {
  for (int i = 0; i < kVisemeCount; ++i)
    if (kNames[i] == name) return static_cast<Viseme>(i);
  return std::nullopt;
}

}  // namespace talkface::core
