#pragma once
/// \file head_transform.hpp
/// HeadTransform: a head pose as the affine map T(p) = M p + b of image pixels that the
/// renderers apply, each node moving by its head weight w: p' = p + w (T(p) - p)
/// (head_rig.hpp). Plain data, carried by the frame description (frame_sampler.hpp).

#include <cmath>

#include "talkface/core/head_pose.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::core {

struct HeadTransform {
  float m00 = 1, m01 = 0, m10 = 0, m11 = 1;  ///< M, row-major
  float bx = 0, by = 0;                      ///< b, pixels

  /// The identity: the renderers then leave every position exactly as it was.
  bool identity() const {
    return m00 == 1 && m01 == 0 && m10 == 0 && m11 == 1 && bx == 0 && by == 0;
  }
  Vec2 apply(Vec2 p) const { return {m00 * p.x + m01 * p.y + bx, m10 * p.x + m11 * p.y + by}; }
};

/// Rotation by pose.roll and scale 1 + pose.scale about `pivot`, then the shift (dx, dy). A
/// still pose gives the identity exactly.
inline HeadTransform head_transform(const HeadPose& pose, Vec2 pivot) {
  if (pose.still()) return {};
  const float s = 1.0f + pose.scale, c = s * std::cos(pose.roll), n = s * std::sin(pose.roll);
  HeadTransform t;
  t.m00 = c;
  t.m01 = -n;
  t.m10 = n;
  t.m11 = c;
  t.bx = pivot.x + pose.dx - (c * pivot.x - n * pivot.y);
  t.by = pivot.y + pose.dy - (n * pivot.x + c * pivot.y);
  return t;
}

/// Where a node at p with head weight w goes: p + w (T(p) - p).
inline Vec2 head_move(const HeadTransform& t, float w, Vec2 p) {
  const Vec2 q = t.apply(p);
  return {p.x + w * (q.x - p.x), p.y + w * (q.y - p.y)};
}

}  // namespace talkface::core
