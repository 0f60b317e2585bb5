#include "face/face_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "video/contact_sheet.hpp"

namespace talkface::platform::face {
namespace {

using core::ImageRgba8;
using core::Vec2;

struct Color {
  std::uint8_t r, g, b;
  float alpha;
};

void blend(ImageRgba8& img, int x, int y, Color c, float cover) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || cover <= 0) return;
  std::uint8_t* px = img.at(x, y);
  const float a = std::min(1.f, cover * c.alpha);
  px[0] = std::uint8_t(std::lround(px[0] + (c.r - px[0]) * a));
  px[1] = std::uint8_t(std::lround(px[1] + (c.g - px[1]) * a));
  px[2] = std::uint8_t(std::lround(px[2] + (c.b - px[2]) * a));
}

/// An anti-aliased line of `width` pixels: coverage from the distance to the segment.
void draw_line(ImageRgba8& img, Vec2 a, Vec2 b, float width, Color c) {
  const int x0 = int(std::floor(std::min(a.x, b.x) - width - 1)),
            x1 = int(std::ceil(std::max(a.x, b.x) + width + 1));
  const int y0 = int(std::floor(std::min(a.y, b.y) - width - 1)),
            y1 = int(std::ceil(std::max(a.y, b.y) + width + 1));
  const float dx = b.x - a.x, dy = b.y - a.y, len2 = std::max(1e-6f, dx * dx + dy * dy);
  for (int y = std::max(0, y0); y <= std::min(img.height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(img.width - 1, x1); ++x) {
      const float px = float(x) + 0.5f - a.x, py = float(y) + 0.5f - a.y;
      const float t = std::clamp((px * dx + py * dy) / len2, 0.f, 1.f);
      const float ex = px - t * dx, ey = py - t * dy;
      const float d = std::sqrt(ex * ex + ey * ey);
      blend(img, x, y, c, std::clamp(0.5f * width + 0.5f - d, 0.f, 1.f));
    }
}

void draw_dot(ImageRgba8& img, Vec2 p, float radius, Color fill) {
  for (int y = int(p.y - radius - 2); y <= int(p.y + radius + 2); ++y)
    for (int x = int(p.x - radius - 2); x <= int(p.x + radius + 2); ++x) {
      const float d = std::hypot(float(x) + 0.5f - p.x, float(y) + 0.5f - p.y);
      blend(img, x, y, {20, 20, 20, 0.9f}, std::clamp(radius + 1.5f - d, 0.f, 1.f));  // dark rim
      blend(img, x, y, fill, std::clamp(radius + 0.5f - d, 0.f, 1.f));
    }
}

Color point_color(int i) {
  if (i < core::kLipPointCount) return {255, 70, 70, 1.f};                // lips: red
  if (i == int(core::FeaturePoint::NoseTip)) return {80, 160, 255, 1.f};  // nose: blue
  return {90, 230, 90, 1.f};                                              // boundary: green
}

}  // namespace

core::Result<ImageRgba8> draw_face_sheet(const core::FaceModel& face, const core::FaceMesh& mesh,
                                         const video::TextPainter& painter,
                                         const FaceSheetOptions& options) {
  if (face.keys.empty() || face.width() <= 0)
    return core::Error{"face sheet: the face has no keys"};
  if (mesh.feature_aware() && mesh.key_nodes.size() != face.keys.size())
    return core::Error{"face sheet: the mesh has layouts for " +
                       std::to_string(mesh.key_nodes.size()) + " keys but face '" + face.name +
                       "' has " + std::to_string(face.keys.size())};
  const int cols = std::max(1, std::min(options.columns, int(face.keys.size())));
  const int rows = (int(face.keys.size()) + cols - 1) / cols;
  const int tw = options.tile_width;
  const int th = std::max(1, int(std::lround(double(tw) * face.height() / face.width())));
  const int label_h = painter.line_height() + 6;
  const int gap = 8;
  ImageRgba8 sheet(gap + cols * (tw + gap), gap + rows * (th + label_h + gap));
  for (std::size_t i = 0; i < sheet.pixels.size(); i += 4) {
    sheet.pixels[i] = 28;
    sheet.pixels[i + 1] = 30;
    sheet.pixels[i + 2] = 34;
    sheet.pixels[i + 3] = 255;
  }
  const float sx = float(tw) / float(face.width()), sy = float(th) / float(face.height());

  // Mesh edges once each, face grid and mouth grid in their own colours.
  std::set<std::pair<int, int>> face_edges, mouth_edges;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    auto& set = mesh.regions[std::size_t(t)] == core::MeshRegion::Mouth ? mouth_edges : face_edges;
    for (int e = 0; e < 3; ++e) {
      const int a = tri[std::size_t(e)], b = tri[std::size_t((e + 1) % 3)];
      set.insert({std::min(a, b), std::max(a, b)});
    }
  }

  for (std::size_t k = 0; k < face.keys.size(); ++k) {
    const auto& key = face.keys[k];
    ImageRgba8 tile = video::resize_area(key.image, tw, th);
    auto to_tile = [&](Vec2 p) { return Vec2{p.x * sx, p.y * sy}; };
    if (options.draw_mesh) {
      // The key's own layout (its texture coordinates: rows through its lips, nodes on its
      // points), not the reference layout, so the sheet shows the mesh that key is drawn with.
      const auto rest = mesh.rest(int(k));
      for (const auto& [a, b] : face_edges)
        draw_line(tile, to_tile(rest[std::size_t(a)]), to_tile(rest[std::size_t(b)]), 1.f,
                  {255, 210, 60, 0.55f});
      for (const auto& [a, b] : mouth_edges)
        draw_line(tile, to_tile(rest[std::size_t(a)]), to_tile(rest[std::size_t(b)]), 0.8f,
                  {70, 220, 255, 0.45f});
    }
    if (options.draw_points)
      for (int i = 0; i < core::kFeaturePointCount; ++i)
        draw_dot(tile, to_tile(key.points[std::size_t(i)]), std::max(1.5f, float(tw) / 160.f),
                 point_color(i));
    const int ox = gap + int(k % std::size_t(cols)) * (tw + gap);
    const int oy = gap + int(k / std::size_t(cols)) * (th + label_h + gap);
    for (int y = 0; y < th; ++y)
      std::copy_n(tile.at(0, y), std::size_t(tw) * 4, sheet.at(ox, oy + y));
    const int text_w = painter.text_width(key.name);
    painter.draw(sheet, ox + (tw - text_w) / 2, oy + th + 3 + painter.ascent(), key.name, 0xe8e8e8);
  }
  return sheet;
}

}  // namespace talkface::platform::face
