#include "head_ring_nodes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "face_point_nodes.hpp"

namespace talkface::core::detail {
namespace {

constexpr int kRingPoints = 24;
constexpr float kBorderClear = 8.0f;

Vec2 snap(Vec2 p) { return {std::round(p.x * 16.0f) / 16.0f, std::round(p.y * 16.0f) / 16.0f}; }

// Where the ray from c in direction (dx, dy) leaves the outline polygon: the largest t of its
// crossings with the polygon's edges (the outline is star-shaped about its centre).
float ray_exit(const std::array<Vec2, 8>& poly, Vec2 c, float dx, float dy) {
  float best = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const float ex = b.x - a.x, ey = b.y - a.y;
    const float den = dx * ey - dy * ex;
    if (std::abs(den) < 1e-9f) continue;
    const float t = ((a.x - c.x) * ey - (a.y - c.y) * ex) / den;
    const float u = ((a.x - c.x) * dy - (a.y - c.y) * dx) / den;
    if (t > 0 && u >= 0 && u <= 1) best = std::max(best, t);
  }
  return best;
}

}  // namespace

int insert_head_ring_nodes(const HeadRegion& head, const GridSettings& grid, FaceMesh& mesh) {
  mesh.head_node_begin = mesh.node_count();
  if (!mesh.feature_aware()) return 0;
  Vec2 c;
  for (const Vec2 p : head.outline) {
    c.x += p.x / float(head.outline.size());
    c.y += p.y / float(head.outline.size());
  }
  const RectF& r = mesh.mouth;
  const float cell = std::max((r.x1 - r.x0) / float(std::max(grid.mouth_cols, 1)),
                              (r.y1 - r.y0) / float(std::max(grid.mouth_rows, 1)));
  const RectF near_mouth{r.x0 - cell, r.y0 - cell, r.x1 + cell, r.y1 + cell};
  const float spacing = 0.5f * head.band, w = float(mesh.width), h = float(mesh.height);
  int inserted = 0;
  for (const float offset : {head.margin, head.margin + spacing, head.margin + head.band}) {
    for (int i = 0; i < kRingPoints; ++i) {
      const float a = 2.0f * std::numbers::pi_v<float> * float(i) / float(kRingPoints);
      const float dx = std::sin(a), dy = -std::cos(a);  // from straight up, clockwise
      const float t = ray_exit(head.outline, c, dx, dy) + offset;
      const Vec2 p = snap({c.x + t * dx, c.y + t * dy});
      if (p.x < kBorderClear || p.y < kBorderClear || p.x > w - kBorderClear ||
          p.y > h - kBorderClear)
        continue;
      if (p.x > near_mouth.x0 && p.x < near_mouth.x1 && p.y > near_mouth.y0 && p.y < near_mouth.y1)
        continue;
      bool crowded = false;
      for (const Vec2 q : mesh.nodes)
        crowded = crowded || std::hypot(q.x - p.x, q.y - p.y) < spacing / 3.0f;
      if (crowded) continue;
      const std::vector<Vec2> per_key(mesh.key_nodes.size(), p);
      inserted += insert_node(mesh, p, per_key) >= 0;
    }
  }
  return inserted;
}

}  // namespace talkface::core::detail
