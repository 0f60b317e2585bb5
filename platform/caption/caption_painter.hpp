#pragma once
/// \file caption_painter.hpp
/// CaptionPainter: the kiosk's caption as an RGBA image with straight alpha — a translucent
/// band across the bottom of the screen with the spoken text (white), the text being typed
/// with a cursor (pale yellow), and a notice line (amber) — to be laid over the face by the GL
/// overlay or the CPU compositor. Repaints only when the caption's content changes; paint()
/// says whether it did.

#include <string>
#include <string_view>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "video/text_painter.hpp"

namespace talkface::platform::caption {

/// What the caption shows.
struct CaptionContent {
  std::string_view spoken;  ///< the utterance being said, or empty
  std::string_view typed;   ///< the text being typed, or empty
  bool cursor = false;      ///< draw the typing cursor
  std::string_view notice;  ///< a short message, or empty
};

class CaptionPainter {
 public:
  /// Opens the font at `font_px` and sizes the band for a screen of width x height.
  static core::Result<CaptionPainter> create(const std::string& font_path, int font_px, int width,
                                             int height);

  /// Paints `c` into image() if it differs from the last content. Returns true when the image
  /// changed (the GL overlay then re-uploads it).
  bool paint(const CaptionContent& c);

  /// The band: `width` wide, placed at y = top() of the screen.
  const core::ImageRgba8& image() const { return image_; }
  int top() const { return top_; }
  /// True when the band is empty (nothing to draw).
  bool empty() const { return empty_; }

 private:
  CaptionPainter(video::TextPainter painter, int width, int height);

  video::TextPainter painter_;
  core::ImageRgba8 image_;
  int top_ = 0;
  int max_lines_ = 3;
  bool empty_ = true;
  std::string last_key_;
};

/// Lays the caption band over a frame of the screen's size on the CPU ("over", straight
/// alpha): the headless path's twin of gl::OverlayRenderer.
void composite_caption(const CaptionPainter& caption, core::ImageRgba8& frame);

}  // namespace talkface::platform::caption
