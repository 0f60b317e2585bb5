#pragma once
/// \file key_picking.hpp
/// Which frames of a recording become a face's keys (make-face, docs/make-face.md, Keys): for
/// each of the 26 viseme classes the frame at the target of its clearest instance in the
/// script, and a blink key where the speaker blinked. Pure: the times come from the alignment
/// and the per-frame measures from the tracker; nothing here reads a video.

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/timing_model.hpp"
#include "talkface/core/viseme.hpp"

namespace talkface::core {

/// One spoken instance of a viseme class, with its times in the recording.
struct VisemeInstance {
  Viseme viseme = Viseme::CM;
  double start = 0;       ///< seconds in the recording
  double end = 0;         ///< seconds in the recording
  double target = 0;      ///< where the face reaches the class's key (as Track places it)
  bool stressed = false;  ///< the primary-stressed vowel of its word
  int word = -1;          ///< index into the utterance's words, -1 for a pause
};

/// The instances of a timed utterance (Flite's reading of the script) with every segment's
/// start and end carried into the recording by `to_recording` (the alignment's time map).
/// Phonemes give their class, at target_fraction of the mapped segment as Track puts it;
/// pauses give CM at their middle. `utterance` says which vowel of each word is stressed.
std::vector<VisemeInstance> viseme_instances(const TimedUtterance& timed,
                                             const Utterance& utterance,
                                             const std::function<double(double)>& to_recording);

struct KeyPickOptions {
  /// The picked frame is the stillest (least lip motion) within this many seconds of the
  /// target and inside its segment: a key's target is where the lips turn, so their speed is
  /// least there, and this takes up the alignment's error of a frame or so (median 12 ms,
  /// docs/make-face.md) without reaching into the next phone at 30 fps.
  double search_s = 0.05;
};

/// A class's key: its clearest instance and the frame taken for it.
struct PickedKey {
  Viseme viseme = Viseme::CM;
  VisemeInstance instance;
  std::size_t frame = 0;  ///< index into the frame times
  int instances = 0;      ///< how many instances of the class the script has
};

/// Picks one frame per viseme class (all 26, in Viseme order). The clearest instance of a
/// class is its longest stressed one, else its longest (CM: the longest pause); instances
/// whose target lies outside the frames are not candidates. `lip_speed` is per frame (any
/// unit; empty: the frame nearest the target is taken). Errors: no frames; frame times not
/// increasing; `lip_speed` of another length; a class with no candidate, named ("the script
/// never says W (as in 'we')" or "... only after the video ends").
Result<std::vector<PickedKey>> pick_keys(std::span<const VisemeInstance> instances,
                                         std::span<const double> frame_times,
                                         std::span<const double> lip_speed,
                                         const KeyPickOptions& options = {});

struct BlinkOptions {
  double min_s = 0.04;  ///< a closure shorter than this is noise (one frame at 25 fps is 40 ms)
  double max_s = 0.6;   ///< longer than this is not a blink (eyes shut, the head turned)
  /// A blink is where the eye region's change from the labelled frame rises above its baseline
  /// by this many median absolute deviations...
  double mad_factor = 8;
  /// ...and by at least this many grey levels: a still, evenly lit video has a MAD near 0.
  double min_rise = 6;
  /// The baseline a rise is measured from: the change's running median over this many seconds
  /// either side (longer than a blink, shorter than the head's slow turns).
  double baseline_s = 0.5;
};

/// The frame of the clearest blink (its run's peak change), or none. `eye_change` is per frame:
/// the mean absolute difference of the eye region from the labelled frame's, in grey levels.
std::optional<std::size_t> find_blink(std::span<const double> eye_change,
                                      std::span<const double> frame_times,
                                      const BlinkOptions& options = {});

}  // namespace talkface::core
