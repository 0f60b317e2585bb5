#include "talkface/core/warp/fold_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/rbf_warp.hpp"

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

namespace {

// How node n's triangles fare with n displaced by dn (the others as they are in d).
struct NodeScore {
  int inverted = 0;
  float worst = 1.0f;  ///< smallest area ratio
  bool better_than(const NodeScore& o) const {
    return inverted < o.inverted || (inverted == o.inverted && worst > o.worst);
  }
};

NodeScore score_node(const FaceMesh& mesh, std::span<const Vec2> rest, std::span<const Vec2> d,
                     const std::vector<int>& triangles, int n, Vec2 dn) {
  NodeScore s;
  for (const int t : triangles) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    std::array<Vec2, 3> dt;
    for (int k = 0; k < 3; ++k) dt[std::size_t(k)] = tri[std::size_t(k)] == n ? dn : d[tri[k]];
    const float r = min_area_ratio(rest[tri[0]], rest[tri[1]], rest[tri[2]], dt[0], dt[1], dt[2]);
    s.inverted += r <= 0.0f;
    s.worst = std::min(s.worst, r);
  }
  return s;
}

// One move for the inverting triangle `bad`: the corner and the grid place of unfold_on_grid's
// rule. False when no corner has a place within max_steps that lowers its inverted count.
bool unfold_one(const FaceMesh& mesh, std::span<const Vec2> rest, std::span<Vec2> d,
                const std::vector<std::vector<int>>& of_node, const std::vector<char>& feature,
                int bad, int max_steps) {
  constexpr float kStep = 1.0f / kQ4One;
  const auto& tri = mesh.triangles[std::size_t(bad)];
  for (const char feature_pass : {char{0}, char{1}})
    for (int r = 1; r <= max_steps; ++r) {
      NodeScore best;
      int best_node = -1;
      Vec2 best_d;
      for (const int n : tri) {
        if (feature[std::size_t(n)] != feature_pass) continue;
        const std::vector<int>& tris = of_node[std::size_t(n)];
        const NodeScore now = score_node(mesh, rest, d, tris, n, d[std::size_t(n)]);
        const bool lock_x = mesh.locks[std::size_t(n)] & kLockX;
        const bool lock_y = mesh.locks[std::size_t(n)] & kLockY;
        for (int sy = -r; sy <= r; ++sy)
          for (int sx = -r; sx <= r; ++sx) {
            if (std::max(std::abs(sx), std::abs(sy)) != r) continue;  // nearer rings were tried
            if ((sx != 0 && lock_x) || (sy != 0 && lock_y)) continue;
            const Vec2 cand{d[std::size_t(n)].x + float(sx) * kStep,
                            d[std::size_t(n)].y + float(sy) * kStep};
            const NodeScore sc = score_node(mesh, rest, d, tris, n, cand);
            if (sc.inverted < now.inverted && (best_node < 0 || sc.better_than(best))) {
              best = sc;
              best_node = n;
              best_d = cand;
            }
          }
      }
      if (best_node >= 0) {
        d[std::size_t(best_node)] = best_d;
        return true;
      }
    }
  return false;
}

}  // namespace

int unfold_on_grid(const FaceMesh& mesh, std::span<const Vec2> rest, std::span<Vec2> d,
                   int max_steps) {
  int left = count_inverted_triangles(mesh, rest, d);
  if (left == 0) return 0;
  std::vector<std::vector<int>> of_node(mesh.nodes.size());
  for (int t = 0; t < mesh.triangle_count(); ++t)
    for (const int n : mesh.triangles[std::size_t(t)]) of_node[std::size_t(n)].push_back(t);
  std::vector<char> feature(mesh.nodes.size(), 0);
  for (const int f : mesh.feature_nodes)
    if (f >= 0) feature[std::size_t(f)] = 1;
  // Each move lowers `left` by at least one, so this ends after at most `left` moves.
  for (bool moved = true; moved && left > 0;) {
    moved = false;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
      const auto& tri = mesh.triangles[std::size_t(t)];
      if (min_area_ratio(rest[tri[0]], rest[tri[1]], rest[tri[2]], d[tri[0]], d[tri[1]],
                         d[tri[2]]) > 0.0f)
        continue;
      if (unfold_one(mesh, rest, d, of_node, feature, t, max_steps)) moved = true;
    }
    left = count_inverted_triangles(mesh, rest, d);
  }
  return left;
}

std::string fold_over_count(int n) {
  return std::to_string(n) + (n == 1 ? " fold-over" : " fold-overs");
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
