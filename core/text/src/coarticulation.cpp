#include "talkface/core/text/coarticulation.hpp"

#include <algorithm>
#include <cmath>

namespace talkface::core {

namespace {

// The dominance table: one row per viseme class; alpha relative to a vowel's, the widths in
// local spacings (coarticulation.hpp). The form is Cohen & Massaro's (M. M. Cohen and
// D. W. Massaro, "Modeling coarticulation in synthetic visual speech", in N. Magnenat Thalmann
// and D. Thalmann (eds.), Models and Techniques in Computer Animation, Springer, 1993,
// pp. 139-156), after Lofqvist's gestural dominance (A. Lofqvist, "Speech as audible gestures",
// in W. J. Hardcastle and A. Marchal (eds.), Speech Production and Speech Modelling, Kluwer,
// 1990). Which classes dominate and which lean on their neighbours follows the phonetics:
// - P/B/M and F/V: the lips must close (or meet the teeth) at every one of them, whatever the
//   vowels around do: a peak 12 times a vowel's, narrow (0.27 spacings) and peaked (c = 1, as
//   Cohen & Massaro's labials), so it yields quickly and two labials 70 ms apart ("of Boston")
//   each still close at their own time. The peak times the width is the labial's reach into
//   its vowels: at 15 and 0.36 two labials still held half the weight at the centre of the
//   vowel between them ("mama", "bob" opened to half of "dada", "dodd"); closing needs only
//   that the labial beat the vowels at its own time, which the vowels' plateau below leaves
//   to a lower, narrower peak.
// - UW, OW, OY (and W, R): lip rounding is anticipated across the consonants before a rounded
//   vowel (R. Daniloff and K. Moll, "Coarticulation of lip rounding", J. Speech Hear. Res. 11,
//   1968: up to four consonants ahead in English; A.-P. Benguerel and H. A. Cowan, Phonetica 30,
//   1974, for French): a rise 2.5 times as wide as the fall. W is weak, so "bread" closes at B.
// - The tongue consonants (T D S Z, K G N L, NG, HH, Y) and CH, TH: the lips are free for them,
//   so they take the shape of the vowels around (S. E. G. Öhman, "Coarticulation in VCV
//   utterances", JASA 39, 1966: the vowels run through the consonant): under a fifth of a vowel.
// - Vowels: the reference, alpha = 1; c = 2 with 0.65 spacings: a plateau at the vowel's
//   centre (the held jaw opening) that falls off fast near the consonants, so a vowel keeps
//   its centre against labials on both sides and its tail is small at the labial's own time;
//   their undershoot next to dominant neighbours is the reduction of fluent speech
//   (B. Lindblom, "Spectrographic study of vowel reduction", JASA 35, 1963).
// - CM (rest and pauses): the mouth closes at a pause without snapping shut; weak and wide.
// The values themselves were fitted on the default face (docs/timing.md): the set that meets
// the closure, rounding and smoothness tests of tests/platform/coarticulation_face_test.cpp
// with a margin while the vowels keep as much of their opening as those allow.
constexpr Dominance kVowel{1.0f, 0.65f, 0.65f, 2.0f};
constexpr Dominance kLabial{12.0f, 0.27f, 0.27f, 1.0f};
constexpr Dominance kRoundedVowel{0.76f, 1.3f, 0.53f, 1.6f};
constexpr Dominance kRoundedGlide{0.07f, 1.3f, 0.53f, 1.6f};  // W, R
constexpr Dominance kTongue{0.18f, 0.53f, 0.53f, 1.6f};
constexpr Dominance kRest{0.23f, 0.81f, 0.81f, 1.6f};

// Indexed by Viseme (the paper's order).
constexpr Dominance kTable[kVisemeCount] = {
    kTongue,        // CH: CH JH SH ZH
    kTongue,        // K: K G N L
    kTongue,        // T: T D S Z
    kLabial,        // P: P B M
    kLabial,        // F: F V
    kTongue,        // TH: TH DH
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

TargetDominance target_dominance(Viseme v, double spacing) {
  const Dominance& d = dominance_of(v);
  const double s = std::clamp(spacing, kMinSpacing, kMaxSpacing);
  TargetDominance t;
  t.alpha = d.alpha;
  t.c = d.c;
  t.theta_rise = std::pow(double(d.rise) * s, -t.c);
  t.theta_fall = std::pow(double(d.fall) * s, -t.c);
  // exp(-theta |tau|^c) = 1e-4 at |tau| = (ln 1e4 / theta)^(1/c), on the wider side.
  t.reach = std::pow(std::log(1e4) / std::min(t.theta_rise, t.theta_fall), 1.0 / t.c);
  return t;
}

double dominance(const TargetDominance& d, double tau) {
  const double a = std::fabs(tau);
  if (a > d.reach) return 0;
  return d.alpha * std::exp(-(tau < 0 ? d.theta_rise : d.theta_fall) * std::pow(a, d.c));
}

}  // namespace talkface::core
