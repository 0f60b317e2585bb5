#include "talkface/core/warp/cpu_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "talkface/core/warp/head_rig.hpp"

namespace talkface::core {
namespace {

struct Pt {
  std::int64_t x, y;  // Q12.4
};

// An edge a -> b of a counter-clockwise (on screen) triangle: E(p) >= 0 inside. On a shared edge
// the two triangles walk it in opposite directions; exactly one of them owns E == 0.
struct Edge {
  std::int64_t step_x, step_y, row;  // E at the first pixel centre of the box, and its steps
  static Edge make(Pt a, Pt b, std::int64_t px, std::int64_t py) {
    const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
    Edge e;
    e.step_x = -dy * kQ4One;
    e.step_y = dx * kQ4One;
    e.row = dx * (py - a.y) - dy * (px - a.x);
    const bool owns_zero = dy > 0 || (dy == 0 && dx < 0);
    if (!owns_zero) e.row -= 1;  // then E >= 0 means E > 0
    return e;
  }
};

// Calls fn(x, y, e1, e2, area) for every pixel centre inside triangle (a, b, c), where e1, e2
// are the edge values that weight b and c (barycentrics e1/area, e2/area).
template <class Fn>
void raster_triangle(Pt a, Pt b, Pt c, int width, int height, Fn&& fn) {
  const std::int64_t area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (area <= 0) return;  // inverted or degenerate: a fold, not drawn
  const std::int64_t minx = std::min({a.x, b.x, c.x}), maxx = std::max({a.x, b.x, c.x});
  const std::int64_t miny = std::min({a.y, b.y, c.y}), maxy = std::max({a.y, b.y, c.y});
  // Pixel x covers centre 16x + 8.
  int x0 = static_cast<int>((minx - 8 + 15) >> 4), x1 = static_cast<int>((maxx - 8) >> 4);
  int y0 = static_cast<int>((miny - 8 + 15) >> 4), y1 = static_cast<int>((maxy - 8) >> 4);
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width - 1);
  y1 = std::min(y1, height - 1);
  if (x0 > x1 || y0 > y1) return;
  const std::int64_t px = std::int64_t(x0) * 16 + 8, py = std::int64_t(y0) * 16 + 8;
  Edge e0 = Edge::make(b, c, px, py);  // weights a
  Edge e1 = Edge::make(c, a, px, py);  // weights b
  Edge e2 = Edge::make(a, b, px, py);  // weights c
  for (int y = y0; y <= y1; ++y) {
    std::int64_t w0 = e0.row, w1 = e1.row, w2 = e2.row;
    for (int x = x0; x <= x1; ++x) {
      if ((w0 | w1 | w2) >= 0) fn(x, y, w1, w2, area);
      w0 += e0.step_x;
      w1 += e1.step_x;
      w2 += e2.step_x;
    }
    e0.row += e0.step_y;
    e1.row += e1.step_y;
    e2.row += e2.step_y;
  }
}

// The edge bias (-1) only shifts E by one unit of Q4^2, far below a texel; barycentrics use it
// as is.
inline Pt pt(std::span<const std::int16_t> p, int n) {
  return {p[std::size_t(2 * n)], p[std::size_t(2 * n + 1)]};
}

}  // namespace

bool CpuRenderer::render(const FaceModel& face, const FaceMesh& mesh,
                         std::span<const std::int16_t> rest, const FrameDescription& d,
                         const FrameGeometry& g, ImageRgba8& out) {
  if (out.width != width_ || out.height != height_ || face.width() != width_ ||
      face.height() != height_ ||
      rest.size() != std::size_t(2 * mesh.node_count()) * face.keys.size() ||
      g.node_count != mesh.node_count())
    return false;
  std::memset(acc_.data(), 0, acc_.size() * sizeof(std::uint32_t));
  const int w = width_, h = height_;
  for (int p = 0; p < d.pass_count; ++p) {
    const PassDescription& pass = d.passes[p];
    const ImageRgba8& tex = face.keys[pass.key].image;
    const std::uint32_t bw = pass.blend_q15;
    std::span<const std::int16_t> pos = g.positions[std::size_t(p)];
    if (!d.head.identity() && mesh.has_head_rig()) {
      moved_.resize(pos.size());
      apply_head(d.head, mesh.head_weights, pos, moved_);
      pos = moved_;
    }
    const std::span<const std::int16_t> rest_k =
        rest.subspan(std::size_t(pass.key) * std::size_t(2 * mesh.node_count()),
                     std::size_t(2 * mesh.node_count()));
    for (const auto& t : mesh.triangles) {
      const Pt a = pt(pos, t[0]), b = pt(pos, t[1]), c = pt(pos, t[2]);
      const std::int64_t area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (area <= 0) continue;
      // The texture coordinate is an affine function of the pixel: u = au x + bu y + cu, in
      // 1/256 texel relative to texel centres (Q4 rest * 16 - 128). Solved once per triangle
      // in double, then stepped in 16.16 fixed point; at rest the coefficients are exact
      // integers, so a pass at rest copies its texels exactly.
      const Pt ta = pt(rest_k, t[0]), tb = pt(rest_k, t[1]), tc = pt(rest_k, t[2]);
      const double inv = 1.0 / double(area);
      const double e1x = double(b.x - a.x), e1y = double(b.y - a.y);
      const double e2x = double(c.x - a.x), e2y = double(c.y - a.y);
      // d(l1)/dX = e2y / area, d(l1)/dY = -e2x / area, d(l2)/dX = -e1y / area, d(l2)/dY = e1x /
      // area (X, Y in Q4); per pixel step that is * 16.
      const double du1 = double(tb.x - ta.x) * 16, du2 = double(tc.x - ta.x) * 16;
      const double dv1 = double(tb.y - ta.y) * 16, dv2 = double(tc.y - ta.y) * 16;
      const double l1x = e2y * inv * 16, l1y = -e2x * inv * 16, l2x = -e1y * inv * 16,
                   l2y = e1x * inv * 16;
      const double au = du1 * l1x + du2 * l2x, bu = du1 * l1y + du2 * l2y;
      const double av = dv1 * l1x + dv2 * l2x, bv = dv1 * l1y + dv2 * l2y;
      // Value at pixel (0, 0)'s centre: (8, 8) in Q4.
      const double l1o = (e2y * (8 - double(a.x)) - e2x * (8 - double(a.y))) * inv;
      const double l2o = (e1x * (8 - double(a.y)) - e1y * (8 - double(a.x))) * inv;
      const double cu = double(ta.x) * 16 - 128 + du1 * l1o + du2 * l2o;
      const double cv = double(ta.y) * 16 - 128 + dv1 * l1o + dv2 * l2o;
      constexpr double kFix = 65536.0;
      const std::int64_t su = std::llround(au * kFix), sv = std::llround(av * kFix);
      int row_y = -1;
      std::int64_t fu = 0, fv = 0;
      int next_x = 0;
      raster_triangle(a, b, c, w, h, [&](int x, int y, std::int64_t, std::int64_t, std::int64_t) {
        if (y != row_y || x != next_x) {  // start of a span: exact value, then steps
          row_y = y;
          fu = std::llround((au * x + bu * y + cu) * kFix);
          fv = std::llround((av * x + bv * y + cv) * kFix);
        } else {
          fu += su;
          fv += sv;
        }
        next_x = x + 1;
        const std::int64_t u = (fu + 32768) >> 16, v = (fv + 32768) >> 16;
        const std::int64_t ix = u >> 8, iy = v >> 8;
        const std::uint32_t fx = static_cast<std::uint32_t>(u & 255),
                            fy = static_cast<std::uint32_t>(v & 255);
        const int x0 = static_cast<int>(std::clamp<std::int64_t>(ix, 0, w - 1));
        const int y0 = static_cast<int>(std::clamp<std::int64_t>(iy, 0, h - 1));
        const int x1 = static_cast<int>(std::clamp<std::int64_t>(ix + 1, 0, w - 1));
        const int y1 = static_cast<int>(std::clamp<std::int64_t>(iy + 1, 0, h - 1));
        std::uint32_t q00, q10, q01, q11;
        std::memcpy(&q00, tex.at(x0, y0), 4);
        std::memcpy(&q10, tex.at(x1, y0), 4);
        std::memcpy(&q01, tex.at(x0, y1), 4);
        std::memcpy(&q11, tex.at(x1, y1), 4);
        // Two channels per 32-bit lane pair (bytes 0 and 2, then 1 and 3): 8-bit weights keep
        // every lane under 16 bits.
        constexpr std::uint32_t kM = 0x00FF00FFu;
        const std::uint32_t gx = 256 - fx, gy = 256 - fy;
        const std::uint32_t t02 = (((q00 & kM) * gx + (q10 & kM) * fx) >> 8) & kM;
        const std::uint32_t b02 = (((q01 & kM) * gx + (q11 & kM) * fx) >> 8) & kM;
        const std::uint32_t t13 = ((((q00 >> 8) & kM) * gx + ((q10 >> 8) & kM) * fx) >> 8) & kM;
        const std::uint32_t b13 = ((((q01 >> 8) & kM) * gx + ((q11 >> 8) & kM) * fx) >> 8) & kM;
        const std::uint32_t v02 = ((t02 * gy + b02 * fy) >> 8) & kM;
        const std::uint32_t v13 = ((t13 * gy + b13 * fy) >> 8) & kM;
        std::uint32_t* dst = acc_.data() + (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4;
        dst[0] += bw * (v02 & 255u);
        dst[1] += bw * (v13 & 255u);
        dst[2] += bw * (v02 >> 16);
        dst[3] += bw * (v13 >> 16);
      });
    }
  }
  std::uint8_t* o = out.pixels.data();
  for (std::size_t i = 0; i < acc_.size(); ++i)
    o[i] = static_cast<std::uint8_t>(std::min<std::uint32_t>((acc_[i] + (1u << 14)) >> 15, 255u));
  return true;
}

void rasterize_coverage(const FaceMesh& mesh, std::span<const std::int16_t> positions, int width,
                        int height, std::span<std::uint8_t> counts) {
  for (const auto& t : mesh.triangles)
    raster_triangle(pt(positions, t[0]), pt(positions, t[1]), pt(positions, t[2]), width, height,
                    [&](int x, int y, std::int64_t, std::int64_t, std::int64_t) {
                      std::uint8_t& c =
                          counts[std::size_t(y) * std::size_t(width) + std::size_t(x)];
                      if (c < 255) ++c;
                    });
}

double psnr(const ImageRgba8& a, const ImageRgba8& b) {
  if (a.width != b.width || a.height != b.height || a.pixels.empty()) return 0;
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = double(a.pixels[i]) - double(b.pixels[i]);
    se += d * d;
    ++n;
  }
  if (se == 0) return 999;
  return 10 * std::log10(255.0 * 255.0 / (se / double(n)));
}

}  // namespace talkface::core
