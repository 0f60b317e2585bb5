#include "caption/caption_painter.hpp"

#include <algorithm>
#include <cstring>

#include "caption/caption_layout.hpp"

namespace talkface::platform::caption {
namespace {

constexpr std::uint32_t kSpoken = 0xFFFFFF, kTyped = 0xFFF2B0, kNotice = 0xFFB040;

// Fills the image with a translucent dark band whose top edge fades in.
void fill_band(core::ImageRgba8& img, int used_top) {
  std::fill(img.pixels.begin(), img.pixels.end(), std::uint8_t(0));
  for (int y = std::max(0, used_top); y < img.height; ++y) {
    const int fade = std::min(255, (y - used_top) * 24);
    const auto alpha = std::uint8_t(170 * fade / 255);
    for (int x = 0; x < img.width; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = 10;
      p[1] = 12;
      p[2] = 16;
      p[3] = alpha;
    }
  }
}

// "Over" of the glyph layer onto the band, both kept in straight alpha. TextPainter draws on
// transparent black, so a glyph pixel's colour is already multiplied by its coverage.
void text_over_band(core::ImageRgba8& band, const core::ImageRgba8& glyphs) {
  for (std::size_t i = 0; i < band.pixels.size(); i += 4) {
    const unsigned cov = glyphs.pixels[i + 3];
    if (cov == 0) continue;
    std::uint8_t* p = &band.pixels[i];
    const unsigned a = p[3];
    const unsigned out_a = cov + a * (255 - cov) / 255;
    for (std::size_t k = 0; k < 3; ++k) {
      const unsigned premul = glyphs.pixels[i + k] * 255u + p[k] * a * (255u - cov) / 255u;
      p[k] = std::uint8_t(std::min(255u, premul / std::max(1u, out_a)));
    }
    p[3] = std::uint8_t(out_a);
  }
}

}  // namespace

core::Result<CaptionPainter> CaptionPainter::create(const std::string& font_path, int font_px,
                                                    int width, int height) {
  if (width <= 0 || height <= 0) return core::Error{"caption: bad screen size"};
  auto p = video::TextPainter::open(font_path, font_px);
  if (!p) return core::Error{"caption: " + p.error().message};
  return CaptionPainter(std::move(p.value()), width, height);
}

CaptionPainter::CaptionPainter(video::TextPainter painter, int width, int height)
    : painter_(std::move(painter)) {
  // Room for three lines of speech or typing plus a notice line, and a margin.
  const int lh = painter_.line_height();
  const int band_h = std::min(height, lh * (max_lines_ + 1) + lh);
  image_ = core::ImageRgba8(width, band_h);
  top_ = height - band_h;
}

bool CaptionPainter::paint(const CaptionContent& c) {
  std::string key;
  key.reserve(c.spoken.size() + c.typed.size() + c.notice.size() + 4);
  key.append(c.spoken).append("\x1f").append(c.typed).append("\x1f").append(c.notice).append(
      c.cursor ? "|" : "");
  if (key == last_key_ && !last_key_.empty()) return false;
  const bool was_empty = empty_;
  last_key_ = key;
  empty_ = c.spoken.empty() && c.typed.empty() && c.notice.empty() && !c.cursor;
  if (empty_) {
    std::fill(image_.pixels.begin(), image_.pixels.end(), std::uint8_t(0));
    return !was_empty;
  }
  const int lh = painter_.line_height();
  const int margin = lh / 2;
  const int text_w = image_.width - 2 * margin;
  const MeasureFn measure = [this](std::string_view s) { return painter_.text_width(s); };

  struct Line {
    std::string text;
    std::uint32_t rgb;
    bool cursor;
  };
  std::vector<Line> lines;
  if (!c.notice.empty()) lines.push_back({std::string(c.notice), kNotice, false});
  std::vector<std::string> spoken = wrap_text(c.spoken, text_w, measure);
  const std::size_t room = std::size_t(max_lines_);
  const bool typing = !c.typed.empty() || c.cursor;
  // While speaking and typing at once, the typed line gets the last row.
  spoken = limit_lines(std::move(spoken), typing && !spoken.empty() ? room - 1 : room, false);
  for (auto& s : spoken) lines.push_back({std::move(s), kSpoken, false});
  if (typing) {
    std::vector<std::string> typed = wrap_text(c.typed, text_w - painter_.text_width("|"), measure);
    if (typed.empty()) typed.emplace_back();
    typed = limit_lines(std::move(typed), room - std::min(room - 1, spoken.size()), true);
    for (std::size_t i = 0; i < typed.size(); ++i)
      lines.push_back({std::move(typed[i]), kTyped, c.cursor && i + 1 == typed.size()});
  }

  const int used = int(lines.size()) * lh + margin;
  fill_band(image_, image_.height - used - margin);
  core::ImageRgba8 glyphs(image_.width, image_.height);
  int baseline = image_.height - used + painter_.ascent();
  for (const Line& l : lines) {
    const int w = painter_.text_width(l.text) + (l.cursor ? painter_.text_width("|") : 0);
    const int x = std::max(margin, (image_.width - w) / 2);  // centred
    painter_.draw(glyphs, x, baseline, l.text, l.rgb);
    if (l.cursor) painter_.draw(glyphs, x + painter_.text_width(l.text), baseline, "|", l.rgb);
    baseline += lh;
  }
  text_over_band(image_, glyphs);
  return true;
}

void composite_caption(const CaptionPainter& caption, core::ImageRgba8& frame) {
  if (caption.empty()) return;
  const core::ImageRgba8& band = caption.image();
  const int w = std::min(band.width, frame.width);
  for (int y = 0; y < band.height; ++y) {
    const int fy = caption.top() + y;
    if (fy < 0 || fy >= frame.height) continue;
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* s = band.at(x, y);
      const unsigned a = s[3];
      if (a == 0) continue;
      std::uint8_t* d = frame.at(x, fy);
      for (int k = 0; k < 3; ++k) d[k] = std::uint8_t((s[k] * a + d[k] * (255 - a) + 127) / 255);
    }
  }
}

}  // namespace talkface::platform::caption
