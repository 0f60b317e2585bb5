#include "kiosk_state.hpp"

#include "app/fake_track.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace talkface::app {
namespace {

using platform::InputEvent;
using platform::Key;
using platform::Press;

using testing::fake_track;

// One scripted step: an event at a time, then what the state must be.
struct Step {
  double t;
  enum { Type, Press_, Button, Frame } what;
  std::string text;  // Type: characters; Press_: "enter"/"bs"/"esc"; Button: "short"/"long"
  KioskMode expect_mode;
  std::string expect_typed;
  std::string expect_spoken;
};

struct Script {
  const char* name;
  std::vector<Step> steps;
  std::size_t expect_spoken_count;
  std::size_t expect_dropped;
};

InputEvent text_event(char32_t c) {
  InputEvent e;
  e.kind = InputEvent::Kind::Text;
  e.text = c;
  return e;
}
InputEvent key_event(Key k) {
  InputEvent e;
  e.kind = InputEvent::Kind::Key;
  e.key = k;
  return e;
}
InputEvent button_event(Press p) {
  InputEvent e;
  e.kind = InputEvent::Kind::Button;
  e.press = p;
  return e;
}

using M = KioskMode;
const Script kScripts[] = {
    {"type, say, rest",
     {{0.0, Step::Frame, "", M::Idle, "", ""},
      {0.1, Step::Type, "hello", M::Typing, "hello", ""},
      {0.2, Step::Press_, "enter", M::Speaking, "", "hello"},
      {0.4, Step::Frame, "", M::Speaking, "", "hello"},
      {0.71, Step::Frame, "", M::Idle, "", ""}},
     1, 0},
    {"backspace and escape",
     {{0.0, Step::Type, "helo", M::Typing, "helo", ""},
      {0.1, Step::Press_, "bs", M::Typing, "hel", ""},
      {0.2, Step::Type, "lo", M::Typing, "hello", ""},
      {0.3, Step::Press_, "esc", M::Idle, "", ""},
      {0.4, Step::Press_, "enter", M::Idle, "", ""}},
     0, 0},
    {"typing during speech queues the next",
     {{0.0, Step::Type, "one", M::Typing, "one", ""},
      {0.0, Step::Press_, "enter", M::Speaking, "", "one"},
      {0.1, Step::Type, "two", M::Speaking, "two", "one"},
      {0.1, Step::Press_, "enter", M::Speaking, "", "one"},
      {0.31, Step::Frame, "", M::Speaking, "", "two"},
      {0.62, Step::Frame, "", M::Idle, "", ""}},
     2, 0},
    {"queue is bounded and drops are counted",
     {{0.0, Step::Type, "aaaaaaaaaa", M::Typing, "aaaaaaaaaa", ""},
      {0.0, Step::Press_, "enter", M::Speaking, "", "aaaaaaaaaa"},
      {0.1, Step::Type, "b", M::Speaking, "b", "aaaaaaaaaa"},
      {0.1, Step::Press_, "enter", M::Speaking, "", "aaaaaaaaaa"},
      {0.1, Step::Type, "c", M::Speaking, "c", "aaaaaaaaaa"},
      {0.1, Step::Press_, "enter", M::Speaking, "", "aaaaaaaaaa"},
      {0.1, Step::Type, "d", M::Speaking, "d", "aaaaaaaaaa"},
      {0.1, Step::Press_, "enter", M::Speaking, "", "aaaaaaaaaa"}},
     1, 1},
    {"button: short says typed text, then repeats, long clears",
     {{0.0, Step::Type, "hi", M::Typing, "hi", ""},
      {0.1, Step::Button, "short", M::Speaking, "", "hi"},
      {0.31, Step::Frame, "", M::Idle, "", ""},
      {0.5, Step::Button, "short", M::Speaking, "", "hi"},
      {0.71, Step::Frame, "", M::Idle, "", ""},
      {0.8, Step::Type, "xyz", M::Typing, "xyz", ""},
      {0.9, Step::Button, "long", M::Idle, "", ""}},
     2, 0},
    {"button with nothing said yet does nothing",
     {{0.0, Step::Button, "short", M::Idle, "", ""}, {0.1, Step::Button, "long", M::Idle, "", ""}}, 0, 0},
    {"blank text is not said",
     {{0.0, Step::Type, "   ", M::Typing, "   ", ""}, {0.1, Step::Press_, "enter", M::Idle, "", ""}}, 0, 0},
};

TEST(KioskStateTest, ScriptedEventTables) {
  for (const Script& s : kScripts) {
    KioskOptions o;
    o.queue_capacity = 2;
    KioskState k(o, fake_track);
    for (const Step& st : s.steps) {
      switch (st.what) {
        case Step::Type:
          for (char c : st.text) k.handle(text_event(char32_t(c)), st.t);
          break;
        case Step::Press_:
          k.handle(key_event(st.text == "enter" ? Key::Enter : st.text == "bs" ? Key::Backspace : Key::Escape), st.t);
          break;
        case Step::Button:
          k.handle(button_event(st.text == "long" ? Press::Long : Press::Short), st.t);
          break;
        case Step::Frame:
          break;
      }
      const KioskFrame f = k.frame(st.t);
      EXPECT_EQ(f.mode, st.expect_mode) << s.name << " at t=" << st.t;
      EXPECT_EQ(f.typed, st.expect_typed) << s.name << " at t=" << st.t;
      EXPECT_EQ(f.spoken, st.expect_spoken) << s.name << " at t=" << st.t;
    }
    EXPECT_EQ(k.spoken_count(), s.expect_spoken_count) << s.name;
    EXPECT_EQ(k.dropped(), s.expect_dropped) << s.name;
  }
}

TEST(KioskStateTest, DropIsSaidOnScreen) {
  KioskOptions o;
  o.queue_capacity = 0;
  KioskState k(o, fake_track);
  for (char c : std::string("first")) k.handle(text_event(char32_t(c)), 0);
  k.handle(key_event(Key::Enter), 0);
  k.handle(text_event('x'), 0.1);
  k.handle(key_event(Key::Enter), 0.1);
  EXPECT_NE(k.frame(0.2).notice.find("dropped"), std::string_view::npos);
  EXPECT_TRUE(k.frame(4.0).notice.empty()) << "the notice goes after a few seconds";
}

TEST(KioskStateTest, MouthMovesWhileSpeakingAndRestsAfter) {
  KioskState k(KioskOptions{}, fake_track);
  for (char c : std::string("hello")) k.handle(text_event(char32_t(c)), 0);
  k.handle(key_event(Key::Enter), 1.0);
  auto weight_of = [](const core::VisemeBlend& b, core::Viseme v) {
    float w = 0;
    for (int i = 0; i < b.count; ++i) w += b.keys[i].viseme == v ? b.keys[i].weight : 0.f;
    return w;
  };
  const auto mid = k.frame(1.25).sample;
  EXPECT_GT(weight_of(mid, core::Viseme::AA), 0.f) << "speaking shows the utterance's visemes";
  const auto after = k.frame(2.0).sample;
  EXPECT_FLOAT_EQ(weight_of(after, core::Viseme::CM), 1.f);
}

// `off` hands on the paper's pairwise sample of the track: two keys, A with 1 - c, B with c.
TEST(KioskStateTest, PairwiseWhenCoarticulationIsOff) {
  KioskOptions o;
  o.coarticulation = core::Coarticulation::Off;
  KioskState k(o, fake_track);
  for (char c : std::string("hello")) k.handle(text_event(char32_t(c)), 0);
  k.handle(key_event(Key::Enter), 1.0);
  const auto mid = k.frame(1.25).sample;
  ASSERT_EQ(mid.count, 2);
  EXPECT_FLOAT_EQ(mid.keys[0].weight + mid.keys[1].weight, 1.f);
}

TEST(KioskStateTest, TextLimitAndUnicode) {
  KioskOptions o;
  o.max_chars = 3;
  KioskState k(o, fake_track);
  for (char32_t c : std::u32string(U"caf\u00e9!")) k.handle(text_event(c), 0);
  EXPECT_EQ(k.typed_utf8(), "caf");
  EXPECT_NE(k.frame(0).notice.find("limit"), std::string_view::npos);
  k.handle(key_event(Key::Backspace), 0);
  k.handle(text_event(U'\u00e9'), 0);
  EXPECT_EQ(k.typed_utf8(), "ca\xc3\xa9");
  k.handle(text_event(U'\x07'), 0);  // a control character is not text
  EXPECT_EQ(k.typed_utf8(), "ca\xc3\xa9");
}

TEST(KioskStateTest, IdleBlinksAtNaturalIntervals) {
  KioskOptions o;
  o.blink_min_s = 2;
  o.blink_max_s = 6;
  KioskState k(o, fake_track);
  // Over a minute at 60 fps, count blinks (rising edges of the weight) and their gaps.
  std::vector<double> starts;
  bool closed = false;
  float peak = 0;
  for (int i = 0; i < 3600; ++i) {
    const double t = i / 60.0;
    const float w = k.frame(t).blink;
    peak = std::max(peak, w);
    if (w > 0 && !closed) starts.push_back(t);
    closed = w > 0;
  }
  ASSERT_GE(starts.size(), 9u);
  ASSERT_LE(starts.size(), 31u);
  EXPECT_GE(peak, 0.99f) << "a blink closes the eyes fully";
  for (std::size_t i = 1; i < starts.size(); ++i) {
    EXPECT_GE(starts[i] - starts[i - 1], 2.0) << i;
    EXPECT_LE(starts[i] - starts[i - 1], 6.3) << i;
  }
  KioskOptions off = o;
  off.blink = false;
  KioskState still(off, fake_track);
  for (int i = 0; i < 600; ++i) EXPECT_EQ(still.frame(i / 60.0).blink, 0.f);
}

TEST(KioskStateTest, KeyboardUnplugKeepsTypedText) {
  KioskState k(KioskOptions{}, fake_track);
  for (char c : std::string("keep")) k.handle(text_event(char32_t(c)), 0);
  InputEvent gone;
  gone.kind = InputEvent::Kind::DeviceRemoved;
  k.handle(gone, 0.5);
  EXPECT_EQ(k.typed_utf8(), "keep");
  EXPECT_EQ(k.frame(0.6).mode, KioskMode::Typing);
}

}  // namespace
}  // namespace talkface::app
