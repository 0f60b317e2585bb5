#pragma once
// Shared fixture data of the warp tests: the synthetic face (drawn once per test binary), its
// mesh and its displacement bank for the default warp settings, and the list of transitions.

#include <utility>
#include <vector>

#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "test_face.hpp"

namespace talkface::test {

inline const core::FaceModel& basic_face() {
  static const core::FaceModel face = make_basic_face(512);
  return face;
}

inline const core::FaceMesh& basic_mesh() {
  static const core::FaceMesh mesh = core::build_face_mesh(basic_face()).value();
  return mesh;
}

inline const core::DisplacementBank& basic_bank() {
  static const core::DisplacementBank bank =
      core::DisplacementBank::build(basic_face(), basic_mesh(), core::WarpSettings{}).value();
  return bank;
}

/// Every ordered pair (a, b), a != b, of the basic face.
inline std::vector<std::pair<int, int>> ordered_pairs() {
  std::vector<std::pair<int, int>> out;
  const int k = static_cast<int>(basic_face().keys.size());
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      if (a != b) out.emplace_back(a, b);
  return out;
}

}  // namespace talkface::test
