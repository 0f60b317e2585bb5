#include "talkface/core/text/coarticulation.hpp"

#include <cmath>

namespace talkface::core {

namespace {

// The dominance table: one row per viseme class, in seconds. The form is Cohen & Massaro's
// (M. M. Cohen and D. W. Massaro, "Modeling coarticulation in synthetic visual speech", in
// N. Magnenat Thalmann and D. Thalmann (eds.), Models and Techniques in Computer Animation,
// Springer, 1993, pp. 139-156), after Löfqvist's gestural dominance (A. Löfqvist, "Speech as
// audible gestures", in W. J. Hardcastle and A. Marchal (eds.), Speech Production and Speech
// Modelling, Kluwer, 1990). Which classes dominate, and which lean on their neighbours, follows
// the phonetics:
// - P/B/M and F/V: the lips must close (or meet the teeth) at every one of them, whatever the
//   vowels around do; so a peak 20 times a vowel's. c = 1 (Cohen & Massaro's peaked shape) keeps
//   them narrow: e^(-16.7 |tau|) has fallen to 0.43 at 50 ms, so two labials 70 ms apart
//   ("of Boston") each still close at their own time.
// - W, UW, OW, OY: lip rounding is anticipated across the consonants before a rounded vowel
//   (Daniloff & Moll, "Coarticulation of lip rounding", J. Speech Hear. Res. 11, 1968: up to
//   four consonants ahead in English; Benguerel & Cowan, Phonetica 30, 1974, for French); so a
//   slow rise (half-width 0.2 s, e^-1 at 200 ms ahead) and a quicker fall (0.11 s). W (with R)
//   is the consonant of the class and weaker than the vowels.
// - The tongue consonants (T D S Z, K G N L, NG, HH, Y) and CH, TH: the lips are free, so they
//   take the shape of their vowels (Öhman, "Coarticulation in VCV utterances", JASA 39, 1966:
//   the vowels run through the consonant); about a tenth of a vowel's peak.
// - Vowels: the reference, alpha = 1, a Gaussian of half-width 70 ms (c = 2, smooth at its
//   peak, so the lips glide through it).
// - CM (rest and pauses): the mouth closes at a pause but need not snap shut; a quarter of a
//   vowel, narrow (60 ms).
// The values themselves were chosen by measurement on the default face (docs/timing.md): the
// smallest set that meets the closure, rounding and smoothness tests of
// tests/platform/coarticulation_face_test.cpp with a margin.
constexpr Dominance kVowel{1.0f, 204.f, 204.f, 2.f};          // (1 / 0.07 s)^2
constexpr Dominance kLabial{20.0f, 16.7f, 16.7f, 1.f};        // 1 / 0.06 s
constexpr Dominance kRoundedVowel{1.5f, 25.f, 83.f, 2.f};     // (1 / 0.2 s)^2, (1 / 0.11 s)^2
constexpr Dominance kRoundedGlide{0.46f, 25.f, 83.f, 2.f};    // W, R
constexpr Dominance kTongue{0.09f, 204.f, 204.f, 2.f};        // lips free: the vowel's shape
constexpr Dominance kTongueShaped{0.08f, 204.f, 204.f, 2.f};  // CH (SH...), TH (DH)
constexpr Dominance kRest{0.24f, 278.f, 278.f, 2.f};          // (1 / 0.06 s)^2

// Indexed by Viseme (the paper's order).
constexpr Dominance kTable[kVisemeCount] = {
    kTongueShaped,  // CH: CH JH SH ZH
    kTongue,        // K: K G N L
    kTongue,        // T: T D S Z
    kLabial,        // P: P B M
    kLabial,        // F: F V
    kTongueShaped,  // TH: TH DH
    kRoundedGlide,  // W: W R
    kTongue,        // HH
    kTongue,        // Y
    kTongue,        // NG
    kVowel,         // EH
    kVowel,         // EY
    kVowel,         // ER
    kVowel,         // UH
    kVowel,         // AA
    kVowel,         // AO
    kVowel,         // AW
    kVowel,         // AY
    kRoundedVowel,  // UW
    kRoundedVowel,  // OW
    kRoundedVowel,  // OY
    kVowel,         // IY
    kVowel,         // IH
    kVowel,         // AE
    kVowel,         // AH
    kRest,          // CM
};

}  // namespace

std::string_view coarticulation_name(Coarticulation mode) {
  return mode == Coarticulation::On ? "on" : "off";
}

std::optional<Coarticulation> parse_coarticulation(std::string_view name) {
  if (name == "on") return Coarticulation::On;
  if (name == "off") return Coarticulation::Off;
  return std::nullopt;
}

const Dominance& dominance_of(Viseme v) { return kTable[static_cast<int>(v)]; }

float dominance(const Dominance& d, double tau) {
  const double theta = tau < 0 ? d.theta_rise : d.theta_fall;
  const double a = std::fabs(tau);
  const double p = d.c == 1.f ? a : (d.c == 2.f ? a * a : std::pow(a, double(d.c)));
  return static_cast<float>(double(d.alpha) * std::exp(-theta * p));
}

}  // namespace talkface::core
