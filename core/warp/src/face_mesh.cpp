#include "talkface/core/warp/face_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "face_point_nodes.hpp"
#include "head_ring_nodes.hpp"
#include "mouth_layout.hpp"
#include "warp_layouts.hpp"

namespace talkface::core {
namespace {

// The mouth region keeps this far inside the image so that the frame U \ R never collapses.
constexpr float kMouthInset = 2.0f;

// Q12.4 grid (1/16 px): rest positions are texture coordinates, exact in the fixed-point path too.
Vec2 snap(Vec2 p) { return {std::round(p.x * 16.0f) / 16.0f, std::round(p.y * 16.0f) / 16.0f}; }

struct Builder {
  FaceMesh& mesh;
  std::map<std::pair<int, int>, std::uint16_t> face_index;  // face grid (i, j) -> node

  std::uint16_t add(Vec2 p) {
    p = snap(p);
    mesh.nodes.push_back(p);
    std::uint8_t lock = kLockNone;
    if (p.x <= 0.0f || p.x >= static_cast<float>(mesh.width)) lock |= kLockX;
    if (p.y <= 0.0f || p.y >= static_cast<float>(mesh.height)) lock |= kLockY;
    mesh.locks.push_back(lock);
    return static_cast<std::uint16_t>(mesh.nodes.size() - 1);
  }
  void tri(std::uint16_t a, std::uint16_t b, std::uint16_t c, MeshRegion r) {
    const Vec2 pa = mesh.nodes[a], pb = mesh.nodes[b], pc = mesh.nodes[c];
    if (signed_area2(pa, pb, pc) < 0) std::swap(b, c);
    mesh.triangles.push_back({a, b, c});
    mesh.regions.push_back(r);
  }
};

// Zips two chains of nodes that lie on two parallel lines, both ordered the same way, into
// triangles: each triangle takes two neighbours of one chain and one node of the other, so the
// strip between the lines is tiled exactly. Advances by the normalised position along each chain
// to keep the triangles well shaped.
void zip(Builder& b, const std::vector<std::uint16_t>& outer,
         const std::vector<std::uint16_t>& inner, bool along_x) {
  auto coord = [&](std::uint16_t n) { return along_x ? b.mesh.nodes[n].x : b.mesh.nodes[n].y; };
  auto param = [&](const std::vector<std::uint16_t>& ch, std::size_t k) {
    const float a = coord(ch.front()), e = coord(ch.back());
    return (coord(ch[k]) - a) / (e - a);
  };
  std::size_t i = 0, j = 0;
  while (i + 1 < outer.size() || j + 1 < inner.size()) {
    const bool take_outer = j + 1 >= inner.size() ||
                            (i + 1 < outer.size() && param(outer, i + 1) <= param(inner, j + 1));
    if (take_outer) {
      b.tri(outer[i], outer[i + 1], inner[j], MeshRegion::Face);
      ++i;
    } else {
      b.tri(outer[i], inner[j + 1], inner[j], MeshRegion::Face);
      ++j;
    }
  }
}

float seg_dist(Vec2 p, Vec2 a, Vec2 b) {
  const float vx = b.x - a.x, vy = b.y - a.y;
  const float l2 = vx * vx + vy * vy;
  float t = l2 > 0 ? ((p.x - a.x) * vx + (p.y - a.y) * vy) / l2 : 0.0f;
  t = std::clamp(t, 0.0f, 1.0f);
  return std::hypot(p.x - (a.x + t * vx), p.y - (a.y + t * vy));
}

// Edges used by exactly one triangle of a region: that region's border.
std::vector<std::pair<int, int>> region_border(const FaceMesh& m, MeshRegion r) {
  std::map<std::pair<int, int>, int> count;
  for (int t = 0; t < m.triangle_count(); ++t) {
    if (m.regions[t] != r) continue;
    for (int e = 0; e < 3; ++e) {
      int a = m.triangles[t][e], c = m.triangles[t][(e + 1) % 3];
      if (a > c) std::swap(a, c);
      ++count[{a, c}];
    }
  }
  std::vector<std::pair<int, int>> out;
  for (const auto& [e, n] : count) {
    if (n != 1) continue;
    // The image border is not where the two grids meet.
    const Vec2 a = m.nodes[e.first], c = m.nodes[e.second];
    const bool on_image_border = (m.locks[e.first] & m.locks[e.second] & kLockX && a.x == c.x) ||
                                 (m.locks[e.first] & m.locks[e.second] & kLockY && a.y == c.y);
    if (!on_image_border) out.push_back(e);
  }
  return out;
}

}  // namespace

RectF mouth_region(const FaceModel& face, const GridSettings& grid) {
  RectF r{1e30f, 1e30f, -1e30f, -1e30f};
  auto grow = [&](Vec2 p) {
    r.x0 = std::min(r.x0, p.x);
    r.y0 = std::min(r.y0, p.y);
    r.x1 = std::max(r.x1, p.x);
    r.y1 = std::max(r.y1, p.y);
  };
  for (const FaceKey& k : face.keys) {
    for (int i = 0; i < kLipPointCount; ++i) grow(k.points[i]);
    // The jaw and the chin move with the lower lip: the fine grid must carry them too.
    for (FeaturePoint f : {FeaturePoint::JawLeft, FeaturePoint::JawRight, FeaturePoint::Chin})
      grow(k.points[static_cast<int>(f)]);
  }
  const float w = static_cast<float>(face.width()), h = static_cast<float>(face.height());
  const float m = grid.mouth_margin * h;
  r = {r.x0 - m, r.y0 - m, r.x1 + m, r.y1 + m};
  // A side within one mouth cell of the image border goes onto it: a thinner strip of face
  // cells there would be slivers that the jaw's motion folds.
  const float cell = std::max((r.x1 - r.x0) / static_cast<float>(std::max(grid.mouth_cols, 1)),
                              (r.y1 - r.y0) / static_cast<float>(std::max(grid.mouth_rows, 1)));
  r.x0 = r.x0 < cell ? 0.0f : std::clamp(r.x0, kMouthInset, w - kMouthInset);
  r.y0 = r.y0 < cell ? 0.0f : std::clamp(r.y0, kMouthInset, h - kMouthInset);
  r.x1 = r.x1 > w - cell ? w : std::clamp(r.x1, kMouthInset, w - kMouthInset);
  r.y1 = r.y1 > h - cell ? h : std::clamp(r.y1, kMouthInset, h - kMouthInset);
  return r;
}

Result<FaceMesh> build_face_mesh(const FaceModel& face) { return build_face_mesh(face, face.grid); }

namespace {

// The steps of build_face_mesh, in its order (the order fixes the node and triangle numbering).

Status check_grid(const FaceModel& face, const GridSettings& g) {
  if (face.keys.empty()) return Error{"face mesh: face '" + face.name + "' has no keys"};
  if (g.face_cols < 1 || g.face_rows < 1 || g.mouth_cols < 1 || g.mouth_rows < 1)
    return Error{"face mesh: cell counts must be positive (face " + std::to_string(g.face_cols) +
                 "x" + std::to_string(g.face_rows) + ", mouth " + std::to_string(g.mouth_cols) +
                 "x" + std::to_string(g.mouth_rows) + ")"};
  return {};
}

// The mouth grid over R: cols x rows cells of cw x ch px, nodes numbered row-major from begin.
struct MouthCells {
  RectF r;
  int cols = 0, rows = 0;
  float cw = 0, ch = 0;
  int begin = 0;
  MouthCells(RectF region, const GridSettings& g)
      : r(region),
        cols(g.mouth_cols),
        rows(g.mouth_rows),
        cw((region.x1 - region.x0) / static_cast<float>(g.mouth_cols)),
        ch((region.y1 - region.y0) / static_cast<float>(g.mouth_rows)) {}
  std::uint16_t id(int i, int j) const {
    return static_cast<std::uint16_t>(begin + j * (cols + 1) + i);
  }
  int node_count() const { return (cols + 1) * (rows + 1); }
};

Status check_mouth_cells(const MouthCells& m, const GridSettings& g) {
  if (!(m.cw >= 1.0f && m.ch >= 1.0f))
    return Error{"face mesh: mouth region " + std::to_string(m.r.x1 - m.r.x0) + "x" +
                 std::to_string(m.r.y1 - m.r.y0) + " px is too small for " +
                 std::to_string(m.cols) + "x" + std::to_string(m.rows) + " cells"};
  const std::size_t total =
      std::size_t(g.face_cols + 1) * std::size_t(g.face_rows + 1) + std::size_t(m.node_count());
  if (total > 65535) return Error{"face mesh: more than 65535 nodes"};
  return {};
}

// The face grid's lines and the block U = cells [i0, i1) x [j0, j1) removed around R.
struct FaceGrid {
  std::vector<float> xs, ys;
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  bool in_hole(int i, int j) const { return i >= i0 && i < i1 && j >= j0 && j < j1; }
  RectF hole() const {
    return {xs[std::size_t(i0)], ys[std::size_t(j0)], xs[std::size_t(i1)], ys[std::size_t(j1)]};
  }
};

// U: whole face cells, R strictly inside with at least a mouth cell of clearance (or the image
// border), so that the frame's triangles are not slivers.
FaceGrid plan_face_grid(const FaceMesh& mesh, const GridSettings& g, const MouthCells& m) {
  FaceGrid f;
  f.xs.resize(std::size_t(g.face_cols + 1));
  f.ys.resize(std::size_t(g.face_rows + 1));
  for (int i = 0; i <= g.face_cols; ++i)
    f.xs[std::size_t(i)] =
        static_cast<float>(mesh.width) * static_cast<float>(i) / static_cast<float>(g.face_cols);
  for (int j = 0; j <= g.face_rows; ++j)
    f.ys[std::size_t(j)] =
        static_cast<float>(mesh.height) * static_cast<float>(j) / static_cast<float>(g.face_rows);
  const float clear = std::max(m.cw, m.ch);
  const RectF& R = m.r;
  f.i1 = g.face_cols;
  f.j1 = g.face_rows;
  for (int i = 0; i <= g.face_cols; ++i)
    if (f.xs[std::size_t(i)] <= R.x0 - clear) f.i0 = i;
  for (int i = g.face_cols; i >= 0; --i)
    if (f.xs[std::size_t(i)] >= R.x1 + clear) f.i1 = i;
  for (int j = 0; j <= g.face_rows; ++j)
    if (f.ys[std::size_t(j)] <= R.y0 - clear) f.j0 = j;
  for (int j = g.face_rows; j >= 0; --j)
    if (f.ys[std::size_t(j)] >= R.y1 + clear) f.j1 = j;
  return f;
}

std::uint16_t face_node(Builder& b, const FaceGrid& f, int i, int j) {
  auto it = b.face_index.find({i, j});
  if (it != b.face_index.end()) return it->second;
  const std::uint16_t n = b.add({f.xs[std::size_t(i)], f.ys[std::size_t(j)]});
  b.face_index[{i, j}] = n;
  return n;
}

void add_face_cells(Builder& b, const FaceGrid& f, const GridSettings& g) {
  for (int j = 0; j < g.face_rows; ++j)
    for (int i = 0; i < g.face_cols; ++i) {
      if (f.in_hole(i, j)) continue;
      const auto n00 = face_node(b, f, i, j), n10 = face_node(b, f, i + 1, j);
      const auto n01 = face_node(b, f, i, j + 1), n11 = face_node(b, f, i + 1, j + 1);
      b.tri(n00, n10, n11, MeshRegion::Face);
      b.tri(n00, n11, n01, MeshRegion::Face);
    }
}

// The frame U \ R, side by side (top, bottom, left, right): U's nodes and R's ring nodes along
// each side. A side of R on the image border coincides with U's: no trapezoid, no nodes.
struct Frame {
  std::array<bool, 4> open{};
  std::array<std::vector<std::uint16_t>, 4> outer, inner;
};

// U's border nodes (some exist already from the cells around U) on the open sides.
Frame frame_outer_sides(Builder& b, const FaceGrid& f, const RectF& R) {
  const float fw = static_cast<float>(b.mesh.width), fh = static_cast<float>(b.mesh.height);
  Frame fr;
  fr.open = {R.y0 > 0, R.y1<fh, R.x0> 0, R.x1 < fw};
  if (fr.open[0])
    for (int i = f.i0; i <= f.i1; ++i) fr.outer[0].push_back(face_node(b, f, i, f.j0));
  if (fr.open[1])
    for (int i = f.i0; i <= f.i1; ++i) fr.outer[1].push_back(face_node(b, f, i, f.j1));
  if (fr.open[2])
    for (int j = f.j0; j <= f.j1; ++j) fr.outer[2].push_back(face_node(b, f, f.i0, j));
  if (fr.open[3])
    for (int j = f.j0; j <= f.j1; ++j) fr.outer[3].push_back(face_node(b, f, f.i1, j));
  return fr;
}

// The mouth grid's reference nodes: the regular grid over R, or with a plan the lines through
// the anchors' mean positions (the ring is then that of every key).
void add_mouth_nodes(Builder& b, MouthCells& m, const detail::MouthLayoutPlan* plan) {
  m.begin = b.mesh.node_count();
  b.mesh.mouth_node_begin = m.begin;
  for (int j = 0; j <= m.rows; ++j)
    for (int i = 0; i <= m.cols; ++i) {
      // Exact ends, so that the ring sits on R whatever the rounding of the steps.
      float x = i == m.cols ? m.r.x1 : m.r.x0 + m.cw * static_cast<float>(i);
      float y = j == m.rows ? m.r.y1 : m.r.y0 + m.ch * static_cast<float>(j);
      if (plan) {
        x = plan->line_x[std::size_t(i)];
        y = plan->line_y[std::size_t(j)];
      }
      b.add({x, y});
    }
  b.mesh.mouth_node_end = b.mesh.node_count();
}

// Each key's rest positions of every node so far: the shared ones, with that key's own mouth
// layout (mouth_layout.hpp). Empty without a plan or when the layout fails.
std::vector<std::vector<Vec2>> key_layouts(const FaceModel& face, const FaceMesh& mesh,
                                           const MouthCells& m,
                                           const detail::MouthLayoutPlan* plan) {
  std::vector<std::vector<Vec2>> keys;
  std::vector<std::vector<Vec2>> mouth_layouts;
  if (!plan || !detail::layout_mouth(face, m.r, *plan, mouth_layouts)) return keys;
  keys.assign(face.keys.size(), mesh.nodes);
  for (std::size_t k = 0; k < keys.size(); ++k)
    for (int n = 0; n < m.node_count(); ++n)
      keys[k][std::size_t(m.begin + n)] = snap(mouth_layouts[k][std::size_t(n)]);
  return keys;
}

// Each cell is split along the diagonal that keeps the smaller triangle largest over the keys
// (a curvilinear cell near a mouth corner may be far from square).
void add_mouth_cells(Builder& b, const MouthCells& m, const std::vector<std::vector<Vec2>>& keys) {
  const FaceMesh& mesh = b.mesh;
  auto worst_area = [&](std::uint16_t p, std::uint16_t q, std::uint16_t r) {
    float mn = signed_area2(mesh.nodes[p], mesh.nodes[q], mesh.nodes[r]);
    for (const auto& kn : keys) mn = std::min(mn, signed_area2(kn[p], kn[q], kn[r]));
    return mn;
  };
  for (int j = 0; j < m.rows; ++j)
    for (int i = 0; i < m.cols; ++i) {
      const auto n00 = m.id(i, j), n10 = m.id(i + 1, j), n01 = m.id(i, j + 1),
                 n11 = m.id(i + 1, j + 1);
      const float da = std::min(worst_area(n00, n11, n10), worst_area(n00, n01, n11));
      const float db = std::min(worst_area(n00, n01, n10), worst_area(n10, n01, n11));
      // (y down: (n00, n01, n11) is counter-clockwise on screen, as b.tri orders them anyway.)
      if (db > da) {
        b.tri(n00, n10, n01, MeshRegion::Mouth);
        b.tri(n10, n11, n01, MeshRegion::Mouth);
      } else {
        b.tri(n00, n10, n11, MeshRegion::Mouth);
        b.tri(n00, n11, n01, MeshRegion::Mouth);
      }
    }
}

// The trapezoids of the frame: U's side nodes zipped to R's ring nodes of the same side.
void zip_frame(Builder& b, Frame& fr, const MouthCells& m) {
  for (int i = 0; i <= m.cols; ++i) fr.inner[0].push_back(m.id(i, 0));
  for (int i = 0; i <= m.cols; ++i) fr.inner[1].push_back(m.id(i, m.rows));
  for (int j = 0; j <= m.rows; ++j) fr.inner[2].push_back(m.id(0, j));
  for (int j = 0; j <= m.rows; ++j) fr.inner[3].push_back(m.id(m.cols, j));
  for (std::size_t side = 0; side < 4; ++side)
    if (fr.open[side]) zip(b, fr.outer[side], fr.inner[side], side < 2);
}

// The feature-aware layout is kept only if every key's mesh is valid at rest (it is for faces
// whose points are in anatomical order); otherwise every key uses the regular grid.
bool valid_at_rest(const FaceMesh& mesh, const std::vector<std::vector<Vec2>>& keys) {
  if (keys.empty()) return false;
  for (const auto& kn : keys)
    for (const auto& t : mesh.triangles)
      if (!(signed_area2(kn[t[0]], kn[t[1]], kn[t[2]]) > 0)) return false;
  return true;
}

// Takes the key layouts, names the mouth grid's feature nodes and, if asked, inserts nodes for
// the points outside it (forehead, temples, cheeks, nose).
void adopt_key_layouts(const FaceModel& face, const GridSettings& g, const MouthCells& m,
                       const detail::MouthLayoutPlan& plan, std::vector<std::vector<Vec2>> keys,
                       FaceMesh& mesh) {
  mesh.key_nodes = std::move(keys);
  const auto slots = detail::feature_slots(plan);
  for (int f = 0; f < kFeaturePointCount; ++f)
    if (slots[std::size_t(f)][0] >= 0)
      mesh.feature_nodes[std::size_t(f)] = m.id(slots[std::size_t(f)][0], slots[std::size_t(f)][1]);
  if (g.face_point_nodes) detail::insert_feature_point_nodes(face, mesh);
}

// The mouth grid's lip block (corner columns x outer-lip rows, mouth_layout.hpp): the nodes that
// keep each key's own layout when the others follow the warp (warp_layouts.hpp says why).
std::vector<bool> lip_block(const FaceMesh& mesh, const MouthCells& m,
                            const detail::MouthLayoutPlan& plan) {
  std::vector<bool> own(mesh.nodes.size(), false);
  for (int j = plan.row[1]; j <= plan.row[5]; ++j)
    for (int i = plan.col[2]; i <= plan.col[6]; ++i) own[m.id(i, j)] = true;
  return own;
}

}  // namespace

Result<FaceMesh> build_face_mesh(const FaceModel& face, const GridSettings& g) {
  if (Status st = check_grid(face, g); !st) return st.error();
  FaceMesh mesh;
  mesh.width = face.width();
  mesh.height = face.height();
  mesh.mouth = mouth_region(face, g);
  MouthCells m(mesh.mouth, g);
  if (Status st = check_mouth_cells(m, g); !st) return st.error();

  Builder b{mesh, {}};
  const FaceGrid grid = plan_face_grid(mesh, g, m);
  mesh.face_hole = grid.hole();
  add_face_cells(b, grid, g);
  Frame frame = frame_outer_sides(b, grid, mesh.mouth);
  const auto plan = detail::plan_mouth_layout(face, mesh.mouth, m.cols, m.rows);
  add_mouth_nodes(b, m, plan ? &*plan : nullptr);
  auto keys = key_layouts(face, mesh, m, plan ? &*plan : nullptr);
  add_mouth_cells(b, m, keys);
  zip_frame(b, frame, m);
  if (valid_at_rest(mesh, keys))
    adopt_key_layouts(face, g, m, *plan, std::move(keys), mesh);
  else if (plan)
    mesh.layout_note =
        "a key's own mouth layout is inverted at rest: every key uses the regular grid";
  mesh.head_node_begin = mesh.node_count();
  if (const auto head = head_region(face)) {
    if (g.head_ring_nodes) detail::insert_head_ring_nodes(*head, g, mesh);
    set_head_weights(*head, mesh);
  }
  build_adjacency(mesh);
  // Last: the warp moves every node there is, so all of them must be in place.
  if (g.warp_layouts && plan) detail::follow_warp_layouts(face, mesh, lip_block(mesh, m, *plan));
  return mesh;
}

void build_adjacency(FaceMesh& mesh) {
  std::vector<std::vector<int>> nb(mesh.nodes.size());
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[std::size_t(e)], c = t[std::size_t((e + 1) % 3)];
      if (std::find(nb[std::size_t(a)].begin(), nb[std::size_t(a)].end(), c) ==
          nb[std::size_t(a)].end())
        nb[std::size_t(a)].push_back(c);
      if (std::find(nb[std::size_t(c)].begin(), nb[std::size_t(c)].end(), a) ==
          nb[std::size_t(c)].end())
        nb[std::size_t(c)].push_back(a);
    }
  mesh.neighbour_begin.assign(1, 0);
  mesh.neighbours.clear();
  for (const auto& v : nb) {
    mesh.neighbours.insert(mesh.neighbours.end(), v.begin(), v.end());
    mesh.neighbour_begin.push_back(static_cast<int>(mesh.neighbours.size()));
  }
}

void apply_locks(const FaceMesh& mesh, std::span<Vec2> d) {
  for (std::size_t n = 0; n < d.size(); ++n) {
    if (mesh.locks[n] & kLockX) d[n].x = 0;
    if (mesh.locks[n] & kLockY) d[n].y = 0;
  }
}

MeshLocation locate(const FaceMesh& mesh, std::span<const Vec2> rest, Vec2 p) {
  MeshLocation best;
  float best_min = -1e30f;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const auto& tr = mesh.triangles[t];
    const Vec2 a = rest[tr[0]], b = rest[tr[1]], c = rest[tr[2]];
    const float area = signed_area2(a, b, c);
    const std::array<float, 3> w{signed_area2(p, b, c) / area, signed_area2(a, p, c) / area,
                                 signed_area2(a, b, p) / area};
    const float mn = std::min({w[0], w[1], w[2]});
    // The triangle where p is deepest inside (mn >= 0 inside); ties on shared edges are harmless.
    if (mn > best_min) {
      best_min = mn;
      best.triangle = t;
      best.weights = w;
    }
  }
  if (best_min < -1e-4f) best.triangle = -1;
  return best;
}

Vec2 interpolate(const FaceMesh& mesh, const MeshLocation& at, std::span<const Vec2> d) {
  if (at.triangle < 0) return {};
  const auto& tr = mesh.triangles[static_cast<std::size_t>(at.triangle)];
  Vec2 out;
  for (int k = 0; k < 3; ++k) {
    out.x += at.weights[k] * d[tr[k]].x;
    out.y += at.weights[k] * d[tr[k]].y;
  }
  return out;
}

float max_border_gap(const FaceMesh& mesh, std::span<const Vec2> pos) {
  const auto mouth = region_border(mesh, MeshRegion::Mouth);
  const auto face = region_border(mesh, MeshRegion::Face);
  auto one_way = [&](const std::vector<std::pair<int, int>>& from,
                     const std::vector<std::pair<int, int>>& to) {
    float worst = 0;
    constexpr int kSamples = 8;
    for (const auto& [a, c] : from)
      for (int s = 0; s <= kSamples; ++s) {
        const float t = static_cast<float>(s) / kSamples;
        const Vec2 p{pos[a].x + t * (pos[c].x - pos[a].x), pos[a].y + t * (pos[c].y - pos[a].y)};
        float best = 1e30f;
        for (const auto& [u, v] : to) best = std::min(best, seg_dist(p, pos[u], pos[v]));
        worst = std::max(worst, best);
      }
    return worst;
  };
  if (mouth.empty() || face.empty()) return 1e30f;
  return std::max(one_way(mouth, face), one_way(face, mouth));
}

}  // namespace talkface::core
