#include "speech/flite_phones.hpp"

#include <flite.h>

#include <array>
#include <cctype>

extern "C" {
extern const cst_phoneset us_phoneset;  // libflite_usenglish; Debian ships no header for it
}

namespace talkface::platform::speech {
namespace {

using P = core::Phoneme;

// Flite's phones that are not one of CMUdict's 39, each shown as the phoneme a viewer sees:
// the reduced vowels as AH and ER, the flap as D (the tongue taps as for t/d), the syllabic
// consonants and the nasal flap as their consonant, the voiced h as HH.
struct Extra {
  std::string_view name;
  P phoneme;
};
constexpr std::array<Extra, 8> kExtras{{{"ax", P::AH},
                                        {"axr", P::ER},
                                        {"dx", P::D},
                                        {"el", P::L},
                                        {"em", P::M},
                                        {"en", P::N},
                                        {"hv", P::HH},
                                        {"nx", P::N}}};

// Silences: the pause, the utterance edge and a breath; the mouth rests.
constexpr std::array<std::string_view, 3> kRests{"pau", "h#", "brth"};

}  // namespace

std::optional<MappedPhone> map_flite_phone(std::string_view name) {
  for (std::string_view r : kRests)
    if (name == r) return MappedPhone{true, P::AA};
  for (const Extra& e : kExtras)
    if (name == e.name) return MappedPhone{false, e.phoneme};
  // The 39 phonemes under their own names, in lower case; parse_phoneme takes upper case.
  if (name.empty() || name.size() > 2) return std::nullopt;
  std::string upper;
  for (char c : name) {
    if (c < 'a' || c > 'z') return std::nullopt;
    upper += char(c - 'a' + 'A');
  }
  const auto p = core::parse_phoneme(upper);
  if (!p) return std::nullopt;
  return MappedPhone{false, *p};
}

std::vector<std::string> flite_phone_set() {
  std::vector<std::string> names;
  for (int i = 0; i < us_phoneset.num_phones && us_phoneset.phonenames[i]; ++i)
    names.emplace_back(us_phoneset.phonenames[i]);
  return names;
}

std::string flite_phone(core::Phoneme p) {
  std::string s(core::phoneme_name(p));
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string flite_pronunciation(const std::vector<core::Phoneme>& phonemes, int stressed) {
  std::string out;
  for (std::size_t i = 0; i < phonemes.size(); ++i) {
    if (!out.empty()) out += ' ';
    out += flite_phone(phonemes[i]);
    if (core::is_vowel(phonemes[i])) out += stressed == -2 || int(i) == stressed ? '1' : '0';
  }
  return out;
}

}  // namespace talkface::platform::speech
