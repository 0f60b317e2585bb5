#include "talkface/core/cpu_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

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
inline Pt pt(std::span<const std::int16_t> p, int n) { return {p[std::size_t(2 * n)], p[std::size_t(2 * n + 1)]}; }

}  // namespace

bool CpuRenderer::render(const FaceModel& face, const FaceMesh& mesh,
                         std::span<const std::int16_t> rest, const FrameDescription& d,
                         const FrameGeometry& g, ImageRgba8& out) {
  if (out.width != width_ || out.height != height_ || face.width() != width_ ||
      face.height() != height_ || rest.size() != std::size_t(2 * mesh.node_count()) ||
      g.node_count != mesh.node_count())
    return false;
  std::memset(acc_.data(), 0, acc_.size() * sizeof(std::uint32_t));
  const int w = width_, h = height_;
  for (int p = 0; p < d.pass_count; ++p) {
    const PassDescription& pass = d.passes[p];
    const ImageRgba8& tex = face.keys[pass.key].image;
    const std::uint32_t bw = pass.blend_q15;
    const std::span<const std::int16_t> pos = g.positions[std::size_t(p)];
    for (const auto& t : mesh.triangles) {
      const Pt a = pt(pos, t[0]), b = pt(pos, t[1]), c = pt(pos, t[2]);
      // Texture coordinates in 1/256 texel, relative to texel centres: Q4 rest * 16, - 128.
      const Pt ta = pt(rest, t[0]), tb = pt(rest, t[1]), tc = pt(rest, t[2]);
      const double ua = double(ta.x) * 16 - 128, va = double(ta.y) * 16 - 128;
      const double dub = double(tb.x - ta.x) * 16, dvb = double(tb.y - ta.y) * 16;
      const double duc = double(tc.x - ta.x) * 16, dvc = double(tc.y - ta.y) * 16;
      raster_triangle(a, b, c, w, h, [&](int x, int y, std::int64_t e1, std::int64_t e2, std::int64_t area) {
        const double l1 = double(e1) / double(area), l2 = double(e2) / double(area);
        const std::int64_t u = std::llround(ua + l1 * dub + l2 * duc);
        const std::int64_t v = std::llround(va + l1 * dvb + l2 * dvc);
        std::int64_t ix = u >> 8, iy = v >> 8;
        const std::uint32_t fx = static_cast<std::uint32_t>(u & 255), fy = static_cast<std::uint32_t>(v & 255);
        const int x0 = static_cast<int>(std::clamp<std::int64_t>(ix, 0, w - 1));
        const int y0 = static_cast<int>(std::clamp<std::int64_t>(iy, 0, h - 1));
        const int x1 = static_cast<int>(std::clamp<std::int64_t>(ix + 1, 0, w - 1));
        const int y1 = static_cast<int>(std::clamp<std::int64_t>(iy + 1, 0, h - 1));
        const std::uint8_t* p00 = tex.at(x0, y0);
        const std::uint8_t* p10 = tex.at(x1, y0);
        const std::uint8_t* p01 = tex.at(x0, y1);
        const std::uint8_t* p11 = tex.at(x1, y1);
        std::uint32_t* dst = acc_.data() + (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4;
        for (int ch = 0; ch < 4; ++ch) {
          const std::uint32_t top = p00[ch] * (256 - fx) + p10[ch] * fx;
          const std::uint32_t bot = p01[ch] * (256 - fx) + p11[ch] * fx;
          const std::uint32_t val = (top * (256 - fy) + bot * fy + 32768) >> 16;
          dst[ch] += bw * val;
        }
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
                      std::uint8_t& c = counts[std::size_t(y) * std::size_t(width) + std::size_t(x)];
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
