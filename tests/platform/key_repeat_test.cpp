// Auto-repeat on a simulated clock: repeat times over tables of delay, rate and hold, and the
// repeat of a whole keyboard (which keys repeat, modifiers changing mid-repeat).

#include "input/key_repeat.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "input/hid_keyboard.hpp"
#include "input_test_util.hpp"

namespace talkface::platform::input {
namespace {

struct RepeatCase {
  const char* name;
  RepeatConfig config;
  double press, release;  // seconds
  double step;            // the app polls every `step` seconds
  std::size_t repeats;    // repeats delivered while held
  double first, last;     // their first and last time
};

const RepeatCase kRepeat[] = {
    // Default 500 ms / 30 Hz, held 1 s: repeats at 0.5 + k/30 for k = 0..15.
    {"default_1s", {0.5, 30}, 0, 1.0, 0.001, 16, 0.5, 0.5 + 15.0 / 30},
    {"released_before_delay", {0.5, 30}, 0, 0.499, 0.001, 0, 0, 0},
    {"delay_250_rate_10", {0.25, 10}, 2.0, 3.0, 0.004, 8, 2.25, 2.95},
    {"coarse_polling_same_times", {0.5, 30}, 0, 1.0, 0.1, 16, 0.5, 0.5 + 15.0 / 30},
    {"rate_zero_is_off", {0.5, 0}, 0, 3.0, 0.01, 0, 0, 0},
    // A long hold does not drift: the 300th repeat falls at exactly 0.5 + 299/30.
    {"long_hold", {0.5, 30}, 0, 0.5 + 299.0 / 30 + 1e-6, 0.016, 300, 0.5, 0.5 + 299.0 / 30},
};

class RepeatTest : public ::testing::TestWithParam<RepeatCase> {};

TEST_P(RepeatTest, RepeatTimes) {
  const RepeatCase& c = GetParam();
  KeyRepeat r(c.config);
  r.press(0x04, c.press);
  std::vector<double> times;
  double buf[8];
  const int steps = static_cast<int>(std::ceil((c.release - c.press) / c.step));
  for (int i = 1; i <= steps; ++i) {
    const double now = std::min(c.press + i * c.step, c.release);
    const std::size_t n = r.due(now, buf, 8);
    times.insert(times.end(), buf, buf + n);
  }
  r.release(0x04);
  EXPECT_EQ(r.due(c.release + 10, buf, 8), 0u);
  ASSERT_EQ(times.size(), c.repeats);
  if (c.repeats == 0) return;
  EXPECT_NEAR(times.front(), c.first, 1e-9);
  EXPECT_NEAR(times.back(), c.last, 1e-9);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_NEAR(times[k] - times[k - 1], 1 / c.config.rate, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Timing, RepeatTest, ::testing::ValuesIn(kRepeat),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(KeyRepeat, AStalledCallerSkipsRatherThanBursts) {
  KeyRepeat r({0.5, 30});
  r.press(0x04, 0);
  double buf[4];
  EXPECT_EQ(r.due(10.0, buf, 4), 4u);  // 285 were due; four delivered
  EXPECT_GT(r.next_time(), 10.0);      // the rest skipped
  EXPECT_LE(r.next_time(), 10.0 + 1.0 / 30 + 1e-9);
}

TEST(KeyRepeat, NewKeyTakesOverAndOldReleaseIsIgnored) {
  KeyRepeat r({0.5, 30});
  r.press(0x04, 0);
  r.press(0x05, 0.3);
  r.release(0x04);  // the first key's release does not stop the second's repeat
  EXPECT_TRUE(r.active());
  EXPECT_EQ(r.usage(), 0x05);
  EXPECT_NEAR(r.next_time(), 0.8, 1e-12);
}

struct KeyboardRepeatCase {
  const char* name;
  std::vector<std::pair<double, test::Bytes>> reports;
  double end;
  const char* expect;
};

const KeyboardRepeatCase kKeyboard[] = {
    // 'a' held 0.61 s: the press and repeats at 0.5, 0.533, 0.567, 0.6.
    {"letter", {{0, test::boot(0, {0x04})}, {0.61, test::boot(0)}}, 1.0, "aaaaa"},
    // Shift pressed during the repeat: the repeats after it are capitals.
    {"shift_mid_repeat",
     {{0, test::boot(0, {0x04})}, {0.55, test::boot(test::kShift, {0x04})}, {0.61, test::boot(0)}}, 1.0, "aaaAA"},
    {"backspace_repeats", {{0, test::boot(0, {0x2A})}, {0.55, test::boot(0)}}, 1.0, "<Backspace><Backspace><Backspace>"},
    {"enter_does_not", {{0, test::boot(0, {0x28})}, {2.0, test::boot(0)}}, 3.0, "<Enter>"},
    {"escape_does_not", {{0, test::boot(0, {0x29})}, {2.0, test::boot(0)}}, 3.0, "<Escape>"},
    {"shift_alone_does_not", {{0, test::boot(test::kShift)}, {2.0, test::boot(0)}}, 3.0, ""},
    // b pressed while a is held: b repeats, a stops.
    {"newest_key", {{0, test::boot(0, {0x04})}, {0.2, test::boot(0, {0x04, 0x05})}, {0.75, test::boot(0)}}, 1.0,
     "abbb"},
};

class KeyboardRepeatTest : public ::testing::TestWithParam<KeyboardRepeatCase> {};

TEST_P(KeyboardRepeatTest, Events) {
  const KeyboardRepeatCase& c = GetParam();
  auto layout = KeyboardLayout::create("us");
  ASSERT_TRUE(layout.ok());
  auto kb = HidKeyboard::create(test::kBootKeyboard, layout.value(), {0.5, 30}, "test");
  ASSERT_TRUE(kb.ok());
  EventQueue q(512);
  std::size_t next = 0;
  for (double t = 0; t <= c.end + 1e-9; t += 0.005) {
    while (next < c.reports.size() && c.reports[next].first <= t + 1e-9) {
      kb.value().on_report(c.reports[next].second, c.reports[next].first, q);
      ++next;
    }
    kb.value().tick(t, q);
  }
  std::vector<double> times;
  EXPECT_EQ(test::drain(q, &times), c.expect);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_LE(times[k - 1], times[k]);
}

// A stalled app (a frame 2.5 s late, as llvmpipe under TCG does on the virtual board) reads a
// key's release long after it happened: that gap must not be credited as repeats. A key still
// held after the stall does repeat (capped, not a burst of the whole gap).
TEST(KeyboardRepeat, AStallBetweenPressAndReleaseTypesOnce) {
  auto layout = KeyboardLayout::create("us");
  ASSERT_TRUE(layout.ok());
  auto kb = HidKeyboard::create(test::kBootKeyboard, layout.value(), {0.5, 30}, "test");
  ASSERT_TRUE(kb.ok());
  EventQueue q(512);
  kb.value().on_report(test::boot(0, {0x12}), 0.0, q);  // 'o' down, read at once
  kb.value().tick(0.0, q);
  kb.value().on_report(test::boot(0), 2.5, q);           // its release, read 2.5 s later
  kb.value().tick(2.5, q);
  EXPECT_EQ(test::drain(q), "o");

  kb.value().on_report(test::boot(0, {0x12}), 3.0, q);   // held through a stall this time
  kb.value().tick(3.0, q);
  kb.value().tick(5.5, q);
  const std::string held = test::drain(q);
  EXPECT_GT(held.size(), 1u);
  EXPECT_LE(held.size(), 9u) << "a stall gives at most 8 catch-up repeats";
}

INSTANTIATE_TEST_SUITE_P(Keyboard, KeyboardRepeatTest, ::testing::ValuesIn(kKeyboard),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace talkface::platform::input
