#pragma once
/// \file track.hpp
/// Track: the timed viseme keys of an utterance, from rest (CM) to rest. Each phoneme's viseme
/// reaches its target at a defined point of the phoneme (vowels at the middle, consonants at
/// 40 %, where the constriction has formed); in between, the face moves from one target to the
/// next. sample(t) gives the pair of keys and the blend position c of the paper's equation;
/// sample(t, Coarticulation::On) up to 4 weighted keys from dominance functions.
/// Times are seconds from the start of the utterance; the caller owns the clock.

#include <optional>
#include <string>
#include <vector>

#include "talkface/core/text/coarticulation.hpp"
#include "talkface/core/text/timing_model.hpp"
#include "talkface/core/viseme.hpp"

namespace talkface::core {

/// A viseme target: the face shows exactly this key at this time.
struct TrackKey {
  Viseme viseme = Viseme::CM;
  double time = 0;
};

/// One cue of the track, as Rhubarb Lip Sync lists them: an interval and its mouth shape.
struct TrackCue {
  double start = 0;
  double end = 0;
  Viseme viseme = Viseme::CM;
  std::optional<Phoneme> phoneme;  ///< none for rest and pauses
  int word = -1;                   ///< index into the utterance's words, -1 for rest and pauses
};

/// The keys A, B and position c in [0, 1] of one instant: I = (1-c) I_A(c) + c I_B(1-c).
struct TrackSample {
  Viseme a = Viseme::CM;
  Viseme b = Viseme::CM;
  float c = 0;
};

class Track {
 public:
  Track() = default;
  /// Builds the keys and cues of a timed utterance.
  explicit Track(const TimedUtterance& timed);

  const std::vector<TrackKey>& keys() const { return keys_; }
  const std::vector<TrackCue>& cues() const { return cues_; }
  double duration() const { return duration_; }

  /// The keys and blend position at time t (clamped to the track). c follows an ease-in-out
  /// curve between targets, as lips accelerate and slow down. Allocates nothing.
  TrackSample sample(double t) const;

  /// The weighted keys at time t (clamped to the track). Off: the pairwise sample above as
  /// two keys, A with 1 - c then B with c (A = B included), exactly. On: the dominance model
  /// (coarticulation.hpp) over the targets that reach t, equal visemes merged, the 4 most
  /// dominant kept, heaviest first. Allocates nothing.
  VisemeBlend sample(double t, Coarticulation mode) const;

 private:
  std::vector<TrackKey> keys_;
  std::vector<TargetDominance> dominance_;    ///< one per key, made with the keys
  double reach_ = 0;                          ///< the widest reach of any key
  double speech_start_ = 0, speech_end_ = 0;  ///< the first phoneme's start, the last's end
  std::vector<TrackCue> cues_;
  double duration_ = 0;
};

/// Where in its phoneme a viseme reaches its target, as a fraction of the phoneme's duration.
double target_fraction(Phoneme p);

}  // namespace talkface::core
