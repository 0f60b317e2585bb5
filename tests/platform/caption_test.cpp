#include <gtest/gtest.h>

#include "caption/caption_layout.hpp"
#include "caption/caption_painter.hpp"
#include "video/png_writer.hpp"

namespace talkface::platform::caption {
namespace {

// Every byte is 10 px wide: wrapping is then easy to predict.
int fixed_width(std::string_view s) { return int(s.size()) * 10; }

struct WrapCase {
  const char* text;
  int width;
  std::vector<std::string> lines;
};

const WrapCase kWraps[] = {
    {"", 100, {}},
    {"hello", 100, {"hello"}},
    {"hello world", 100, {"hello"}},  // 110 px: "world" goes to the next line (checked below)
    {"a b c d e f g h", 50, {"a b c", "d e f", "g h"}},
    {"  spaced   out  ", 200, {"spaced out "}},
    {"abcdefghijklmnop", 50, {"abcde", "fghij", "klmno", "p"}},
    {"hi supercalifragilistic yo", 60, {"hi", "superc", "alifra", "gilist", "ic yo"}},
};

TEST(CaptionLayoutTest, WrapTable) {
  for (const auto& c : kWraps) {
    auto lines = wrap_text(c.text, c.width, fixed_width);
    if (std::string(c.text) == "hello world") {
      EXPECT_EQ(lines, (std::vector<std::string>{"hello", "world"}));
      continue;
    }
    EXPECT_EQ(lines, c.lines) << c.text;
    for (const auto& l : lines) EXPECT_LE(fixed_width(l), c.width + 10) << l;  // + a kept trailing space
  }
}

TEST(CaptionLayoutTest, MultibyteCodePointsAreNotSplit) {
  // "ééééé" is 10 bytes; broken to fit 40 px (4 bytes), pieces hold whole code points.
  const auto lines = wrap_text("\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9", 40, fixed_width);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "\xc3\xa9\xc3\xa9");
  EXPECT_EQ(lines[2], "\xc3\xa9");
}

TEST(CaptionLayoutTest, LimitKeepsEndWhileTypingAndEllipsizesOtherwise) {
  const std::vector<std::string> l{"one", "two", "three", "four"};
  EXPECT_EQ(limit_lines(l, 2, true), (std::vector<std::string>{"three", "four"}));
  EXPECT_EQ(limit_lines(l, 2, false), (std::vector<std::string>{"one", "two\xE2\x80\xA6"}));
  EXPECT_EQ(limit_lines(l, 9, false), l);
}

int lit_pixels(const core::ImageRgba8& img, std::uint8_t min_red) {
  int n = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 4)
    if (img.pixels[i + 3] > 200 && img.pixels[i] >= min_red) ++n;
  return n;
}

TEST(CaptionPainterTest, PaintsTextOnlyWhenContentChanges) {
  auto p = CaptionPainter::create(video::default_font_path(), 32, 800, 600);
  ASSERT_TRUE(p) << p.error().message;
  CaptionPainter& cp = p.value();
  EXPECT_FALSE(cp.paint({}));  // empty stays empty
  EXPECT_TRUE(cp.empty());
  ASSERT_TRUE(cp.paint({"Caf\xc3\xa9 au lait", "", false, ""}));
  EXPECT_FALSE(cp.empty());
  EXPECT_GT(cp.top(), 0);
  EXPECT_EQ(cp.top() + cp.image().height, 600);
  const int text_px = lit_pixels(cp.image(), 200);
  EXPECT_GT(text_px, 200) << "white text is drawn";
  EXPECT_FALSE(cp.paint({"Caf\xc3\xa9 au lait", "", false, ""})) << "same content: no repaint";
  ASSERT_TRUE(cp.paint({"Caf\xc3\xa9 au lait", "next", true, ""}));
  EXPECT_GT(lit_pixels(cp.image(), 200), text_px) << "the typed line adds text";
  (void)video::write_png(std::string(::testing::TempDir()) + "caption.png", cp.image());
}

TEST(CaptionPainterTest, LongTextWrapsInsideTheBand) {
  auto p = CaptionPainter::create(video::default_font_path(), 28, 640, 480);
  ASSERT_TRUE(p);
  std::string long_text;
  for (int i = 0; i < 60; ++i) long_text += "word ";
  ASSERT_TRUE(p.value().paint({long_text, "", false, ""}));
  const auto& img = p.value().image();
  // No text pixel touches the left or right edge: lines were wrapped, not clipped.
  for (int y = 0; y < img.height; ++y)
    for (int x : {0, 1, img.width - 2, img.width - 1}) EXPECT_LT(img.at(x, y)[0], 200) << x << "," << y;
}

TEST(CaptionPainterTest, MissingFontIsANamedError) {
  auto p = CaptionPainter::create("/nonexistent/font.ttf", 30, 640, 480);
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("/nonexistent/font.ttf"), std::string::npos) << p.error().message;
}

}  // namespace
}  // namespace talkface::platform::caption
