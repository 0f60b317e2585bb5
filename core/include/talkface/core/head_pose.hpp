#pragma once
/// \file head_pose.hpp
/// HeadPose: the small rigid motion of the head at one instant (the paper's "small head
/// motions"), as the motion generator (core/text/head_motion.hpp) makes it and the warp's head
/// rig (core/warp/head_rig.hpp) applies it. Shared by both halves of the core, so that neither
/// includes the other. Pixels of the face image, y down; the rotation is about the rig's neck
/// pivot and positive clockwise on screen.

namespace talkface::core {

/// The bounds the issue sets for the head transform, at motion = 1.
inline constexpr float kHeadMaxRollDegrees = 2.0f;      ///< rotation about the neck
inline constexpr float kHeadMaxShiftFraction = 0.015f;  ///< translation, of the face height
inline constexpr float kHeadMaxScale = 0.01f;           ///< relative scale about the neck

struct HeadPose {
  float roll = 0;   ///< radians, about the neck pivot
  float dx = 0;     ///< pixels
  float dy = 0;     ///< pixels (negative: the head rises)
  float scale = 0;  ///< relative: 0.01 = 1 % larger

  bool still() const { return roll == 0 && dx == 0 && dy == 0 && scale == 0; }
};

}  // namespace talkface::core
