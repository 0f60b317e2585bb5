// Video output without GL: RGBA to YUV of known colours, a Y4M written and parsed back (odd
// sizes included), written under a temporary name until it is complete, PNG round trip, and a
// labelled contact sheet.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>

#include "video/contact_sheet.hpp"
#include "video/png_writer.hpp"
#include "video/y4m_writer.hpp"

namespace {

using talkface::core::ImageRgba8;
namespace video = talkface::platform::video;

ImageRgba8 solid(int w, int h, int r, int g, int b) {
  ImageRgba8 img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = std::uint8_t(r), p[1] = std::uint8_t(g), p[2] = std::uint8_t(b), p[3] = 255;
    }
  return img;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("talkface_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
           name))
      .string();
}

struct ColourCase {
  int r, g, b;
  int y, u, v;  // BT.601 limited range, as ffmpeg's swscale gives them (±1)
};

void PrintTo(const ColourCase& c, std::ostream* os) { *os << c.r << ',' << c.g << ',' << c.b; }

class RgbaToYuv : public ::testing::TestWithParam<ColourCase> {};

TEST_P(RgbaToYuv, MatchesBt601LimitedRange) {
  const ColourCase c = GetParam();
  std::vector<std::uint8_t> yuv;
  video::rgba_to_yuv420(solid(4, 2, c.r, c.g, c.b), yuv);
  ASSERT_EQ(yuv.size(), 8u + 2u + 2u);
  EXPECT_NEAR(yuv[0], c.y, 1);
  EXPECT_NEAR(yuv[8], c.u, 1);
  EXPECT_NEAR(yuv[10], c.v, 1);
}

INSTANTIATE_TEST_SUITE_P(Colours, RgbaToYuv,
                         ::testing::Values(ColourCase{0, 0, 0, 16, 128, 128},
                                           ColourCase{255, 255, 255, 235, 128, 128},
                                           ColourCase{255, 0, 0, 82, 90, 240},
                                           ColourCase{0, 255, 0, 145, 54, 34},
                                           ColourCase{0, 0, 255, 41, 240, 110},
                                           ColourCase{128, 128, 128, 126, 128, 128}));

TEST(RgbaToYuv, ChromaIsTheMeanOfItsBlockAndOddEdgesAreCovered) {
  ImageRgba8 img = solid(3, 3, 0, 0, 0);
  // Right column and bottom row are white: the 1x1 edge blocks are pure white, the 2x2 one black.
  for (int i = 0; i < 3; ++i) {
    for (auto* p : {img.at(2, i), img.at(i, 2)}) p[0] = p[1] = p[2] = 255;
  }
  std::vector<std::uint8_t> yuv;
  video::rgba_to_yuv420(img, yuv);
  ASSERT_EQ(yuv.size(), 9u + 4u + 4u);
  EXPECT_EQ(yuv[0], 16);
  EXPECT_EQ(yuv[8], 235);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(yuv[9 + i], 128, 1) << i;  // grey: chroma neutral
}

struct SizeCase {
  int w, h, frames;
};

void PrintTo(const SizeCase& c, std::ostream* os) { *os << c.w << 'x' << c.h << '*' << c.frames; }

class Y4mRoundTrip : public ::testing::TestWithParam<SizeCase> {};

TEST_P(Y4mRoundTrip, HeaderAndFramesParseBack) {
  const SizeCase c = GetParam();
  const std::string path =
      temp_path("rt_" + std::to_string(c.w) + "x" + std::to_string(c.h) + ".y4m");
  auto w = video::Y4mWriter::open(path, c.w, c.h, 30);
  ASSERT_TRUE(w.ok()) << w.error().message;
  for (int i = 0; i < c.frames; ++i)
    ASSERT_TRUE(w.value().write_frame(solid(c.w, c.h, i * 40, 100, 255 - i * 40)).ok());
  EXPECT_FALSE(w.value().write_frame(solid(c.w + 1, c.h, 0, 0, 0)).ok());
  ASSERT_TRUE(w.value().close().ok());
  auto v = video::read_y4m(path);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v.value().width, c.w);
  EXPECT_EQ(v.value().height, c.h);
  EXPECT_EQ(v.value().fps_num, 30);
  EXPECT_EQ(v.value().fps_den, 1);
  EXPECT_EQ(v.value().colorspace, "420jpeg");
  ASSERT_EQ(static_cast<int>(v.value().frames.size()), c.frames);
  std::vector<std::uint8_t> expect;
  for (int i = 0; i < c.frames; ++i) {
    video::rgba_to_yuv420(solid(c.w, c.h, i * 40, 100, 255 - i * 40), expect);
    EXPECT_EQ(v.value().frames[std::size_t(i)], expect) << "frame " << i;
  }
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Sizes, Y4mRoundTrip,
                         ::testing::Values(SizeCase{16, 8, 3}, SizeCase{5, 3, 2},
                                           SizeCase{64, 36, 1}, SizeCase{2, 2, 0}));

TEST(Y4mReader, RefusesTruncatedFrames) {
  const std::string path = temp_path("trunc.y4m");
  {
    auto w = video::Y4mWriter::open(path, 8, 8, 25);
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE(w.value().write_frame(solid(8, 8, 1, 2, 3)).ok());
    ASSERT_TRUE(w.value().close().ok());
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  auto v = video::read_y4m(path);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().message.find("truncated"), std::string::npos) << v.error().message;
  std::remove(path.c_str());
}

TEST(Y4mWriter, RefusesBadParametersAndUnwritablePaths) {
  EXPECT_FALSE(video::Y4mWriter::open(temp_path("bad.y4m"), 0, 8, 30).ok());
  EXPECT_FALSE(video::Y4mWriter::open(temp_path("bad.y4m"), 8, 8, 0).ok());
  auto w = video::Y4mWriter::open("/nonexistent-dir/x.y4m", 8, 8, 30);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("/nonexistent-dir/x.y4m"), std::string::npos);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Until close() the frames go to PATH.tmp: a writer dropped mid-stream (a failed or interrupted
// command) leaves a file that was there as it was, and no temporary.
TEST(Y4mWriter, WritesUnderATemporaryNameUntilClosed) {
  const std::string path = temp_path("staged.y4m");
  { std::ofstream(path) << "the old file"; }
  {
    auto w = video::Y4mWriter::open(path, 4, 4, 25);
    ASSERT_TRUE(w.ok()) << w.error().message;
    ASSERT_TRUE(w.value().write_frame(solid(4, 4, 9, 9, 9)).ok());
    EXPECT_TRUE(std::filesystem::exists(path + ".tmp"));
    EXPECT_EQ(slurp(path), "the old file");
  }  // dropped unclosed
  EXPECT_EQ(slurp(path), "the old file");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  auto w = video::Y4mWriter::open(path, 4, 4, 25);
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w.value().write_frame(solid(4, 4, 9, 9, 9)).ok());
  ASSERT_TRUE(w.value().close().ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  auto v = video::read_y4m(path);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v.value().frames.size(), 1u);
  std::remove(path.c_str());
}

// A FIFO (or /dev/null, a terminal) is written straight, never renamed over.
TEST(Y4mWriter, WritesAFifoStraight) {
  const std::string path = temp_path("fifo.y4m");
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the reader: copies the FIFO into PATH.copy
    std::ofstream(path + ".copy", std::ios::binary) << slurp(path);
    ::_exit(0);
  }
  {
    auto w = video::Y4mWriter::open(path, 4, 4, 25);
    ASSERT_TRUE(w.ok()) << w.error().message;
    ASSERT_TRUE(w.value().write_frame(solid(4, 4, 1, 2, 3)).ok());
    ASSERT_TRUE(w.value().close().ok());
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO is still there, not renamed over";
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::string got = slurp(path + ".copy");
  EXPECT_EQ(got.rfind("YUV4MPEG2 W4 H4", 0), 0u) << got.substr(0, 40);
  std::remove(path.c_str());
  std::remove((path + ".copy").c_str());
}

TEST(PngWriter, RoundTripsExactly) {
  ImageRgba8 img(7, 5);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = std::uint8_t(i * 37 + 11);
  const std::string path = temp_path("rt.png");
  ASSERT_TRUE(video::write_png(path, img).ok());
  auto back = video::read_png_rgba(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().width, 7);
  EXPECT_EQ(back.value().pixels, img.pixels);
  std::remove(path.c_str());
}

TEST(ContactSheet, LaysOutTilesAndDrawsLabels) {
  auto painter = video::TextPainter::open(video::default_font_path(), 14);
  ASSERT_TRUE(painter.ok()) << painter.error().message;
  video::ContactSheet sheet(painter.value(), 2, 64);
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(
        sheet.add(solid(128, 96, 200, 60 * i, 0), "0.0" + std::to_string(i) + " s  AA").ok());
  EXPECT_FALSE(sheet.add(solid(10, 10, 0, 0, 0), "wrong size").ok());
  auto img = sheet.compose();
  ASSERT_TRUE(img.ok()) << img.error().message;
  // 2 columns of 64 px tiles (48 px high) with 8 px gaps; 2 rows.
  EXPECT_EQ(img.value().width, 8 + 2 * (64 + 8));
  EXPECT_EQ(img.value().height % 2, 0);
  // Tile 1 (second column) is shrunk from a solid colour: its centre keeps it.
  const std::uint8_t* p = img.value().at(8 + 64 + 8 + 32, 8 + 24);
  EXPECT_EQ(p[0], 200);
  EXPECT_EQ(p[1], 60);
  // The label strip under tile 0 has light text pixels.
  int bright = 0;
  for (int y = 8 + 48; y < 8 + 48 + painter.value().line_height() + 4; ++y)
    for (int x = 8; x < 8 + 64; ++x) bright += img.value().at(x, y)[0] > 150 ? 1 : 0;
  EXPECT_GT(bright, 20);
}

}  // namespace
