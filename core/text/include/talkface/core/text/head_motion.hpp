#pragma once
/// \file head_motion.hpp
/// HeadMotion: the head's small motions over time (the paper's "systematic method for
/// generating small head motions"), deterministic from a seed, time a parameter.
///
/// At time t the pose (head_pose.hpp) is the sum of
///  - idle: slow smoothed noise (value noise, two octaves at 0.17 and 0.41 Hz) on the roll, the
///    shift and the scale, livelier by half while speaking (an envelope that rises over 0.3 s
///    at the utterance's first phoneme and settles over 1.2 s after its last);
///  - breathing: a rise of the head, 0.25 Hz, up to 1 px;
///  - speaking gestures: a nod (down and back) or a tilt at each stressed word, a slower,
///    larger one at each phrase end (a pause, and the end of speech). The track carries no
///    stress marks: Klatt's rules lengthen stressed vowels (timing_model.hpp), so a word is
///    stressed when its longest vowel is at least the utterance's median of those; gestures
///    keep 0.6 s apart.
/// Every amplitude is its maximum times `amount` (0..1, the `motion` setting): 0 is a still
/// head (pose exactly zero), 1 lively; the sum is clamped to the bounds of head_pose.hpp (2°,
/// 1.5 % of the face height, 1 % scale). pose() allocates nothing; speak() does (once per
/// utterance and whenever the caller's track has grown).

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "talkface/core/head_pose.hpp"
#include "talkface/core/text/track.hpp"

namespace talkface::core {

struct HeadMotionOptions {
  float amount = 0.3f;         ///< the `motion` setting, 0..1
  std::uint32_t seed = 1;      ///< the same seed gives the same motion
  float face_height = 300.0f;  ///< forehead to chin, pixels (FaceMesh::head_height)
};

/// A nod or a tilt of the head at one time of an utterance.
struct HeadGesture {
  double time = 0;       ///< seconds on the caller's clock: where the gesture peaks
  double duration = 0;   ///< seconds, the whole bump
  float nod = 0;         ///< peak downward shift, pixels
  float tilt = 0;        ///< peak roll, radians
  double utterance = 0;  ///< the start of the utterance it belongs to (speak()'s `start`)
};

class HeadMotion {
 public:
  explicit HeadMotion(const HeadMotionOptions& options = {});

  /// The utterance now said: `track`, begun at `start` on the caller's clock (the same start
  /// again: its track grew, and its gestures are made anew). The one before keeps settling:
  /// its gestures still under way and its liveliness fade as if it had not been replaced, so
  /// the pose never jumps (for a caller whose clock only goes forward).
  void speak(const Track& track, double start);
  /// No utterance from `now` on (it ended, or was cut short): the gestures not begun by now
  /// are dropped (one under way finishes) and the head settles from now (or from the
  /// utterance's end, if earlier).
  void quiet(double now);

  /// The pose at time t (seconds on the caller's clock).
  HeadPose pose(double t) const;

  const std::vector<HeadGesture>& gestures() const { return gestures_; }
  const HeadMotionOptions& options() const { return options_; }

 private:
  static std::array<std::pair<double, double>, 3> filled() {
    std::array<std::pair<double, double>, 3> a;
    a.fill({1e300, -1e300});
    return a;
  }
  float noise(double t, std::uint32_t channel) const;
  float envelope(double t) const;

  HeadMotionOptions options_;
  std::vector<HeadGesture> gestures_;
  double speech_start_ = 1e300;  ///< the utterance's first phoneme, caller's clock
  double speech_end_ = -1e300;   ///< its last phoneme's end
  /// The utterances before (speech start, end; newest first), still settling: utterances
  /// rarely come closer than the settling time, three is plenty.
  std::array<std::pair<double, double>, 3> before_ = filled();
  double utterance_start_ = -1e300;  ///< the `start` speak() was given
  double breath_phase_ = 0;          ///< radians, from the seed
};

}  // namespace talkface::core
