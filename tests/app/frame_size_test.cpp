// parse_size, the --size of `render` and `run`: the forms taken (lower- and upper-case x, the
// bounds 1 and 8192), the forms refused with the reason each gives, and the whole error text.

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "frame_size.hpp"

namespace {

using talkface::app::FrameSize;
using talkface::app::kMaxFrameSide;
using talkface::app::parse_size;

struct GoodCase {
  const char* text;
  FrameSize size;
};

void PrintTo(const GoodCase& c, std::ostream* os) { *os << c.text; }

class ParseSizeTakes : public ::testing::TestWithParam<GoodCase> {};

TEST_P(ParseSizeTakes, TheWidthAndHeight) {
  auto r = parse_size(GetParam().text);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value(), GetParam().size);
}

INSTANTIATE_TEST_SUITE_P(Forms, ParseSizeTakes,
                         ::testing::Values(GoodCase{"1280x720", {1280, 720}},
                                           GoodCase{"1280X720", {1280, 720}},  // what it says
                                           GoodCase{"1x1", {1, 1}},
                                           GoodCase{"8192x8192", {kMaxFrameSide, kMaxFrameSide}},
                                           GoodCase{"912x512", {912, 512}},
                                           GoodCase{"0640x0480", {640, 480}}));  // decimal, not octal

struct BadCase {
  const char* text;
  const char* why;  ///< the reason the error gives
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << "'" << c.text << "'"; }

class ParseSizeRefuses : public ::testing::TestWithParam<BadCase> {};

TEST_P(ParseSizeRefuses, SayingWhy) {
  auto r = parse_size(GetParam().text);
  ASSERT_FALSE(r.ok()) << GetParam().text << " was taken";
  const std::string& m = r.error().message;
  EXPECT_EQ(m.rfind("--size " + std::string(GetParam().text) + ": ", 0), 0u) << m;
  EXPECT_NE(m.find(GetParam().why), std::string::npos) << m;
  EXPECT_NE(m.find("(expected WxH, e.g. 1280x720)"), std::string::npos) << m;
}

constexpr const char* kWidth = "width must be a whole number from 1 to 8192";
constexpr const char* kHeight = "height must be a whole number from 1 to 8192";

INSTANTIATE_TEST_SUITE_P(Forms, ParseSizeRefuses,
                         ::testing::Values(BadCase{"", kWidth}, BadCase{"x720", kWidth},
                                           BadCase{"0x5", kWidth}, BadCase{"8193x100", kWidth},
                                           BadCase{"99999999999x5", kWidth},  // overflows int
                                           BadCase{"-1x5", kWidth}, BadCase{"+5x5", kWidth},
                                           BadCase{" 5x5", kWidth}, BadCase{"1280", "no 'x' after the width"},
                                           BadCase{"5*5", "no 'x' after the width"},
                                           BadCase{"5 x5", "no 'x' after the width"},
                                           BadCase{"1280x", kHeight}, BadCase{"5x0", kHeight},
                                           BadCase{"100x8193", kHeight}, BadCase{"5x-5", kHeight},
                                           BadCase{"5x 5", kHeight},
                                           BadCase{"5x5 ", "unexpected ' ' after the height"},
                                           BadCase{"5x5x5", "unexpected 'x5' after the height"},
                                           BadCase{"1280x720@60", "unexpected '@60' after the height"}));

TEST(ParseSize, WholeErrorText) {
  auto r = parse_size("1280x");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "--size 1280x: height must be a whole number from 1 to 8192 (expected WxH, e.g. 1280x720)");
}

}  // namespace
