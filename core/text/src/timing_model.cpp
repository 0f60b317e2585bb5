#include "talkface/core/text/timing_model.hpp"

#include <algorithm>
#include <array>

namespace talkface::core {
namespace {

struct Durations {
  double inherent;  // ms
  double minimum;   // ms
};

// MITalk table 9-1 (Klatt 1979), indexed by Phoneme (alphabetical ARPAbet order).
constexpr std::array<Durations, kPhonemeCount> kDur{{
    {240, 100},  // AA
    {230, 80},   // AE
    {140, 60},   // AH
    {240, 100},  // AO
    {260, 100},  // AW
    {250, 150},  // AY
    {85, 60},    // B
    {70, 50},    // CH
    {75, 50},    // D
    {50, 30},    // DH
    {150, 70},   // EH
    {180, 80},   // ER
    {180, 100},  // EY
    {100, 80},   // F
    {80, 60},    // G
    {80, 20},    // HH
    {135, 40},   // IH
    {155, 55},   // IY
    {70, 50},    // JH
    {80, 60},    // K
    {80, 40},    // L
    {70, 60},    // M
    {60, 50},    // N
    {95, 60},    // NG
    {220, 80},   // OW
    {280, 150},  // OY
    {90, 50},    // P
    {80, 30},    // R
    {105, 60},   // S
    {105, 80},   // SH
    {75, 50},    // T
    {90, 60},    // TH
    {160, 60},   // UH
    {210, 70},   // UW
    {60, 40},    // V
    {80, 60},    // W
    {80, 40},    // Y
    {75, 40},    // Z
    {70, 40},    // ZH
}};

bool is_voiceless_stop(Phoneme p) { return p == Phoneme::P || p == Phoneme::T || p == Phoneme::K; }
bool is_voiced_stop(Phoneme p) { return p == Phoneme::B || p == Phoneme::D || p == Phoneme::G; }
bool is_voiced_fricative(Phoneme p) {
  return p == Phoneme::V || p == Phoneme::DH || p == Phoneme::Z || p == Phoneme::ZH ||
         p == Phoneme::JH;
}
bool is_sonorant(Phoneme p) {
  const Manner m = phoneme_manner(p);
  return m == Manner::Vowel || m == Manner::Liquid || m == Manner::Glide || m == Manner::Nasal;
}

}  // namespace

double klatt_duration_ms(const UtterancePhoneme& p, const UtterancePhoneme* prev,
                         const UtterancePhoneme* next, bool phrase_final_word) {
  const Durations d = kDur[static_cast<int>(p.phoneme)];
  double inherent = d.inherent, minimum = d.minimum, prcnt = 1.0;
  const bool vowel = is_vowel(p.phoneme);
  const bool phrase_final_syllable = phrase_final_word && p.in_final_syllable;

  if (vowel) {
    // Rule 2: clause-final lengthening; rule 3: non-phrase-final shortening.
    prcnt *= phrase_final_syllable ? 1.4 : 0.6;
    // Rule 4: non-word-final shortening.
    if (!p.in_final_syllable) prcnt *= 0.85;
    // Rule 5: polysyllabic shortening.
    if (p.syllables > 1) prcnt *= 0.8;
    // Rule 7: unstressed shortening.
    if (!p.stressed) {
      minimum *= 0.5;
      prcnt *= 0.7;
    }
    // Rule 9: post-vocalic context, full strength phrase-finally, half elsewhere.
    if (next != nullptr && next->word == p.word && !is_vowel(next->phoneme)) {
      double f = 1.0;
      if (is_voiceless_stop(next->phoneme))
        f = 0.7;
      else if (is_voiced_fricative(next->phoneme))
        f = 1.6;
      else if (is_voiced_stop(next->phoneme))
        f = 1.2;
      else if (phoneme_manner(next->phoneme) == Manner::Nasal)
        f = 0.85;
      prcnt *= phrase_final_syllable ? f : 1.0 + (f - 1.0) * 0.5;
    }
    // Rule 10: vowels in vowel clusters.
    if (next != nullptr && is_vowel(next->phoneme)) prcnt *= 1.2;
    if (prev != nullptr && is_vowel(prev->phoneme)) prcnt *= 0.7;
  } else {
    // Rule 6: non-initial consonant shortening.
    if (!p.word_initial) prcnt *= 0.85;
    // Rule 10: consonant clusters.
    const bool cons_before = prev != nullptr && !is_vowel(prev->phoneme);
    const bool cons_after = next != nullptr && !is_vowel(next->phoneme);
    if (cons_before && cons_after)
      prcnt *= 0.5;
    else if (cons_after)
      prcnt *= 0.7;
    else if (cons_before)
      prcnt *= 0.7;
  }
  double ms = (inherent - minimum) * prcnt + minimum;
  // Rule 11: aspiration of a voiceless stop lengthens the stressed sonorant after it.
  if (prev != nullptr && is_voiceless_stop(prev->phoneme) && is_sonorant(p.phoneme) && p.stressed)
    ms += 25;
  return ms;
}

TimedUtterance time_utterance(const Utterance& u, const TimingOptions& options) {
  const double wpm = std::clamp(options.words_per_minute, 60.0, 400.0);
  const double scale = kKlattNaturalWpm / wpm;
  TimedUtterance out;
  double t = std::max(0.0, options.lead_in);
  const auto& items = u.items;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const UtteranceItem& it = items[i];
    TimedSegment seg;
    seg.start = t;
    if (it.kind == UtteranceItem::Kind::Pause) {
      // A trailing pause adds nothing to the tail: the rest after speech is the tail.
      if (i + 1 == items.size()) break;
      seg.kind = TimedSegment::Kind::Pause;
      seg.end =
          t + scale * (it.pause == PauseKind::Long ? options.long_pause : options.short_pause);
    } else {
      const bool prev_ok = i > 0 && items[i - 1].kind == UtteranceItem::Kind::Phoneme;
      const bool next_ok =
          i + 1 < items.size() && items[i + 1].kind == UtteranceItem::Kind::Phoneme;
      const UtterancePhoneme* prev = prev_ok ? &items[i - 1].phoneme : nullptr;
      const UtterancePhoneme* next = next_ok ? &items[i + 1].phoneme : nullptr;
      // The word is phrase-final when no later phoneme of another word comes before a pause.
      bool phrase_final = true;
      for (std::size_t j = i + 1; j < items.size(); ++j) {
        if (items[j].kind == UtteranceItem::Kind::Pause) break;
        if (items[j].phoneme.word != it.phoneme.word) {
          phrase_final = false;
          break;
        }
      }
      seg.kind = TimedSegment::Kind::Phoneme;
      seg.phoneme = it.phoneme.phoneme;
      seg.word = it.phoneme.word;
      seg.end = t + scale * klatt_duration_ms(it.phoneme, prev, next, phrase_final) / 1000.0;
    }
    t = seg.end;
    out.segments.push_back(seg);
  }
  out.duration = t + std::max(0.0, options.tail);
  return out;
}

}  // namespace talkface::core
