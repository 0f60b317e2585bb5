#pragma once
/// \file text_painter.hpp
/// TextPainter: draws anti-aliased text into an RGBA8 image with FreeType (DejaVu Sans by
/// default, Debian's fonts-dejavu-core). For labels on contact sheets, not for the frame path.

#include <memory>
#include <string>
#include <string_view>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::video {

/// The font file the build found (fonts-dejavu-core's DejaVuSans.ttf).
const char* default_font_path();

/// Owns a FreeType library and face at one pixel size. Move-only; not thread-safe.
class TextPainter {
 public:
  /// Opens `font_path` at `pixel_height` pixels (the em size). The error names the file.
  static core::Result<TextPainter> open(const std::string& font_path, int pixel_height);

  TextPainter(TextPainter&&) noexcept;
  TextPainter& operator=(TextPainter&&) noexcept;
  ~TextPainter();

  /// Width in pixels of `text` (UTF-8, repaired as core::decode_utf8_lossy does; code points the
  /// font lacks draw as '?').
  int text_width(std::string_view text) const;
  /// Distance from the top of a line to its baseline, in pixels.
  int ascent() const;
  /// Height of a line in pixels.
  int line_height() const;

  /// Draws `text` with its baseline at y = baseline, starting at x, blending `rgb` over the
  /// image by glyph coverage; clipped to the image.
  void draw(core::ImageRgba8& image, int x, int baseline, std::string_view text,
            std::uint32_t rgb) const;

 private:
  struct Impl;
  explicit TextPainter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace talkface::platform::video
