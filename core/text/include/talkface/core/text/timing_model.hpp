#pragma once
/// \file timing_model.hpp
/// Phoneme durations by Klatt's duration rules (D. H. Klatt, "Synthesis by rule of segmental
/// durations in English sentences", 1979; as tabulated in Allen, Hunnicutt & Klatt, "From Text
/// to Speech: The MITalk System", 1987, ch. 9): inherent and minimum durations per phoneme,
/// scaled by multiplicative rules for phrase-final lengthening, position in the word and the
/// phrase, stress, post-vocalic context and clusters, plus aspiration after voiceless stops.
/// The result is scaled to a speech rate in words per minute. Pure; times in seconds.

#include <vector>

#include "talkface/core/text/phonemizer.hpp"

namespace talkface::core {

struct TimingOptions {
  double words_per_minute = 165;  ///< speech rate; clamped to [60, 400]
  double lead_in = 0.15;          ///< rest before the first phoneme, seconds
  double tail = 0.30;             ///< rest after the last phoneme, seconds
  double short_pause = 0.20;      ///< `, ; :` at the default rate, seconds
  double long_pause = 0.45;       ///< `. ! ?` at the default rate, seconds
};

/// A timed phoneme or pause.
struct TimedSegment {
  enum class Kind : unsigned char { Phoneme, Pause };
  Kind kind = Kind::Phoneme;
  Phoneme phoneme = Phoneme::AA;  ///< Kind::Phoneme only
  int word = -1;                  ///< index into Utterance::words, -1 for a pause
  double start = 0;               ///< seconds from the start of the utterance
  double end = 0;
};

struct TimedUtterance {
  std::vector<TimedSegment> segments;  ///< in order, contiguous, starting at lead_in
  double duration = 0;                 ///< end of the last segment plus the tail
};

/// The Klatt duration of one phoneme in milliseconds at the model's own rate, before scaling
/// to words per minute. `next`/`prev` are the neighbouring items in the same phrase, if any.
double klatt_duration_ms(const UtterancePhoneme& p, const UtterancePhoneme* prev,
                         const UtterancePhoneme* next, bool phrase_final_word);

/// The speech rate, in words per minute, at which Klatt's rules speak unscaled; measured over
/// running text (docs/timing.md), used to scale durations to the requested rate.
inline constexpr double kKlattNaturalWpm = 190.5;

/// Times every phoneme and pause of an utterance.
TimedUtterance time_utterance(const Utterance& u, const TimingOptions& options = {});

}  // namespace talkface::core
