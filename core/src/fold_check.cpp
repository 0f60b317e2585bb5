#include "talkface/core/fold_check.hpp"

#include <algorithm>
#include <cmath>

namespace talkface::core {
namespace {

float cross(float ax, float ay, float bx, float by) { return ax * by - ay * bx; }

// Neighbour lists from the triangles (each undirected edge once per side).
std::vector<std::vector<int>> neighbours(const FaceMesh& mesh) {
  std::vector<std::vector<int>> nb(mesh.nodes.size());
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      if (std::find(nb[a].begin(), nb[a].end(), b) == nb[a].end()) nb[a].push_back(b);
      if (std::find(nb[b].begin(), nb[b].end(), a) == nb[b].end()) nb[b].push_back(a);
    }
  return nb;
}

}  // namespace

float min_area_ratio(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 d0, Vec2 d1, Vec2 d2) {
  const float e1x = p1.x - p0.x, e1y = p1.y - p0.y, e2x = p2.x - p0.x, e2y = p2.y - p0.y;
  const float f1x = d1.x - d0.x, f1y = d1.y - d0.y, f2x = d2.x - d0.x, f2y = d2.y - d0.y;
  const double a0 = cross(e1x, e1y, e2x, e2y);
  const double a1 = double(cross(e1x, e1y, f2x, f2y)) + double(cross(f1x, f1y, e2x, e2y));
  const double a2 = cross(f1x, f1y, f2x, f2y);
  double mn = std::min(a0, a0 + a1 + a2);
  if (a2 > 0) {
    const double c = -a1 / (2 * a2);
    if (c > 0 && c < 1) mn = std::min(mn, a0 + c * (a1 + c * a2));
  }
  return a0 > 0 ? static_cast<float>(mn / a0) : -1.0f;
}

int count_inverted_triangles(const FaceMesh& mesh, std::span<const Vec2> d) {
  int folded = 0;
  for (const auto& t : mesh.triangles)
    if (min_area_ratio(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]], d[t[0]], d[t[1]],
                       d[t[2]]) <= 0.0f)
      ++folded;
  return folded;
}

int repair_folds(const FaceMesh& mesh, std::span<Vec2> d, int iterations) {
  const auto nb = neighbours(mesh);
  std::vector<char> mark(mesh.nodes.size());
  int left = count_inverted_triangles(mesh, d);
  for (int it = 0; it < iterations && left > 0; ++it) {
    std::fill(mark.begin(), mark.end(), 0);
    for (const auto& t : mesh.triangles)
      if (min_area_ratio(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]], d[t[0]], d[t[1]],
                         d[t[2]]) <= 0.05f)  // a little margin, so that repaired ones stay repaired
        mark[t[0]] = mark[t[1]] = mark[t[2]] = 1;
    for (std::size_t n = 0; n < d.size(); ++n) {
      if (!mark[n] || nb[n].empty()) continue;
      Vec2 mean;
      for (int m : nb[n]) {
        mean.x += d[m].x;
        mean.y += d[m].y;
      }
      mean.x /= static_cast<float>(nb[n].size());
      mean.y /= static_cast<float>(nb[n].size());
      d[n].x = 0.5f * (d[n].x + mean.x);
      d[n].y = 0.5f * (d[n].y + mean.y);
    }
    apply_locks(mesh, d);
    left = count_inverted_triangles(mesh, d);
  }
  return left;
}

Result<std::vector<Vec2>> pair_displacements(const FaceModel& face, const FaceMesh& mesh,
                                             int key_a, int key_b, const WarpSettings& s) {
  std::vector<Vec2> d(mesh.nodes.size());
  if (key_a == key_b) return d;  // identity: exactly nothing moves
  auto warp = RbfWarp::solve(face, key_a, key_b, s);
  if (!warp) return warp.error();
  for (std::size_t n = 0; n < d.size(); ++n) d[n] = warp.value().displacement(mesh.nodes[n]);
  apply_locks(mesh, d);
  if (s.repair_folds) repair_folds(mesh, d, s.repair_iterations);
  return d;
}

Result<int> count_fold_overs(const FaceModel& face, int key_a, int key_b, const WarpSettings& s) {
  if (Status v = validate_face(face); !v) return v.error;
  const int k = static_cast<int>(face.keys.size());
  if (key_a < 0 || key_a >= k || key_b < 0 || key_b >= k)
    return Error{"fold check: key index out of range (" + std::to_string(key_a) + ", " +
                 std::to_string(key_b) + " of " + std::to_string(k) + " keys)"};
  auto mesh = build_face_mesh(face);
  if (!mesh) return mesh.error();
  auto d = pair_displacements(face, mesh.value(), key_a, key_b, s);
  if (!d) return d.error();
  return count_inverted_triangles(mesh.value(), d.value());
}

Result<FoldSummary> check_fold_overs(const FaceModel& face, const WarpSettings& s) {
  if (Status v = validate_face(face); !v) return v.error;
  auto mesh = build_face_mesh(face);
  if (!mesh) return mesh.error();
  FoldSummary out;
  const int k = static_cast<int>(face.keys.size());
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      if (a == b) continue;
      auto d = pair_displacements(face, mesh.value(), a, b, s);
      if (!d) return d.error();
      const int n = count_inverted_triangles(mesh.value(), d.value());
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
  if (folded.empty()) return m + "no fold-overs in " + std::to_string(pairs_checked) + " ordered pairs";
  m += std::to_string(pairs_folded) + " of " + std::to_string(pairs_checked) + " ordered pairs fold (";
  for (std::size_t i = 0; i < folded.size(); ++i) {
    if (i) m += ", ";
    m += face.keys[static_cast<std::size_t>(folded[i].key_a)].name + "->" +
         face.keys[static_cast<std::size_t>(folded[i].key_b)].name + ": " +
         std::to_string(folded[i].triangles) + " triangles";
  }
  return m + ")";
}

}  // namespace talkface::core
