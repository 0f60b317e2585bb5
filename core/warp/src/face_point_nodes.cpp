#include "face_point_nodes.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace talkface::core::detail {
namespace {

using Tri = std::array<std::uint16_t, 3>;

// A point whose barycentric weight towards one edge is below this may be put ON that edge (if
// that does better than a three-way split): the keys' points may fall on both sides of it (the
// default face's temples straddle the grid line x = w/3 by +-9 px).
constexpr float kEdgeSplitWeight = 0.2f;
// Points nearer than this to the image border are left to the border nodes (which may only
// slide along the border, so a node there could not follow the point).
constexpr float kBorderClearance = 1.0f;
// A flip must raise the worst quality by this much (no flip-flopping on ties).
constexpr float kFlipGain = 1e-4f;

Vec2 snap(Vec2 p) { return {std::round(p.x * 16.0f) / 16.0f, std::round(p.y * 16.0f) / 16.0f}; }

float dist2(Vec2 a, Vec2 b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

// Shape quality 4 sqrt(3) area / (sum of squared edge lengths): 1 for an equilateral triangle,
// near 0 for a sliver, negative when inverted.
float shape(Vec2 a, Vec2 b, Vec2 c) {
  const float l = dist2(a, b) + dist2(b, c) + dist2(c, a);
  return l > 0 ? 2.0f * std::sqrt(3.0f) * signed_area2(a, b, c) / l : -1.0f;
}

// The worst quality of triangle (a, b, c) over the reference layout and every key's layout.
float quality(const FaceMesh& m, int a, int b, int c) {
  float q = shape(m.nodes[std::size_t(a)], m.nodes[std::size_t(b)], m.nodes[std::size_t(c)]);
  for (const auto& kn : m.key_nodes)
    q = std::min(q, shape(kn[std::size_t(a)], kn[std::size_t(b)], kn[std::size_t(c)]));
  return q;
}

// The triangle other than `skip` that holds the directed edge v -> u (the other side of u -> v),
// with its third node in `w`; -1 on the border of the mesh.
int across(const FaceMesh& m, int skip, int u, int v, int& w) {
  for (int t = 0; t < m.triangle_count(); ++t) {
    if (t == skip) continue;
    const Tri& tr = m.triangles[std::size_t(t)];
    for (int e = 0; e < 3; ++e)
      if (tr[std::size_t(e)] == v && tr[std::size_t((e + 1) % 3)] == u) {
        w = tr[std::size_t((e + 2) % 3)];
        return t;
      }
  }
  return -1;
}

Tri tri(int a, int b, int c) { return {std::uint16_t(a), std::uint16_t(b), std::uint16_t(c)}; }

// Lawson flips around node n: an edge u-v opposite n between two face triangles (n, u, v) and
// (v, u, w) becomes n-w when that raises the worse of the two qualities (over all layouts).
// The mouth grid keeps its own cells: its alignment to the lip contours is deliberate.
void flip_around(FaceMesh& m, int n) {
  for (int guard = 0; guard < 256; ++guard) {
    bool flipped = false;
    for (int t = 0; t < m.triangle_count() && !flipped; ++t) {
      if (m.regions[std::size_t(t)] != MeshRegion::Face) continue;
      const Tri& tr = m.triangles[std::size_t(t)];
      int e = 0;
      while (e < 3 && tr[std::size_t(e)] != n) ++e;
      if (e == 3) continue;
      const int u = tr[std::size_t((e + 1) % 3)], v = tr[std::size_t((e + 2) % 3)];
      int w = -1;
      const int t2 = across(m, t, u, v, w);
      if (t2 < 0 || m.regions[std::size_t(t2)] != MeshRegion::Face) continue;
      const float before = std::min(quality(m, n, u, v), quality(m, v, u, w));
      const float after = std::min(quality(m, n, u, w), quality(m, n, w, v));
      if (after > before + kFlipGain) {
        m.triangles[std::size_t(t)] = tri(n, u, w);
        m.triangles[std::size_t(t2)] = tri(n, w, v);
        flipped = true;
      }
    }
    if (!flipped) return;
  }
}

bool valid_everywhere(const FaceMesh& m) {
  for (const Tri& t : m.triangles) {
    if (!(signed_area2(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]) > 0)) return false;
    for (const auto& kn : m.key_nodes)
      if (!(signed_area2(kn[t[0]], kn[t[1]], kn[t[2]]) > 0)) return false;
  }
  return true;
}

// The worst quality of the triangles around node n over every layout.
float star_quality(const FaceMesh& m, int n) {
  float q = 2;
  for (const Tri& t : m.triangles)
    if (t[0] == n || t[1] == n || t[2] == n) q = std::min(q, quality(m, t[0], t[1], t[2]));
  return q;
}

// Puts node n (already added) into triangle t of m: split = -1 splits t in three at the node,
// split = e in 0..2 splits t's edge opposite its e-th node and the triangle across it (false
// when that edge is on the border of the mesh).
bool split(FaceMesh& m, int t, int n, int split) {
  const Tri tr = m.triangles[std::size_t(t)];
  const int e = split < 0 ? 0 : split;
  const int x = tr[std::size_t(e)], u = tr[std::size_t((e + 1) % 3)],
            v = tr[std::size_t((e + 2) % 3)];
  const MeshRegion r = m.regions[std::size_t(t)];
  if (split < 0) {  // inside: three triangles
    m.triangles[std::size_t(t)] = tri(x, u, n);
    m.triangles.push_back(tri(u, v, n));
    m.triangles.push_back(tri(v, x, n));
    m.regions.insert(m.regions.end(), 2, r);
    return true;
  }
  int y = -1;
  const int t2 = across(m, t, u, v, y);
  if (t2 < 0) return false;
  // On the edge u-v: both triangles beside it split in two, each keeping its region.
  m.triangles[std::size_t(t)] = tri(x, u, n);
  m.triangles.push_back(tri(x, n, v));
  m.regions.push_back(r);
  m.triangles[std::size_t(t2)] = tri(y, v, n);
  m.triangles.push_back(tri(y, n, u));
  m.regions.push_back(m.regions[std::size_t(t2)]);
  return true;
}

// Inserts feature point f as a node (see the header); false (mesh untouched) when it cannot.
bool insert_one(const FaceModel& face, FaceMesh& m, int f) {
  const float w = static_cast<float>(m.width), h = static_cast<float>(m.height);
  Vec2 mean;
  std::vector<Vec2> per_key;
  for (const FaceKey& k : face.keys) {
    const Vec2 p = k.points[std::size_t(f)];
    if (p.x < kBorderClearance || p.y < kBorderClearance || p.x > w - kBorderClearance ||
        p.y > h - kBorderClearance)
      return false;
    mean.x += p.x;
    mean.y += p.y;
    per_key.push_back(snap(p));
  }
  mean = snap({mean.x / static_cast<float>(face.keys.size()),
               mean.y / static_cast<float>(face.keys.size())});
  const int n = insert_node(m, mean, per_key);
  if (n < 0) return false;
  m.feature_nodes[std::size_t(f)] = n;
  return true;
}

}  // namespace

// Tries the three-way split of the triangle holding `ref` and the split of each of its edges
// the point is near, flips each, and keeps the valid one whose worst triangle around the node
// is best.
int insert_node(FaceMesh& m, Vec2 ref, std::span<const Vec2> per_key) {
  if (per_key.size() != m.key_nodes.size()) return -1;
  const MeshLocation at = locate(m, m.nodes, ref);
  if (at.triangle < 0 || m.node_count() >= 65535) return -1;
  FaceMesh base = m;  // small: a few hundred nodes per layout
  const int n = base.node_count();
  base.nodes.push_back(ref);
  base.locks.push_back(kLockNone);
  for (std::size_t k = 0; k < base.key_nodes.size(); ++k) base.key_nodes[k].push_back(per_key[k]);
  float best = 0;  // a candidate must be valid: quality > 0 everywhere
  for (int mode = -1; mode < 3; ++mode) {
    // An edge split only for an edge the point is near (relative to the triangle's height).
    if (mode >= 0 && !(at.weights[std::size_t(mode)] < kEdgeSplitWeight)) continue;
    FaceMesh c = base;
    if (!split(c, at.triangle, n, mode)) continue;
    flip_around(c, n);
    if (!valid_everywhere(c)) continue;
    const float q = star_quality(c, n);
    if (q > best) {
      best = q;
      m = std::move(c);
    }
  }
  return best > 0 ? n : -1;
}

int insert_feature_point_nodes(const FaceModel& face, FaceMesh& mesh) {
  if (!mesh.feature_aware() || mesh.key_nodes.size() != face.keys.size()) return 0;
  int inserted = 0;
  for (int f = 0; f < kFeaturePointCount; ++f)
    if (mesh.feature_nodes[std::size_t(f)] < 0) inserted += insert_one(face, mesh, f);
  return inserted;
}

}  // namespace talkface::core::detail
