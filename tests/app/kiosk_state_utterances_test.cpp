// KioskState's side of the control socket: agents' says queue and interrupt, stop ends the
// current utterance and drops (or keeps) the queue, every utterance ends exactly once, the
// mouth is at rest within 100 ms of a stop, Enter goes to an agent with on_enter = send, the
// waiting caption, captions off.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "app/fake_track.hpp"
#include "kiosk_state.hpp"

namespace talkface::app {
namespace {

using testing::fake_track;  // 0.1 s per character, AA in the middle

struct Recorder {
  std::vector<std::string> log;     // "start 1", "end 1 done", ...
  std::map<std::size_t, int> ends;  // serial -> utterance-ends seen
  void operator()(const UtteranceNote& n) {
    log.push_back(n.started ? "start " + std::to_string(n.serial)
                            : "end " + std::to_string(n.serial) + " " + end_name(n.end));
    if (!n.started) ++ends[n.serial];
  }
};

KioskState make(Recorder& rec, std::size_t queue = 4) {
  KioskOptions o;
  o.queue_capacity = queue;
  o.blink = false;
  KioskState s(o, fake_track);
  s.set_listener([&rec](const UtteranceNote& n) { rec(n); });
  return s;
}

platform::InputEvent typed(char32_t c) {
  platform::InputEvent e;
  e.kind = platform::InputEvent::Kind::Text;
  e.text = c;
  return e;
}

float cm_weight(const core::VisemeBlend& b) {
  float w = 0;
  for (std::uint8_t i = 0; i < b.count; ++i)
    if (b.keys[i].viseme == core::Viseme::CM) w += b.keys[i].weight;
  return w;
}

TEST(KioskStateUtterances, SaysQueueAndEachEndsOnceAsDone) {
  Recorder rec;
  KioskState s = make(rec);
  EXPECT_EQ(s.say("abcde", false, 0.0), 1u);  // 0.5 s
  EXPECT_EQ(s.say("xyz", false, 0.1), 2u);    // queued
  EXPECT_EQ(s.speaking_serial(), 1u);
  EXPECT_EQ(s.queued(), 1u);
  for (double t = 0; t < 1.2; t += 0.02) s.frame(t);
  EXPECT_EQ(rec.log, (std::vector<std::string>{"start 1", "end 1 done", "start 2", "end 2 done"}));
  EXPECT_EQ(s.mode(), KioskMode::Idle);
}

TEST(KioskStateUtterances, InterruptCutsTheCurrentOneAndKeepsTheQueue) {
  Recorder rec;
  KioskState s = make(rec);
  s.say("abcdefghij", false, 0.0);
  s.say("queued", false, 0.0);
  s.frame(0.3);
  EXPECT_EQ(s.say("now", true, 0.3), 3u);
  EXPECT_EQ(s.speaking_serial(), 3u);
  EXPECT_EQ(s.queued(), 1u);
  for (double t = 0.3; t < 2.0; t += 0.02) s.frame(t);
  EXPECT_EQ(rec.log, (std::vector<std::string>{"start 1", "end 1 interrupted", "start 3",
                                               "end 3 done", "start 2", "end 2 done"}));
}

TEST(KioskStateUtterances, StopDropsTheQueueOrLetsItPlayOn) {
  Recorder rec;
  KioskState s = make(rec);
  s.say("abcdefghij", false, 0.0);
  s.say("two", false, 0.0);
  s.say("three", false, 0.0);
  s.frame(0.2);
  s.stop(true, 0.2);
  EXPECT_EQ(s.mode(), KioskMode::Idle);
  EXPECT_EQ(rec.log, (std::vector<std::string>{"start 1", "end 1 interrupted", "end 2 dropped",
                                               "end 3 dropped"}));
  rec.log.clear();
  s.say("abcdefghij", false, 1.0);
  s.say("next", false, 1.0);
  s.stop(false, 1.1);
  EXPECT_EQ(rec.log, (std::vector<std::string>{"start 4", "end 4 interrupted", "start 5"}));
  s.stop(true, 1.2);
  s.stop(true, 1.3);  // nothing to stop: no note
  for (const auto& [serial, n] : rec.ends) EXPECT_EQ(n, 1) << serial;
  EXPECT_EQ(rec.ends.size(), 5u);
}

TEST(KioskStateUtterances, AFullQueueDropsTheNewOneWithItsOneEnd) {
  Recorder rec;
  KioskState s = make(rec, 1);
  s.handle(typed('a'), 0);  // typing does not change what agents may queue
  for (int i = 0; i < 70; ++i) s.say("abc", false, 0.0);  // agents may queue 64
  EXPECT_EQ(s.queued(), 64u);
  EXPECT_EQ(rec.ends.size(), 5u);  // the 66th to 70th: dropped at once
  for (const auto& [serial, n] : rec.ends) EXPECT_EQ(n, 1);
}

TEST(KioskStateUtterances, TheMouthIsAtRestWithin100msOfAStop) {
  Recorder rec;
  KioskState s = make(rec);
  s.say("abcdefghij", false, 0.0);
  const KioskFrame mid = s.frame(0.5);  // AA's target
  ASSERT_LT(cm_weight(mid.sample), 0.5f);
  s.stop(true, 0.5);
  float last = cm_weight(s.frame(0.5).sample);
  EXPECT_LT(last, 0.5f);  // eased, not snapped
  for (double t = 0.52; t <= 0.6; t += 0.02) {
    const float w = cm_weight(s.frame(t).sample);
    EXPECT_GE(w, last - 1e-6f) << t;  // towards rest, never back
    last = w;
  }
  EXPECT_FLOAT_EQ(cm_weight(s.frame(0.5 + kRestEaseSeconds).sample), 1.0f);
  EXPECT_LE(kRestEaseSeconds, 0.1);
}

TEST(KioskStateUtterances, EnterGoesToTheAgentAndTheKioskWaits) {
  Recorder rec;
  KioskState s = make(rec);
  std::vector<std::string> sent;
  s.set_enter_handler([&](std::string_view text, double) {
    sent.emplace_back(text);
    s.set_waiting(std::string(text));
    return true;  // send: not said
  });
  for (char c : std::string("hi")) s.handle(typed(char32_t(c)), 0);
  platform::InputEvent enter;
  enter.kind = platform::InputEvent::Kind::Key;
  enter.key = platform::Key::Enter;
  s.handle(enter, 0.1);
  EXPECT_EQ(sent, (std::vector<std::string>{"hi"}));
  const KioskFrame f = s.frame(0.2);
  EXPECT_EQ(f.mode, KioskMode::Waiting);
  EXPECT_EQ(std::string(f.typed), "hi \u2026");
  EXPECT_TRUE(rec.log.empty());  // nothing said
  s.say("answer", false, 0.3);
  EXPECT_EQ(s.frame(0.3).mode, KioskMode::Speaking);
  EXPECT_EQ(std::string(s.frame(0.31).typed), "");  // the waiting caption went with the answer
  s.set_captions(false);
  EXPECT_TRUE(s.frame(0.32).spoken.empty());
}

TEST(ControlConfig, TheControlSectionParsesAndRefusesByName) {
  auto c = parse_config(
      "[control]\ncontrol_socket = /run/talkface/control.sock\non_enter = send\n"
      "append_quiet_s = 2.5\nanswer_timeout_s = 20\nmax_say_bytes = 4096\n",
      "t.conf");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c.value().control_socket, "/run/talkface/control.sock");
  EXPECT_EQ(c.value().on_enter, OnEnter::Send);
  EXPECT_EQ(c.value().append_quiet_s, 2.5);
  EXPECT_EQ(c.value().answer_timeout_s, 20.0);
  EXPECT_EQ(c.value().max_say_bytes, 4096);
  auto bad = parse_config("[control]\non_enter = shout\nmax_say_bytes = 10\n", "t.conf");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message,
            "t.conf: [control] on_enter = 'shout': must be say, send or both\n"
            "t.conf: [control] max_say_bytes = '10': must be a whole number from 64 to 1048576");
}

}  // namespace
}  // namespace talkface::app
