#include "input_script.hpp"

#include <gtest/gtest.h>

namespace talkface::app {
namespace {

using Kind = platform::InputEvent::Kind;

TEST(InputScriptTest, ParsesEveryEvent) {
  auto r = parse_input_script(R"(# the end-to-end script
0.5 type hi
rate 20
1.0 type é!
1.5 key enter
2.0 button short
2.5 button long
3.0 unplug
3.5 plug
4.0 key backspace
9 end
)", "s.txt");
  ASSERT_TRUE(r) << r.error().message;
  const auto& ev = r.value().events;
  ASSERT_EQ(ev.size(), 10u);
  EXPECT_EQ(ev[0].kind, Kind::Text);
  EXPECT_EQ(ev[0].text, U'h');
  EXPECT_DOUBLE_EQ(ev[0].time, 0.5);
  EXPECT_DOUBLE_EQ(ev[1].time, 0.6);  // 10 characters per second by default
  EXPECT_EQ(ev[2].text, U'\u00e9');
  EXPECT_DOUBLE_EQ(ev[3].time, 1.05);  // after `rate 20`
  EXPECT_EQ(ev[4].kind, Kind::Key);
  EXPECT_EQ(ev[4].key, platform::Key::Enter);
  EXPECT_EQ(ev[5].press, platform::Press::Short);
  EXPECT_EQ(ev[6].press, platform::Press::Long);
  EXPECT_EQ(ev[7].kind, Kind::DeviceRemoved);
  EXPECT_EQ(ev[8].kind, Kind::DeviceAdded);
  EXPECT_EQ(ev[9].key, platform::Key::Backspace);
  ASSERT_TRUE(r.value().end);
  EXPECT_DOUBLE_EQ(*r.value().end, 9.0);
}

struct Bad {
  const char* text;
  const char* message;
};

const Bad kBad[] = {
    {"1 jump\n", "s.txt:1: unknown event 'jump'"},
    {"x type a\n", "s.txt:1: expected a time in seconds or 'rate', got 'x'"},
    {"2 key enter\n1 key enter\n", "s.txt:2: time 1 is before the line above"},
    {"1 key space\n", "s.txt:1: unknown key 'space'"},
    {"1 button medium\n", "s.txt:1: button press must be short or long"},
    {"1 type\n", "s.txt:1: 'type' needs text"},
    {"rate 0\n", "s.txt:1: rate must be"},
    {"-1 key enter\n", "expected a time"},
    {"5 key enter\n1 end\n", "s.txt:2: time 1 is before the line above"},
};

TEST(InputScriptTest, BadLinesNameFileLineAndReason) {
  for (const auto& b : kBad) {
    auto r = parse_input_script(b.text, "s.txt");
    ASSERT_FALSE(r) << b.text;
    EXPECT_NE(r.error().message.find(b.message), std::string::npos) << r.error().message;
  }
}

TEST(InputScriptTest, EmptyAndBinaryInputDoNotCrash) {
  EXPECT_TRUE(parse_input_script("", "e"));
  const std::string junk("\x00\xff\xfe 1 type \x80\x81\n", 14);
  auto r = parse_input_script(junk, "junk");
  EXPECT_FALSE(r);
}

}  // namespace
}  // namespace talkface::app
