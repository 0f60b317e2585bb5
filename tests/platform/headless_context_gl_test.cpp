// HeadlessContext and OffscreenTarget on whatever EGL the machine has (Mesa llvmpipe in CI):
// each platform on its own, the fallback order, the error when nothing is tried, read-back
// orientation, and two contexts sharing one EGL display.

#include <gtest/gtest.h>

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "gl/headless_context.hpp"
#include "gl/offscreen_target.hpp"

namespace {

using talkface::core::ImageRgba8;
using talkface::platform::gl::EglPlatform;
using talkface::platform::gl::HeadlessContext;
using talkface::platform::gl::HeadlessOptions;
using talkface::platform::gl::OffscreenTarget;

struct OrderCase {
  const char* name;
  std::vector<EglPlatform> order;
  EglPlatform expected;
};

void PrintTo(const OrderCase& c, std::ostream* os) { *os << c.name; }

class HeadlessContextOrder : public ::testing::TestWithParam<OrderCase> {};

TEST_P(HeadlessContextOrder, GivesCurrentGles2ContextThatRendersIntoFbo) {
  const OrderCase& c = GetParam();
  auto ctx = HeadlessContext::create(HeadlessOptions{c.order});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  EXPECT_EQ(ctx.value().platform(), c.expected);
  EXPECT_NE(ctx.value().description().find("GL_RENDERER"), std::string::npos);

  auto target = OffscreenTarget::create(37, 21);  // odd sizes: no hidden power-of-two needs
  ASSERT_TRUE(target.ok()) << target.error().message;
  target.value().bind();
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // Paint the top 5 rows (GL's y runs up) blue, to check that read_rgba puts the top row first.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 21 - 5, 37, 5);
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  ImageRgba8 img;
  target.value().read_rgba(img);
  ASSERT_EQ(img.width, 37);
  ASSERT_EQ(img.height, 21);
  const std::uint8_t* top = img.at(3, 2);
  const std::uint8_t* bottom = img.at(30, 20);
  EXPECT_EQ((std::array<int, 4>{top[0], top[1], top[2], top[3]}), (std::array<int, 4>{0, 0, 255, 255}));
  EXPECT_EQ((std::array<int, 4>{bottom[0], bottom[1], bottom[2], bottom[3]}), (std::array<int, 4>{255, 0, 0, 255}));
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

INSTANTIATE_TEST_SUITE_P(
    Orders, HeadlessContextOrder,
    ::testing::Values(OrderCase{"surfaceless", {EglPlatform::Surfaceless}, EglPlatform::Surfaceless},
                      OrderCase{"device", {EglPlatform::Device}, EglPlatform::Device},
                      OrderCase{"default_order", {EglPlatform::Surfaceless, EglPlatform::Device},
                                EglPlatform::Surfaceless},
                      OrderCase{"device_first", {EglPlatform::Device, EglPlatform::Surfaceless},
                                EglPlatform::Device}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(HeadlessContext, NothingToTryIsOneErrorNamingTheFunction) {
  auto ctx = HeadlessContext::create(HeadlessOptions{{}});
  ASSERT_FALSE(ctx.ok());
  EXPECT_NE(ctx.error().message.find("HeadlessContext::create"), std::string::npos) << ctx.error().message;
  EXPECT_NE(ctx.error().message.find("Tried"), std::string::npos) << ctx.error().message;
}

TEST(HeadlessContext, TwoContextsOnOneDisplaySurviveEachOther) {
  auto a = HeadlessContext::create();
  ASSERT_TRUE(a.ok()) << a.error().message;
  {
    auto b = HeadlessContext::create();
    ASSERT_TRUE(b.ok()) << b.error().message;
  }  // b's end must not terminate the display a still uses
  ASSERT_TRUE(a.value().make_current().ok());
  auto target = OffscreenTarget::create(8, 8);
  ASSERT_TRUE(target.ok()) << target.error().message;
  target.value().bind();
  glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImageRgba8 img;
  target.value().read_rgba(img);
  EXPECT_EQ(img.at(4, 4)[1], 255);
}

TEST(OffscreenTarget, RefusesBadSizesWithTheSizeNamed) {
  auto ctx = HeadlessContext::create();
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  for (auto [w, h] : {std::pair{0, 10}, std::pair{10, -1}, std::pair{1 << 20, 4}}) {
    auto t = OffscreenTarget::create(w, h);
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.error().message.find(std::to_string(w) + "x" + std::to_string(h)), std::string::npos);
  }
}

}  // namespace
