#pragma once
/// \file kiosk_motion.hpp
/// KioskMotion: the kiosk's head motion (docs/motion.md), core::HeadMotion following the
/// utterance being said: its gestures are made again when another begins or its track grows
/// (a voice makes the track while it is said), and the head settles when none is.

#include <cstdint>

#include "kiosk_state.hpp"
#include "talkface/core/text/head_motion.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace talkface::app {

/// The seed of a run: `asked` when >= 0; else 1 headless (the same run, the same video) and a
/// new one at each start on a display (a board's face moves differently every day).
std::uint32_t motion_seed(std::int64_t asked, bool on_display);

class KioskMotion {
 public:
  /// amount: the `motion` setting, 0..1; `mesh` gives the head rig and outlives this.
  KioskMotion(double amount, std::uint32_t seed, const core::FaceMesh& mesh);

  /// The head transform of the frame seen at `now` (kiosk clock). Allocates only when the
  /// utterance changed or grew.
  core::HeadTransform frame(const KioskState& state, double now);

 private:
  core::HeadMotion motion_;
  const core::FaceMesh* mesh_;
  std::size_t serial_ = 0, cues_ = 0;  // the utterance followed, and its size
};

}  // namespace talkface::app
