#include "talkface/core/warp/fold_check.hpp"

#include <algorithm>
#include <cmath>

namespace talkface::core {

int count_inverted_triangles(const FaceMesh& mesh, std::span<const Vec2> rest,
                             std::span<const Vec2> d) {
  int folded = 0;
  for (const auto& t : mesh.triangles)
    folded += min_area_ratio(rest[t[0]], rest[t[1]], rest[t[2]], d[t[0]], d[t[1]], d[t[2]]) <= 0.0f;
  return folded;
}

int repair_folds(const FaceMesh& mesh, std::span<const Vec2> rest, std::span<Vec2> d,
                 int iterations) {
  FaceMesh local;  // adjacency for meshes built by hand without it
  const FaceMesh* adj = &mesh;
  if (mesh.neighbour_begin.size() != mesh.nodes.size() + 1) {
    local.nodes = mesh.nodes;
    local.triangles = mesh.triangles;
    build_adjacency(local);
    adj = &local;
  }
  std::vector<char> mark(mesh.nodes.size());
  int left = count_inverted_triangles(mesh, rest, d);
  // Feature nodes are pinned for the first `iterations` sweeps; a warp that misses its own
  // feature points badly (the paper's kernel in pixels) may need them to give way, and a fold
  // is worse than a misalignment, so up to `iterations` more sweeps run with them free.
  for (int it = 0; it < 2 * iterations && left > 0; ++it) {
    const bool pin = it < iterations;
    std::fill(mark.begin(), mark.end(), 0);
    for (const auto& t : mesh.triangles)
      if (min_area_ratio(rest[t[0]], rest[t[1]], rest[t[2]], d[t[0]], d[t[1]], d[t[2]]) <=
          0.05f)  // a little margin, so that repaired ones stay repaired
        mark[t[0]] = mark[t[1]] = mark[t[2]] = 1;
    // A fold next to a pinned feature node may need its neighbourhood to give way as well:
    // after a few sweeps the smoothed patch grows by one ring of nodes every few sweeps.
    for (int grow = (pin ? it : it - iterations) / 8; grow > 0; --grow) {
      std::vector<char> wider = mark;
      for (std::size_t n = 0; n < mark.size(); ++n)
        if (mark[n])
          for (int k = adj->neighbour_begin[n]; k < adj->neighbour_begin[n + 1]; ++k)
            wider[std::size_t(adj->neighbours[std::size_t(k)])] = 1;
      mark.swap(wider);
      if (grow > 3) break;
    }
    if (pin)
      for (const int f : mesh.feature_nodes)
        if (f >= 0) mark[std::size_t(f)] = 0;
    for (std::size_t n = 0; n < d.size(); ++n) {
      const int b0 = adj->neighbour_begin[n], b1 = adj->neighbour_begin[n + 1];
      if (!mark[n] || b1 == b0) continue;
      Vec2 mean;
      for (int k = b0; k < b1; ++k) {
        mean.x += d[std::size_t(adj->neighbours[std::size_t(k)])].x;
        mean.y += d[std::size_t(adj->neighbours[std::size_t(k)])].y;
      }
      mean.x /= static_cast<float>(b1 - b0);
      mean.y /= static_cast<float>(b1 - b0);
      // Half way while pinned; all the way once the feature nodes are free (the last resort).
      const float w = pin ? 0.5f : 1.0f;
      d[n].x += w * (mean.x - d[n].x);
      d[n].y += w * (mean.y - d[n].y);
    }
    apply_locks(mesh, d);
    left = count_inverted_triangles(mesh, rest, d);
  }
  return left;
}

Result<std::vector<Vec2>> pair_displacements(const FaceModel& face, const FaceMesh& mesh, int key_a,
                                             int key_b, const WarpSettings& s) {
  std::vector<Vec2> d(mesh.nodes.size());
  if (key_a == key_b) return d;  // identity: exactly nothing moves
  auto warp = RbfWarp::solve(face, key_a, key_b, s);
  if (!warp) return warp.error();
  const auto rest = mesh.rest(key_a);
  for (std::size_t n = 0; n < d.size(); ++n) d[n] = warp.value().displacement(rest[n]);
  apply_locks(mesh, d);
  if (s.repair_folds) repair_folds(mesh, rest, d, s.repair_iterations);
  return d;
}

Result<int> count_fold_overs(const FaceModel& face, int key_a, int key_b, const WarpSettings& s) {
  if (Status v = validate_face(face); !v) return v.error();
  const int k = static_cast<int>(face.keys.size());
  if (key_a < 0 || key_a >= k || key_b < 0 || key_b >= k)
    return Error{"fold check: key index out of range (" + std::to_string(key_a) + ", " +
                 std::to_string(key_b) + " of " + std::to_string(k) + " keys)"};
  auto mesh = build_face_mesh(face);
  if (!mesh) return mesh.error();
  auto d = pair_displacements(face, mesh.value(), key_a, key_b, s);
  if (!d) return d.error();
  return count_inverted_triangles(mesh.value(), mesh.value().rest(key_a), d.value());
}

Result<FoldSummary> check_fold_overs(const FaceModel& face, const WarpSettings& s) {
  if (Status v = validate_face(face); !v) return v.error();
  auto mesh = build_face_mesh(face);
  if (!mesh) return mesh.error();
  FoldSummary out;
  const int k = static_cast<int>(face.keys.size());
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      if (a == b) continue;
      auto d = pair_displacements(face, mesh.value(), a, b, s);
      if (!d) return d.error();
      const int n = count_inverted_triangles(mesh.value(), mesh.value().rest(a), d.value());
      ++out.pairs_checked;
      if (n > 0) {
        ++out.pairs_folded;
        out.triangles_folded += n;
        out.folded.push_back({a, b, n});
      }
    }
  return out;
}

std::string FoldSummary::message(const FaceModel& face) const {
  std::string m = "face '" + face.name + "': ";
  if (folded.empty())
    return m + "no fold-overs in " + std::to_string(pairs_checked) + " ordered pairs";
  m += std::to_string(pairs_folded) + " of " + std::to_string(pairs_checked) +
       " ordered pairs fold (";
  for (std::size_t i = 0; i < folded.size(); ++i) {
    if (i) m += ", ";
    m += face.keys[static_cast<std::size_t>(folded[i].key_a)].name + "->" +
         face.keys[static_cast<std::size_t>(folded[i].key_b)].name + ": " +
         std::to_string(folded[i].triangles) + " triangles";
  }
  return m + ")";
}

}  // namespace talkface::core
