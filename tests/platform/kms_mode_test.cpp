// Mode requests and the mode choice rule, over tables of modes; refresh from mode timings.

#include "display/kms_mode.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace talkface::platform::display {
namespace {

using Kind = ModeRequest::Kind;

struct ParseCase {
  const char* text;
  ModeRequest want;
};

TEST(KmsModeRequest, ParsesGoodRequests) {
  const ParseCase cases[] = {
      {"", {Kind::Automatic, 0, 0, 0}},
      {"auto", {Kind::Automatic, 0, 0, 0}},
      {"preferred", {Kind::Automatic, 0, 0, 0}},
      {"  auto\n", {Kind::Automatic, 0, 0, 0}},
      {"largest", {Kind::Largest, 0, 0, 0}},
      {"1280x720", {Kind::Size, 1280, 720, 0}},
      {" 1280x720 ", {Kind::Size, 1280, 720, 0}},
      {"1920X1080", {Kind::Size, 1920, 1080, 0}},
      {"1920x1080@60", {Kind::Size, 1920, 1080, 60000}},
      {"1920x1080@59.94", {Kind::Size, 1920, 1080, 59940}},
      {"640x480@75.5", {Kind::Size, 640, 480, 75500}},
      {"3840x2160@29.970", {Kind::Size, 3840, 2160, 29970}},
      {"1x1@1000", {Kind::Size, 1, 1, 1000000}},
      {"16384x16384@0.001", {Kind::Size, 16384, 16384, 1}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string("'") + c.text + "'");
    auto r = parse_mode_request(c.text);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value(), c.want);
  }
}

struct BadCase {
  const char* text;
  const char* reason;  // a part of the message
};

TEST(KmsModeRequest, RejectsBadRequestsWithTheReason) {
  const BadCase cases[] = {
      {"1920", "missing 'x'"},
      {"1920x", "height"},
      {"x1080", "width"},
      {"0x720", "width"},
      {"1280x0", "height"},
      {"-1280x720", "width"},
      {"+1280x720", "width"},
      {"16385x720", "width"},
      {"99999999999x1", "width"},
      {"1280x99999999999", "height"},
      {"1280 x 720", "missing 'x'"},
      {"1280x720x3", "unexpected text"},
      {"1280x720@", "refresh"},
      {"1280x720@abc", "refresh"},
      {"1280x720@0", "refresh"},
      {"1280x720@0.000", "refresh"},
      {"1280x720@-60", "refresh"},
      {"1280x720@60hz", "refresh"},
      {"1280x720@60.", "refresh"},
      {"1280x720@.5", "refresh"},
      {"1280x720@59.9401", "refresh"},
      {"1280x720@1000.001", "refresh"},
      {"1280x720@60@60", "refresh"},
      {"automatic", "width"},
      {"Largest", "width"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string("'") + c.text + "'");
    auto r = parse_mode_request(c.text);
    ASSERT_FALSE(r.ok());
    const std::string& m = r.error().message;
    EXPECT_EQ(m.rfind("kms: bad mode request '" + std::string(c.text) + "'", 0), 0u) << m;
    EXPECT_NE(m.find(c.reason), std::string::npos) << m;
    EXPECT_NE(m.find("WxH@Hz"), std::string::npos) << m;  // says what is expected
  }
}

TEST(KmsModeRequest, FormatsAsTheUserWouldWriteIt) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "auto"},          {"largest", "largest"},         {"1280X720", "1280x720"},
      {"1280x720@60", "1280x720@60"}, {"1920x1080@59.94", "1920x1080@59.94"},
      {"640x480@75.5", "640x480@75.50"},
  };
  for (const auto& [in, out] : cases) {
    auto r = parse_mode_request(in);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(format_mode_request(r.value()), out) << in;
  }
}

struct RefreshCase {
  const char* what;
  ModeTimings t;
  std::int64_t mhz;
};

TEST(KmsModeTimings, RefreshFromThePixelClock) {
  const RefreshCase cases[] = {
      {"CEA 1080p60", {148500, 2200, 1125, 0, false, false}, 60000},
      {"CEA 1080p59.94 (vrefresh says 60)", {148352, 2200, 1125, 0, false, false}, 59940},
      {"CEA 1080p50", {148500, 2640, 1125, 0, false, false}, 50000},
      {"CEA 720p60", {74250, 1650, 750, 0, false, false}, 60000},
      {"CEA 1080i60: the field rate", {74250, 2200, 1125, 0, true, false}, 60000},
      {"VGA 640x480", {25175, 800, 525, 0, false, false}, 59940},
      {"vkms 1024x768 (DMT)", {65000, 1344, 806, 0, false, false}, 60004},
      {"doublescan 320x240", {12588, 800, 525, 0, false, true}, 14986},
      {"vscan 2", {25175, 800, 525, 2, false, false}, 29970},
      {"vscan 1 is once", {25175, 800, 525, 1, false, false}, 59940},
      {"no clock", {0, 800, 525, 0, false, false}, 0},
      {"no htotal", {25175, 0, 525, 0, false, false}, 0},
  };
  for (const auto& c : cases) EXPECT_EQ(refresh_millihertz(c.t), c.mhz) << c.what;
}

TEST(KmsModeTimings, PeriodFromRefresh) {
  EXPECT_EQ(refresh_period_ns(60000), 16666667);
  EXPECT_EQ(refresh_period_ns(59940), 16683350);
  EXPECT_EQ(refresh_period_ns(50000), 20000000);
  EXPECT_EQ(refresh_period_ns(1000), 1000000000);
  EXPECT_EQ(refresh_period_ns(0), 0);
  EXPECT_EQ(refresh_period_ns(-5), 0);
}

TEST(KmsModeTimings, FormatsModes) {
  EXPECT_EQ(format_mode({1920, 1080, 60000, false, false}), "1920x1080@60");
  EXPECT_EQ(format_mode({1920, 1080, 59940, false, false}), "1920x1080@59.94");
  EXPECT_EQ(format_mode({1920, 1080, 60000, false, true}), "1920x1080i@60");
  EXPECT_EQ(format_mode({1024, 768, 60004, true, false}), "1024x768@60");
}

// A typical HDMI monitor's list, in the order a connector gives it.
const std::vector<ModeEntry> kMonitor = {
    {1920, 1080, 60000, true, false},   // 0 preferred
    {1920, 1080, 59940, false, false},  // 1
    {1920, 1080, 50000, false, false},  // 2
    {1920, 1080, 60000, false, true},   // 3 interlaced
    {1280, 720, 60000, false, false},   // 4
    {1280, 720, 50000, false, false},   // 5
    {3840, 2160, 30000, false, false},  // 6 largest
    {640, 480, 59940, false, false},    // 7
};

// No preferred flag (some projectors, some virtual connectors).
const std::vector<ModeEntry> kNoPreferred = {
    {1280, 720, 60000, false, false},   // 0
    {1920, 1080, 50000, false, false},  // 1
    {1920, 1080, 60000, false, true},   // 2 interlaced, same area and refresh as 3
    {1920, 1080, 60000, false, false},  // 3 largest
    {1920, 1080, 60000, false, false},  // 4 a duplicate of 3: the earlier wins
};

// The preferred entry is broken (a zero refresh); a second preferred entry follows.
const std::vector<ModeEntry> kOddFlags = {
    {1600, 900, 0, true, false},        // 0 unusable
    {800, 600, 60000, false, false},    // 1
    {1024, 768, 60004, true, false},    // 2 first usable preferred
    {1280, 1024, 60020, true, false},   // 3 also preferred
    {1280, 720, 60000, false, false},   // 4
    {1280, 720, 50000, true, false},    // 5 preferred of its size, lower refresh
};

struct ChooseCase {
  const char* request;
  const std::vector<ModeEntry>* modes;
  ModeChoice want;
};

TEST(KmsModeChoice, FollowsTheRuleOverTables) {
  using R = ModeRule;
  const ChooseCase cases[] = {
      {"", &kMonitor, {0, R::Preferred, false}},
      {"largest", &kMonitor, {6, R::Largest, false}},
      {"1920x1080", &kMonitor, {0, R::Requested, false}},       // the preferred of that size
      {"1920x1080@60", &kMonitor, {0, R::Requested, false}},    // exact, progressive
      {"1920x1080@59.94", &kMonitor, {1, R::Requested, false}},
      {"1920x1080@59.5", &kMonitor, {1, R::Requested, false}},  // nearest within 1 Hz
      {"1920x1080@50", &kMonitor, {2, R::Requested, false}},
      {"1920x1080@55", &kMonitor, {0, R::Preferred, true}},     // nothing within 1 Hz
      {"1280x720", &kMonitor, {4, R::Requested, false}},        // highest refresh
      {"1280x720@50", &kMonitor, {5, R::Requested, false}},
      {"1280x720@60.9", &kMonitor, {4, R::Requested, false}},
      {"1280x720@61.1", &kMonitor, {0, R::Preferred, true}},
      {"1024x768", &kMonitor, {0, R::Preferred, true}},
      {"3840x2160@60", &kMonitor, {0, R::Preferred, true}},
      {"", &kNoPreferred, {3, R::Largest, false}},
      {"largest", &kNoPreferred, {3, R::Largest, false}},
      {"1920x1080", &kNoPreferred, {3, R::Requested, false}},
      {"1920x1080@60", &kNoPreferred, {3, R::Requested, false}},
      {"800x600", &kNoPreferred, {3, R::Largest, true}},
      {"", &kOddFlags, {2, R::Preferred, false}},
      {"largest", &kOddFlags, {3, R::Largest, false}},
      {"1600x900", &kOddFlags, {2, R::Preferred, true}},  // the only 1600x900 is unusable
      {"1280x720", &kOddFlags, {5, R::Requested, false}},  // preferred of its size first
      {"1280x720@60", &kOddFlags, {4, R::Requested, false}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string("'") + c.request + "'");
    auto req = parse_mode_request(c.request);
    ASSERT_TRUE(req.ok());
    auto got = choose_mode(*c.modes, req.value());
    ASSERT_TRUE(got.ok()) << got.error().message;
    EXPECT_EQ(got.value().index, c.want.index);
    EXPECT_EQ(got.value().rule, c.want.rule) << mode_rule_name(got.value().rule);
    EXPECT_EQ(got.value().request_not_offered, c.want.request_not_offered);
  }
}

TEST(KmsModeChoice, NoUsableModeIsAnError) {
  const std::vector<ModeEntry> empty;
  const std::vector<ModeEntry> broken = {{0, 0, 60000, true, false}, {1280, 720, 0, false, false},
                                         {0, 720, 60000, false, false}};
  for (const char* request : {"", "largest", "1280x720", "1280x720@60"}) {
    auto req = parse_mode_request(request);
    ASSERT_TRUE(req.ok());
    for (const auto* table : {&empty, &broken}) {
      auto got = choose_mode(*table, req.value());
      ASSERT_FALSE(got.ok()) << request;
      EXPECT_EQ(got.error().message.rfind("kms: no usable mode", 0), 0u) << got.error().message;
      EXPECT_NE(got.error().message.find(std::to_string(table->size()) + " mode(s)"), std::string::npos);
    }
  }
}

TEST(KmsModeChoice, RuleNames) {
  EXPECT_STREQ(mode_rule_name(ModeRule::Requested), "requested");
  EXPECT_STREQ(mode_rule_name(ModeRule::Preferred), "preferred");
  EXPECT_STREQ(mode_rule_name(ModeRule::Largest), "largest");
}

}  // namespace
}  // namespace talkface::platform::display
