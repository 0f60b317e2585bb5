/// \file contact_sheet.cpp
/// Tile shrinking (exact area average in fixed point) and sheet layout.

#include "video/contact_sheet.hpp"

#include <algorithm>

namespace talkface::platform::video {

core::ImageRgba8 resize_area(const core::ImageRgba8& src, int w, int h) {
  core::ImageRgba8 dst(w, h);
  for (int y = 0; y < h; ++y) {
    // Source rows [y0, y1) cover destination row y; at least one row, so enlarging works too.
    const int y0 = int(std::int64_t(y) * src.height / h);
    const int y1 = std::max(y0 + 1, int(std::int64_t(y + 1) * src.height / h));
    for (int x = 0; x < w; ++x) {
      const int x0 = int(std::int64_t(x) * src.width / w);
      const int x1 = std::max(x0 + 1, int(std::int64_t(x + 1) * src.width / w));
      std::uint32_t sum[4] = {0, 0, 0, 0};
      for (int sy = y0; sy < y1; ++sy)
        for (int sx = x0; sx < x1; ++sx) {
          const std::uint8_t* p = src.at(sx, sy);
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
        }
      const std::uint32_t n = std::uint32_t((y1 - y0) * (x1 - x0));
      std::uint8_t* d = dst.at(x, y);
      for (int c = 0; c < 4; ++c) d[c] = std::uint8_t((sum[c] + n / 2) / n);
    }
  }
  return dst;
}

ContactSheet::ContactSheet(const TextPainter& painter, int columns, int tile_width)
    : painter_(&painter), columns_(std::max(1, columns)), tile_width_(std::max(8, tile_width)) {}

core::Status ContactSheet::add(const core::ImageRgba8& frame, const std::string& label) {
  if (frame.empty()) return core::Error{"contact sheet: empty frame for tile \"" + label + "\""};
  if (tiles_.empty()) {
    frame_width_ = frame.width;
    frame_height_ = frame.height;
  } else if (frame.width != frame_width_ || frame.height != frame_height_) {
    return core::Error{"contact sheet: frame \"" + label + "\" is " + std::to_string(frame.width) +
                       "x" + std::to_string(frame.height) + ", the sheet's are " +
                       std::to_string(frame_width_) + "x" + std::to_string(frame_height_)};
  }
  const int th = std::max(1, int(std::int64_t(tile_width_) * frame.height / frame.width));
  tiles_.push_back({resize_area(frame, tile_width_, th), label});
  return {};
}

core::Result<core::ImageRgba8> ContactSheet::compose() const {
  if (tiles_.empty()) return core::Error{"contact sheet: no tiles"};
  const int gap = 8;
  const int label_h = painter_->line_height() + 4;
  const int tile_h = tiles_.front().image.height;
  const int cols = std::min<int>(columns_, static_cast<int>(tiles_.size()));
  const int rows = (static_cast<int>(tiles_.size()) + cols - 1) / cols;
  core::ImageRgba8 sheet(gap + cols * (tile_width_ + gap), gap + rows * (tile_h + label_h + gap));
  for (std::size_t i = 0; i < sheet.pixels.size(); i += 4) {
    sheet.pixels[i] = 32, sheet.pixels[i + 1] = 32, sheet.pixels[i + 2] = 36,
    sheet.pixels[i + 3] = 255;
  }
  for (std::size_t i = 0; i < tiles_.size(); ++i) {
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    const int x0 = gap + col * (tile_width_ + gap);
    const int y0 = gap + row * (tile_h + label_h + gap);
    const core::ImageRgba8& t = tiles_[i].image;
    for (int y = 0; y < t.height; ++y) std::copy_n(t.at(0, y), 4 * t.width, sheet.at(x0, y0 + y));
    const int text_w = painter_->text_width(tiles_[i].label);
    painter_->draw(sheet, x0 + std::max(0, (tile_width_ - text_w) / 2),
                   y0 + tile_h + 2 + painter_->ascent(), tiles_[i].label, 0xE8E8E8);
  }
  return sheet;
}

}  // namespace talkface::platform::video
