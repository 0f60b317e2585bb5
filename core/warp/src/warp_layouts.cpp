#include "warp_layouts.hpp"

#include <cmath>
#include <utility>

#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/warp_settings.hpp"

namespace talkface::core::detail {
namespace {

// The 1/16 px grid of every layout (face_mesh.cpp): rest positions are Q12.4 texture coordinates.
Vec2 snap(Vec2 p) { return {std::round(p.x * 16.0f) / 16.0f, std::round(p.y * 16.0f) / 16.0f}; }

}  // namespace

int layout_reference_key(const FaceModel& face) {
  const int cm = face.find_key("CM");
  return cm >= 0 ? cm : 0;
}

bool follow_warp_layouts(const FaceModel& face, FaceMesh& mesh, const std::vector<bool>& own) {
  if (!mesh.feature_aware() || face.keys.size() < 2 || mesh.key_nodes.size() != face.keys.size())
    return false;
  const int ref = layout_reference_key(face);
  const WarpSettings settings;  // the bank's default warp: its map R -> k is the layout's
  std::vector<std::vector<Vec2>> keys = mesh.key_nodes;
  const std::vector<Vec2>& rest_ref = mesh.key_nodes[std::size_t(ref)];
  for (int k = 0; k < static_cast<int>(face.keys.size()); ++k) {
    if (k == ref) continue;
    const FaceKey& key = face.keys[std::size_t(k)];
    auto d = pair_displacements(face, mesh, ref, k, settings);
    if (!d) {
      mesh.layout_note = "key layouts do not follow the warp: " + d.error().message;
      return false;
    }
    std::vector<Vec2>& out = keys[std::size_t(k)];
    for (std::size_t n = 0; n < out.size(); ++n)
      if (!own[n]) out[n] = snap({rest_ref[n].x + d.value()[n].x, rest_ref[n].y + d.value()[n].y});
    for (int f = 0; f < kFeaturePointCount; ++f)
      if (const int node = mesh.feature_nodes[std::size_t(f)]; node >= 0)
        out[std::size_t(node)] = snap(key.points[std::size_t(f)]);
    for (int t = 0; t < mesh.triangle_count(); ++t) {
      const auto& tr = mesh.triangles[std::size_t(t)];
      if (!(signed_area2(out[tr[0]], out[tr[1]], out[tr[2]]) > 0)) {
        mesh.layout_note = "key layouts do not follow the warp: key '" + key.name + "': triangle " +
                           std::to_string(t) +
                           " of the warped layout is inverted at rest; each key keeps its own";
        return false;
      }
    }
  }
  mesh.key_nodes = std::move(keys);
  mesh.layout_reference_key = ref;
  mesh.layout_note.clear();
  return true;
}

}  // namespace talkface::core::detail
