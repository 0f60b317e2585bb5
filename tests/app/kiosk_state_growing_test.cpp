// KioskState with growing speech (a voice that makes an utterance while it is said,
// firmware_app/kiosk_voice.hpp): an utterance begins empty and holds until its chunks come;
// it never ends before its last chunk; the sound's clock (hear) moves it to what is heard,
// and without it the frame clock runs on from there.
#include <gtest/gtest.h>

#include <string>

#include "fake_track.hpp"
#include "kiosk_state.hpp"

namespace talkface::app {
namespace {

using testing::fake_track_of;
core::Track track_of(double d) { return fake_track_of(d); }

void say(KioskState& k, const std::string& text, double now) {
  for (char c : text) {
    platform::InputEvent e;
    e.kind = platform::InputEvent::Kind::Text;
    e.text = char32_t(c);
    k.handle(e, now);
  }
  platform::InputEvent enter;
  enter.kind = platform::InputEvent::Kind::Key;
  enter.key = platform::Key::Enter;
  k.handle(enter, now);
}

KioskState growing() {
  KioskOptions o;
  o.growing_speech = true;
  o.blink = false;
  return KioskState(o, [](std::string_view) { return core::Track(); });  // a voice: empty at first
}

// (Only the mode is read: when an utterance ends says where in its track the state is.)
TEST(KioskStateGrowingTest, HoldsUntilTheChunksComeAndEndsOnlyAfterTheLast) {
  KioskState k = growing();
  say(k, "hello", 1.0);
  EXPECT_EQ(k.frame(1.0).mode, KioskMode::Speaking);
  EXPECT_EQ(k.frame(1.5).mode, KioskMode::Speaking);  // nothing made yet: it waits, not ends
  k.grow(1, track_of(1.0), false);                    // the first chunk, 1 s
  EXPECT_EQ(k.frame(3.0).mode, KioskMode::Speaking);  // past the chunk: the next is not made
  k.grow(1, track_of(2.0), true);                     // both chunks, 2 s in all, complete
  // It held at 1.0 s of 2 at 3.0, so it ends at 4.0, not at 1.5 + 2.
  EXPECT_EQ(k.frame(3.95).mode, KioskMode::Speaking);
  EXPECT_EQ(k.frame(4.05).mode, KioskMode::Idle);
}

TEST(KioskStateGrowingTest, TheSoundsClockMovesTheUtterance) {
  KioskState k = growing();
  say(k, "hello", 0.0);
  k.grow(1, track_of(1.0), true);
  k.hear(1, 0.9);  // the sound's clock: 0.9 s heard at this frame, whatever its time
  EXPECT_EQ(k.frame(10.0).mode, KioskMode::Speaking);
  k.hear(1, 0.2);  // the sound fell behind (a slow start, an underrun): the lips wait for it
  EXPECT_EQ(k.frame(10.1).mode, KioskMode::Speaking);
  // No more readings (the card went away): the frame clock runs on from the last one.
  EXPECT_EQ(k.frame(10.85).mode, KioskMode::Speaking);
  EXPECT_EQ(k.frame(10.95).mode, KioskMode::Idle);
}

TEST(KioskStateGrowingTest, ChunksAndHearingOfAnotherUtteranceAreIgnored) {
  KioskState k = growing();
  say(k, "one", 0.0);
  k.grow(2, track_of(1.0), true);  // not the one being said
  k.hear(2, 0.5);
  EXPECT_EQ(k.frame(5.0).mode, KioskMode::Speaking);  // still waits for its own chunks
  k.grow(1, track_of(0.3), true);
  EXPECT_EQ(k.frame(5.25).mode, KioskMode::Speaking);
  EXPECT_EQ(k.frame(5.35).mode, KioskMode::Idle);
  EXPECT_EQ(k.spoken_count(), 1u);
}

TEST(KioskStateGrowingTest, WithoutGrowingAnEmptyTrackEndsAtOnce) {
  KioskState k(KioskOptions{}, [](std::string_view) { return core::Track(); });
  say(k, "x", 0.0);
  EXPECT_EQ(k.frame(0.0).mode, KioskMode::Idle);
}

}  // namespace
}  // namespace talkface::app
