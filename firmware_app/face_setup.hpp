#pragma once
/// \file face_setup.hpp
/// Loads a face for playing: the folder (or the default face), the mesh and displacement bank,
/// and the key of every viseme (and of `blink`, when the face has one). Shared by `render` and
/// `run`, so both refuse the same faces with the same messages.

#include <array>
#include <string>

#include "render/frame_source.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::app {

struct PlayableFace {
  std::string dir;
  platform::render::RenderFace face;
  std::array<int, core::kVisemeCount> key_of_viseme{};
  int blink_key = -1;  ///< -1: the face has no blink key

  /// The frame state of a track sample, with a blink laid over rest: at rest (A = B = CM) a
  /// blink weight w shows CM → blink at c = w.
  core::FrameState state(const core::TrackSample& s, float blink) const;
  /// The sampler's blend of weighted track keys, with a blink laid over rest the same way (at
  /// rest every key is CM). Weights become Q15 with the first key taking the remainder, so
  /// the pairwise form (A with 1 - c, B with c) gives exactly the state() of its sample.
  core::BlendState blend(const core::VisemeBlend& s, float blink) const;
};

/// Loads `dir` (empty: the default face). The error names the folder and every problem.
core::Result<PlayableFace> load_playable_face(const std::string& dir);

}  // namespace talkface::app
