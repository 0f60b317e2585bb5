/// \file text_painter.cpp
/// FreeType glyph rendering with coverage blending.

#include "video/text_painter.hpp"

#include "talkface/core/utf8.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>

namespace talkface::platform::video {

const char* default_font_path() { return TALKFACE_DEFAULT_FONT; }

struct TextPainter::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
  // FT_Load_Char changes the face's glyph slot; the painter's methods are logically const.
  FT_GlyphSlot load(char32_t c) const {
    // A code point the font lacks draws as '?', not as the font's empty "missing" box.
    const FT_UInt index = FT_Get_Char_Index(face, c);
    if (FT_Load_Glyph(face, index != 0 ? index : FT_Get_Char_Index(face, '?'), FT_LOAD_RENDER) != 0)
      return nullptr;
    return face->glyph;
  }
};

TextPainter::TextPainter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TextPainter::TextPainter(TextPainter&&) noexcept = default;
TextPainter& TextPainter::operator=(TextPainter&&) noexcept = default;
TextPainter::~TextPainter() = default;

core::Result<TextPainter> TextPainter::open(const std::string& font_path, int pixel_height) {
  auto impl = std::make_unique<Impl>();
  if (FT_Init_FreeType(&impl->library) != 0)
    return core::Error{"freetype: FT_Init_FreeType failed"};
  if (FT_New_Face(impl->library, font_path.c_str(), 0, &impl->face) != 0)
    return core::Error{font_path + ": cannot open font"};
  if (FT_Set_Pixel_Sizes(impl->face, 0, static_cast<FT_UInt>(pixel_height)) != 0)
    return core::Error{font_path + ": cannot set size " + std::to_string(pixel_height) + " px"};
  return TextPainter(std::move(impl));
}

int TextPainter::text_width(std::string_view text) const {
  long w = 0;
  for (char32_t c : core::decode_utf8_lossy(text))
    if (FT_GlyphSlot g = impl_->load(c)) w += g->advance.x;
  return static_cast<int>(w >> 6);
}

int TextPainter::ascent() const {
  return static_cast<int>(impl_->face->size->metrics.ascender >> 6);
}
int TextPainter::line_height() const {
  return static_cast<int>(impl_->face->size->metrics.height >> 6);
}

void TextPainter::draw(core::ImageRgba8& image, int x, int baseline, std::string_view text,
                       std::uint32_t rgb) const {
  const int cr = int(rgb >> 16) & 255, cg = int(rgb >> 8) & 255, cb = int(rgb) & 255;
  long pen = long(x) << 6;
  for (char32_t c : core::decode_utf8_lossy(text)) {
    FT_GlyphSlot g = impl_->load(c);
    if (!g) continue;
    const FT_Bitmap& bm = g->bitmap;
    const int left = static_cast<int>(pen >> 6) + g->bitmap_left;
    const int top = baseline - g->bitmap_top;
    for (unsigned row = 0; row < bm.rows; ++row) {
      const int py = top + static_cast<int>(row);
      if (py < 0 || py >= image.height) continue;
      for (unsigned col = 0; col < bm.width; ++col) {
        const int px = left + static_cast<int>(col);
        if (px < 0 || px >= image.width) continue;
        const int a = bm.buffer[row * static_cast<unsigned>(bm.pitch) + col];
        std::uint8_t* p = image.at(px, py);
        p[0] = std::uint8_t((p[0] * (255 - a) + cr * a + 127) / 255);
        p[1] = std::uint8_t((p[1] * (255 - a) + cg * a + 127) / 255);
        p[2] = std::uint8_t((p[2] * (255 - a) + cb * a + 127) / 255);
        p[3] = std::uint8_t(std::max<int>(p[3], a));
      }
    }
    pen += g->advance.x;
  }
}

}  // namespace talkface::platform::video
