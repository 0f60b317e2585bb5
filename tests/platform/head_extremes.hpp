#pragma once
// The head transform at its extremes (head_pose.hpp's bounds), for the fold checks of the head
// rig: roll -2°, 0, 2°; scale -1 %, 0, 1 %; shift 0 or 1.5 % of the face height in each of 8
// directions; every combination (81, the still pose among them).
#include <cmath>
#include <vector>

#include "talkface/core/head_pose.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace talkface::test {

struct HeadExtreme {
  core::HeadPose pose;
  core::HeadTransform transform;
};

inline std::vector<HeadExtreme> head_extremes(const core::FaceMesh& m) {
  const float roll_max = core::kHeadMaxRollDegrees * float(M_PI / 180.0);
  const float shift = core::kHeadMaxShiftFraction * m.head_height;
  std::vector<HeadExtreme> out;
  for (const float roll : {-roll_max, 0.0f, roll_max})
    for (const float scale : {-core::kHeadMaxScale, 0.0f, core::kHeadMaxScale})
      for (int dir = -1; dir < 8; ++dir) {
        const float a = float(dir) * float(M_PI) / 4;
        const float dx = dir < 0 ? 0 : shift * std::cos(a), dy = dir < 0 ? 0 : shift * std::sin(a);
        const core::HeadPose p{roll, dx, dy, scale};
        out.push_back({p, core::head_transform(p, m.head_pivot)});
      }
  return out;
}

}  // namespace talkface::test
