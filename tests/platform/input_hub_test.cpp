// The device layer fails cleanly without hardware (no /dev/hidraw*, no /dev/gpiochip* here),
// and InputHub gathers events from stdin, scripts and test sources into one bounded queue.

#include "input/input_hub.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "input/gpio_button_source.hpp"
#include "input/hid_keyboard_source.hpp"
#include "input/script_source.hpp"
#include "input/stdin_source.hpp"
#include "input_test_util.hpp"

namespace talkface::platform::input {
namespace {

struct Log {
  std::vector<std::string> lines;
  LogFn fn() {
    return [this](const std::string& l) { lines.push_back(l); };
  }
  std::size_t count(const std::string& needle) const {
    std::size_t n = 0;
    for (const auto& l : lines) n += l.find(needle) != std::string::npos;
    return n;
  }
};

TEST(HidKeyboardSource, MissingHidrawNodeIsAClearError) {
  auto desc = read_report_descriptor("/dev/hidraw97");
  ASSERT_FALSE(desc.ok());
  EXPECT_EQ(desc.error().message, "hid: /dev/hidraw97: cannot read report descriptor: No such file or directory");

  Log log;
  auto src = HidKeyboardSource::create({}, log.fn());
  ASSERT_TRUE(src.ok()) << src.error().message;
  EventQueue q;
  core::Status st = src.value()->open_path("/dev/hidraw97", 0, q);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "hid: /dev/hidraw97: cannot read report descriptor: No such file or directory");
  EXPECT_EQ(q.size(), 0u);
}

TEST(HidKeyboardSource, NoKeyboardsIsSaidOnceAndScansGoOn) {
  Log log;
  auto src = HidKeyboardSource::create({"de", {0.4, 25}, 1.0}, log.fn());
  ASSERT_TRUE(src.ok()) << src.error().message;
  EventQueue q;
  for (double t = 0; t < 3.5; t += 0.1) src.value()->poll(t, q);
  EXPECT_EQ(q.size(), 0u);
  EXPECT_TRUE(src.value()->open_paths().empty());
  EXPECT_EQ(log.count("hid: no keyboard found; watching for one"), 1u);
  EXPECT_EQ(log.count("hid: layout de, dead keys compose, repeat after 400 ms at 25 Hz"), 1u);
  // The next scan is at most rescan_interval away.
  const double wake = src.value()->next_wakeup(3.45);
  EXPECT_GT(wake, 3.45);
  EXPECT_LE(wake, 4.45);
}

// Hot-plug scans on a folder standing in for /dev: what they open, what they pass over and
// when they look again. A regular file is no hidraw node: opening it fails (no report
// descriptor), so it is said once and skipped until it goes or a new file takes its place.
class HidScanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("talkface_hidscan_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Made beside the old one and renamed over it, so that it is certainly another inode.
  void make(const std::string& name) {
    std::ofstream(dir_ / (name + ".new")) << "not a device";
    std::filesystem::rename(dir_ / (name + ".new"), dir_ / name);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(HidScanTest, ListsOnlyHidrawNodesWithTheirStamps) {
  make("hidraw_t0");
  make("hidraw_t1");
  make("event3");
  const auto nodes = list_hidraw_nodes(dir_.string());
  ASSERT_EQ(nodes.size(), 2u);
  ASSERT_TRUE(nodes.count(path("hidraw_t0")));
  const NodeStamp before = nodes.at(path("hidraw_t0"));
  EXPECT_NE(before.inode, 0u);
  make("hidraw_t0");
  EXPECT_NE(list_hidraw_nodes(dir_.string()).at(path("hidraw_t0")), before);  // replaced: another stamp
  EXPECT_TRUE(list_hidraw_nodes((dir_ / "absent").string()).empty());
}

TEST_F(HidScanTest, ANodeThatIsNoKeyboardIsSaidOnceAndRetriedWhenReplacedOrReplugged) {
  Log log;
  HidConfig config;
  config.dev_dir = dir_.string();
  auto src = HidKeyboardSource::create(config, log.fn());
  ASSERT_TRUE(src.ok()) << src.error().message;
  EventQueue q;
  const std::string skipped = "hid: " + path("hidraw_t0") + ": cannot read report descriptor: HIDIOCGRDESCSIZE: ";
  make("hidraw_t0");
  double t = 0;
  auto run_for = [&](double seconds) {
    for (const double end = t + seconds; t < end; t += 0.1) src.value()->poll(t, q);
  };
  run_for(3.0);  // three scans
  EXPECT_EQ(log.count(skipped), 1u) << log.lines.back();
  EXPECT_EQ(log.count("hid: no keyboard found; watching for one"), 1u);
  make("hidraw_t0");  // another device at the same path: tried again, once
  run_for(3.0);
  EXPECT_EQ(log.count(skipped), 2u);
  std::filesystem::remove(path("hidraw_t0"));  // gone, then back: tried again
  run_for(2.0);
  make("hidraw_t0");
  run_for(2.0);
  EXPECT_EQ(log.count(skipped), 3u);
  // udev gives a new node its group and mode just after the kernel made it: the change of
  // ctime has it tried again, so a node first met before udev (EACCES) is not lost.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // past the kernel's coarse clock tick
  std::filesystem::permissions(path("hidraw_t0"), std::filesystem::perms::group_read, std::filesystem::perm_options::add);
  run_for(2.0);
  EXPECT_EQ(log.count(skipped), 4u);
  EXPECT_EQ(q.size(), 0u);
  EXPECT_TRUE(src.value()->open_paths().empty());
}

TEST(HidKeyboardSource, UnknownLayoutFailsCreation) {
  auto src = HidKeyboardSource::create({"qq", {}, 1.0}, nullptr);
  ASSERT_FALSE(src.ok());
  EXPECT_NE(src.error().message.find("hid: layout 'qq'"), std::string::npos);
}

struct GpioCase {
  const char* name;
  GpioConfig config;
  const char* message;
};

TEST(GpioButtonSource, MissingChipOrLineIsAClearError) {
  const GpioCase cases[] = {
      {"name", {"gpiochip0", "17", true, GpioBias::AsIs, {}}, "gpio: chip 'gpiochip0' not found (No such file or directory)"},
      {"path", {"/dev/gpiochip3", "BUTTON", true, GpioBias::PullUp, {}}, "gpio: chip '/dev/gpiochip3' not found (No such file or directory)"},
      {"label", {"pinctrl-bcm2711", "GPIO17", true, GpioBias::AsIs, {}}, "gpio: chip 'pinctrl-bcm2711' not found (No such file or directory)"},
      {"line_name_any_chip", {"", "BUTTON", true, GpioBias::AsIs, {}}, "gpio: line 'BUTTON' not found on any chip"},
      {"offset_needs_chip", {"", "17", true, GpioBias::AsIs, {}}, "gpio: line offset 17 needs a chip"},
      {"no_line", {"gpiochip0", "", true, GpioBias::AsIs, {}}, "gpio: no line given (gpio line = OFFSET or NAME)"},
  };
  for (const auto& c : cases) {
    auto src = GpioButtonSource::open(c.config, nullptr);
    ASSERT_FALSE(src.ok()) << c.name;
    EXPECT_EQ(src.error().message, c.message) << c.name;
  }
}

TEST(GpioButtonSource, ParsesBias) {
  GpioBias b = GpioBias::AsIs;
  EXPECT_TRUE(parse_gpio_bias("pull-up", &b));
  EXPECT_EQ(b, GpioBias::PullUp);
  EXPECT_TRUE(parse_gpio_bias("disable", &b));
  EXPECT_EQ(b, GpioBias::Disable);
  EXPECT_FALSE(parse_gpio_bias("up", &b));
}

TEST(InputHub, MissingButtonIsOneWarningAndTheAppRunsOn) {
  Log log;
  InputConfig config;
  config.gpio = true;
  config.gpio_config.chip = "gpiochip0";
  config.gpio_config.line = "17";
  auto hub = InputHub::create(config, log.fn());
  ASSERT_TRUE(hub.ok()) << hub.error().message;
  EXPECT_EQ(log.count("gpio: chip 'gpiochip0' not found (No such file or directory); running without the button"), 1u);
  EXPECT_EQ(hub.value().source_count(), 1u);  // HID only
  InputEvent ev[8];
  for (double t = 0; t < 2.5; t += 0.25) EXPECT_EQ(hub.value().poll(t, ev, 8), 0u);
  EXPECT_EQ(log.count("gpio:"), 1u);  // said once, not per poll
}

TEST(InputHub, BadLayoutIsAConfigurationError) {
  InputConfig config;
  config.hid_config.layout = "zz";
  auto hub = InputHub::create(config, [](const std::string&) {});
  ASSERT_FALSE(hub.ok());
  EXPECT_NE(hub.error().message.find("hid: layout 'zz'"), std::string::npos);
}

TEST(InputHub, StdinLinesBecomeKeys) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  InputConfig config;
  config.hid = false;
  auto hub = InputHub::create(config, [](const std::string&) {});
  ASSERT_TRUE(hub.ok());
  hub.value().add_source(std::make_unique<StdinSource>(p[0]));
  int fds[4];
  ASSERT_EQ(hub.value().fds(fds, 4), 1u);
  EXPECT_EQ(fds[0], p[0]);
  EXPECT_EQ(hub.value().timeout_ms(0), -1);  // nothing but the fd to wait for
  const std::string text = "h\xC3\xA9!\n\x7F\x1B";
  // Split inside the two-byte é: the decoder keeps the half for the next read.
  ASSERT_EQ(::write(p[1], text.data(), 2), 2);
  InputEvent ev[16];
  std::string got;
  for (std::size_t i = 0, n = hub.value().poll(1.0, ev, 16); i < n; ++i) got += test::describe(ev[i]);
  ASSERT_EQ(::write(p[1], text.data() + 2, text.size() - 2), static_cast<ssize_t>(text.size() - 2));
  for (std::size_t i = 0, n = hub.value().poll(1.1, ev, 16); i < n; ++i) got += test::describe(ev[i]);
  EXPECT_EQ(got, "hé!<Enter><Backspace><Escape>");
  ::close(p[1]);
  hub.value().poll(1.2, ev, 16);  // end of input: the source stops watching
  EXPECT_EQ(hub.value().fds(fds, 4), 0u);
  ::close(p[0]);
}

TEST(ScriptSource, ParsesAndReleasesOnTime) {
  auto events = parse_input_script(
      "# a test script\n"
      "pace 0.05\n"
      "0.5 type hi there\n"
      "1.2   key enter\n"
      "\n"
      "2.0 button long\n"
      "2.0 type \xC3\xA4\n");
  ASSERT_TRUE(events.ok()) << events.error().message;
  ASSERT_EQ(events.value().events.size(), 8u + 1 + 1 + 1);
  EXPECT_NEAR(events.value().events[7].time, 0.5 + 7 * 0.05, 1e-12);
  EXPECT_FALSE(events.value().end);

  ScriptSource src(std::move(events.value().events), 10.0);
  EventQueue q(64);
  src.poll(10.6, q);
  EXPECT_EQ(test::drain(q), "hi ");  // 10.5, 10.55, 10.6
  EXPECT_NEAR(src.next_wakeup(10.6), 10.65, 1e-9);
  src.poll(12.0, q);
  EXPECT_EQ(test::drain(q), "there<Enter><long>ä");
  EXPECT_TRUE(src.finished());
  EXPECT_TRUE(std::isinf(src.next_wakeup(12.0)));
}

TEST(ScriptSource, DevicesAndEnd) {
  auto r = parse_input_script("0.5 type ok\n3 unplug\n3.5 plug\n9 end\n", "kiosk.script");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto& ev = r.value().events;
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev[2].kind, InputEvent::Kind::DeviceRemoved);
  EXPECT_EQ(ev[3].kind, InputEvent::Kind::DeviceAdded);
  EXPECT_STREQ(ev[3].device, "script keyboard");
  ASSERT_TRUE(r.value().end);
  EXPECT_DOUBLE_EQ(*r.value().end, 9.0);
  auto bad = parse_input_script("1 key space\n", "kiosk.script");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "kiosk.script line 1: unknown key 'space'");
  // Binary junk is an error, never a crash.
  EXPECT_FALSE(parse_input_script(std::string_view("\x00\xff\xfe 1 type \x80\n", 13)).ok());
}

TEST(ScriptSource, ErrorsNameTheLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"0.5 key entr", "script line 1: unknown key 'entr'"},
      {"# c\nx type a", "script line 2: expected a time in seconds, got 'x'"},
      {"1 key enter\n0.5 key enter", "script line 2: time 0.5 goes backwards"},
      {"1 button medium", "script line 1: button needs short or long, got 'medium'"},
      {"1 jump", "script line 1: unknown action 'jump' (type, burst, key, button, unplug, plug, end)"},
      {"1 end\n2 key enter", "script line 2: events after 'end'"},
      {"1 end\n2 type a", "script line 2: events after 'end'"},  // was taken, and typed past the end
      {"1 type", "script line 1: type needs text"},
      {"1 burst", "script line 1: burst needs text"},
      {"pace fast", "script line 1: pace needs seconds, got 'fast'"},
  };
  for (auto [text, message] : cases) {
    auto r = parse_input_script(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.error().message, message);
  }
}

// A source that produces `n` text events at every poll.
class FloodSource final : public InputSource {
 public:
  explicit FloodSource(int n) : n_(n) {}
  void poll(double now, EventQueue& out) override {
    for (int i = 0; i < n_; ++i) {
      InputEvent e;
      e.text = U'x';
      e.time = now;
      out.push(e);
    }
  }

 private:
  int n_;
};

TEST(InputHub, FullQueueDropsAreCountedAndSaidOnce) {
  Log log;
  InputConfig config;
  config.hid = false;
  config.queue_capacity = 16;
  auto hub = InputHub::create(config, log.fn());
  ASSERT_TRUE(hub.ok());
  hub.value().add_source(std::make_unique<FloodSource>(20));
  InputEvent ev[8];
  EXPECT_EQ(hub.value().poll(0, ev, 8), 8u);   // 16 queued, 4 dropped, 8 handed out
  EXPECT_EQ(hub.value().dropped(), 4u);
  EXPECT_EQ(hub.value().timeout_ms(0), 0);     // events are waiting
  EXPECT_EQ(hub.value().poll(1, ev, 8), 8u);   // 8 left + 20 new into 8 free slots: 12 more dropped
  EXPECT_EQ(hub.value().dropped(), 16u);
  EXPECT_EQ(log.count("input: event queue full (16 events)"), 1u);
}

// `type` waits for room in a full queue; `burst` is delivered like a device's read and drops.
TEST(InputHub, ScriptTypeWaitsForRoomWhileABurstDrops) {
  struct Case {
    const char* script;
    std::uint64_t dropped_after_first_poll;
    const char* all_delivered;  // over two polls
  };
  const Case cases[] = {
      {"pace 0\n0.1 type abcdef\n", 0, "abcdef"},
      {"0.1 burst abcdef\n", 2, "abcd"},
      {"0.1 burst ab\n0.1 type cdef\n", 0, "abcdef"},
  };
  for (const Case& c : cases) {
    InputConfig config;
    config.hid = false;
    config.queue_capacity = 4;
    auto hub = InputHub::create(config, [](const std::string&) {});
    ASSERT_TRUE(hub.ok());
    auto script = parse_input_script(c.script);
    ASSERT_TRUE(script.ok()) << c.script;
    hub.value().add_source(std::make_unique<ScriptSource>(std::move(script.value())));
    InputEvent ev[8];
    std::string got;
    for (std::size_t n = hub.value().poll(1.0, ev, 8), i = 0; i < n; ++i) got += test::describe(ev[i]);
    EXPECT_EQ(hub.value().dropped(), c.dropped_after_first_poll) << c.script;
    for (std::size_t n = hub.value().poll(2.0, ev, 8), i = 0; i < n; ++i) got += test::describe(ev[i]);
    EXPECT_EQ(got, c.all_delivered) << c.script;
  }
}

TEST(InputHub, EventsComeOutInTimeOrder) {
  InputConfig config;
  config.hid = false;
  auto hub = InputHub::create(config, [](const std::string&) {});
  ASSERT_TRUE(hub.ok());
  auto later = parse_input_script("0.3 key enter\n");
  auto earlier = parse_input_script("0.1 type ab\n");
  ASSERT_TRUE(later.ok() && earlier.ok());
  hub.value().add_source(std::make_unique<ScriptSource>(std::move(later.value().events)));
  hub.value().add_source(std::make_unique<ScriptSource>(std::move(earlier.value().events)));
  EXPECT_EQ(hub.value().timeout_ms(0), 100);
  InputEvent ev[8];
  const std::size_t n = hub.value().poll(1.0, ev, 8);
  std::string got;
  for (std::size_t i = 0; i < n; ++i) got += test::describe(ev[i]);
  EXPECT_EQ(got, "ab<Enter>");
}

}  // namespace
}  // namespace talkface::platform::input
