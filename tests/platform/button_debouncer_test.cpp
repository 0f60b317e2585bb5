// Debounce and press classification over tables of edge timings (milliseconds).

#include "input/button_debouncer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace talkface::platform::input {
namespace {

struct Edge {
  double ms;
  bool pressed;
};

struct DebounceCase {
  const char* name;
  ButtonConfig config;
  bool pressed_at_start;
  std::vector<Edge> edges;
  double end_ms;           // advance() to here after the last edge
  const char* expect;      // "S" short, "L" long, one letter per press
  std::vector<double> held_ms;
};

const ButtonConfig kDefault{0.020, 0.800};

const DebounceCase kCases[] = {
    {"clean_short", kDefault, false, {{100, true}, {250, false}}, 400, "S", {150}},
    {"clean_long", kDefault, false, {{100, true}, {1100, false}}, 1200, "L", {1000}},
    // Contact bounce on press and release: still one press, timed from the settled edges.
    {"bouncy_short", kDefault, false,
     {{100, true}, {101, false}, {103, true}, {104, false}, {106, true}, {300, false}, {302, true}, {305, false}},
     400, "S", {199}},
    // A 5 ms glitch is no press.
    {"glitch", kDefault, false, {{100, true}, {105, false}}, 400, "", {}},
    // 19 ms is too short, 20 ms is enough (debounce default 20 ms).
    {"just_under_debounce", kDefault, false, {{100, true}, {119, false}}, 400, "", {}},
    {"exactly_debounce", kDefault, false, {{100, true}, {120, false}}, 400, "S", {20}},
    // The long threshold is inclusive: 800 ms is long, 799 ms short.
    {"long_boundary", kDefault, false, {{0, true}, {799, false}, {1000, true}, {1800, false}}, 2000, "SL", {799, 800}},
    // A release not yet stable at the end is not reported.
    {"release_pending", kDefault, false, {{0, true}, {200, false}}, 210, "", {}},
    // A button held when watching begins gives no press when let go; the next one counts.
    {"held_at_start", kDefault, true, {{300, false}, {500, true}, {600, false}}, 700, "S", {100}},
    // Two quick presses 50 ms apart are two presses.
    {"double_press", kDefault, false, {{0, true}, {60, false}, {110, true}, {170, false}}, 300, "SS", {60, 60}},
    // Debounce 50 ms, long 300 ms: a 40 ms bounce gap is ignored, the press lasts 350 ms.
    {"custom_config", {0.050, 0.300}, false, {{0, true}, {100, false}, {140, true}, {350, false}}, 500, "L", {350}},
    // A duplicated edge (same level twice, as after a missed event) changes nothing.
    {"duplicate_edge", kDefault, false, {{0, true}, {10, true}, {100, false}, {110, false}}, 300, "S", {100}},
};

class DebounceTest : public ::testing::TestWithParam<DebounceCase> {};

TEST_P(DebounceTest, Presses) {
  const DebounceCase& c = GetParam();
  ButtonDebouncer d(c.config, c.pressed_at_start);
  std::string got;
  std::vector<double> held;
  auto take = [&](const std::optional<ButtonPress>& p) {
    if (!p) return;
    got += p->press == Press::Short ? "S" : "L";
    held.push_back(p->held * 1000);
  };
  // Edges, with advance() between them every millisecond as a poll loop would.
  double t = 0;
  for (const Edge& e : c.edges) {
    for (; t < e.ms; t += 1) take(d.advance(t / 1000));
    take(d.edge(e.ms / 1000, e.pressed));
  }
  for (; t <= c.end_ms; t += 1) take(d.advance(t / 1000));
  EXPECT_EQ(got, c.expect);
  ASSERT_EQ(held.size(), c.held_ms.size());
  for (std::size_t i = 0; i < held.size(); ++i) EXPECT_NEAR(held[i], c.held_ms[i], 1e-6);
}

TEST_P(DebounceTest, EdgesAloneGiveTheSamePresses) {
  // Without advance() between edges (the app slept until the next edge), the edges still
  // confirm the earlier levels; the final advance confirms the last.
  const DebounceCase& c = GetParam();
  ButtonDebouncer d(c.config, c.pressed_at_start);
  std::string got;
  for (const Edge& e : c.edges)
    if (auto p = d.edge(e.ms / 1000, e.pressed)) got += p->press == Press::Short ? "S" : "L";
  if (auto p = d.advance(c.end_ms / 1000)) got += p->press == Press::Short ? "S" : "L";
  EXPECT_EQ(got, c.expect);
}

INSTANTIATE_TEST_SUITE_P(Edges, DebounceTest, ::testing::ValuesIn(kCases),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(ButtonDebouncer, NextWakeupIsTheDebounceDeadline) {
  ButtonDebouncer d;
  EXPECT_TRUE(std::isinf(d.next_wakeup()));
  d.edge(1.0, true);
  EXPECT_NEAR(d.next_wakeup(), 1.020, 1e-12);
  d.advance(1.020);
  EXPECT_TRUE(d.pressed());
  EXPECT_TRUE(std::isinf(d.next_wakeup()));
}

}  // namespace
}  // namespace talkface::platform::input
