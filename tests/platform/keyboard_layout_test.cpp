// Report streams through a whole HidKeyboard (descriptor, decoder, XKB layout) into text and
// keys: US and German layouts, Shift, Caps Lock, AltGr, dead keys, control keys.

#include "input/keyboard_layout.hpp"

#include <gtest/gtest.h>

#include "input/hid_keyboard.hpp"
#include "input/hid_usage_table.hpp"
#include "input_test_util.hpp"

namespace talkface::platform::input {
namespace {

using test::boot;
using test::Bytes;

// One key stroke: the modifiers held and the usages pressed, then everything released but the
// modifiers (a modifier change is its own stroke).
struct Stroke {
  std::uint8_t modifiers;
  std::vector<std::uint8_t> keys;
};

struct LayoutCase {
  const char* name;
  const char* layout;
  std::vector<Stroke> strokes;
  const char* expect;
};

constexpr std::uint8_t kShift = test::kShift, kAltGr = test::kAltGr, kCtrl = test::kCtrl;
// Usages by their US legends.
constexpr std::uint8_t a = 0x04, c = 0x06, e = 0x08, h = 0x0B, l = 0x0F, o = 0x12, q = 0x14,
                       y = 0x1C, z = 0x1D, k1 = 0x1E, k2 = 0x1F, k3 = 0x20, k7 = 0x24,
                       enter = 0x28, esc = 0x29, bksp = 0x2A, tab = 0x2B, space = 0x2C, minus = 0x2D,
                       equal = 0x2E, lbracket = 0x2F, semicolon = 0x33, quote = 0x34, grave = 0x35,
                       caps = 0x39, right = 0x4F, left = 0x50, del = 0x4C, kp_enter = 0x58, kp1 = 0x59,
                       k102 = 0x64;

const LayoutCase kCases[] = {
    {"us_hello", "us", {{0, {h}}, {0, {e}}, {0, {l}}, {0, {l}}, {0, {o}}, {0, {enter}}}, "hello<Enter>"},
    {"us_shift", "us", {{kShift, {h}}, {0, {e}}, {kShift, {k1}}, {test::kRightShift, {k2}}, {0, {semicolon}}},
     "He!@;"},
    {"us_caps_lock", "us", {{0, {caps}}, {0, {a}}, {0, {k1}}, {kShift, {a}}, {0, {caps}}, {0, {a}}}, "A1aa"},
    {"us_control_keys", "us",
     {{0, {bksp}}, {0, {esc}}, {0, {tab}}, {0, {left}}, {0, {right}}, {0, {del}}, {0, {kp_enter}}},
     "<Backspace><Escape><Tab><Left><Right><Delete><Enter>"},
    {"us_ctrl_letter_is_no_text", "us", {{kCtrl, {c}}, {0, {c}}}, "c"},
    {"us_keypad_digits_numlock_on", "us", {{0, {kp1}}}, "1"},
    {"us_altgr_is_plain_alt", "us", {{kAltGr, {q}}}, "q"},
    {"de_yz_swapped", "de", {{0, {y}}, {0, {z}}}, "zy"},
    {"de_umlauts", "de", {{0, {semicolon}}, {0, {quote}}, {0, {lbracket}}, {0, {minus}}}, "öäüß"},
    {"de_shift_digits", "de", {{kShift, {k2}}, {kShift, {k3}}, {kShift, {k7}}}, "\"§/"},
    {"de_altgr", "de", {{kAltGr, {q}}, {kAltGr, {e}}, {kAltGr, {k7}}, {kAltGr, {k102}}}, "@€{|"},
    {"de_less_greater", "de", {{0, {k102}}, {kShift, {k102}}}, "<>"},
    {"de_caps_lock_umlaut", "de", {{0, {caps}}, {0, {semicolon}}, {0, {y}}}, "ÖZ"},
    {"de_dead_circumflex", "de", {{0, {grave}}, {0, {e}}, {0, {grave}}, {0, {space}}}, "ê^"},
    {"de_dead_acute_grave", "de", {{0, {equal}}, {0, {e}}, {kShift, {equal}}, {0, {a}}}, "éà"},
    {"de_nodeadkeys_variant", "de(nodeadkeys)", {{0, {grave}}, {0, {e}}}, "^e"},
};

class LayoutTest : public ::testing::TestWithParam<LayoutCase> {};

TEST_P(LayoutTest, TypesTheText) {
  const LayoutCase& lc = GetParam();
  auto layout = KeyboardLayout::create(lc.layout);
  ASSERT_TRUE(layout.ok()) << layout.error().message;
  ASSERT_TRUE(layout.value().composes()) << "the Compose table (libx11-data) is missing";
  auto kb = HidKeyboard::create(test::kBootKeyboard, layout.value(), RepeatConfig{0.5, 0}, "test");
  ASSERT_TRUE(kb.ok()) << kb.error().message;
  EventQueue events(256);
  double t = 0;
  std::uint8_t held_mods = 0;
  for (const Stroke& s : lc.strokes) {
    if (s.modifiers != held_mods) {
      kb.value().on_report(boot(s.modifiers), t += 0.01, events);
      held_mods = s.modifiers;
    }
    kb.value().on_report(boot(s.modifiers, s.keys), t += 0.01, events);
    kb.value().on_report(boot(s.modifiers), t += 0.01, events);
  }
  EXPECT_EQ(test::drain(events), lc.expect);
}

INSTANTIATE_TEST_SUITE_P(Layouts, LayoutTest, ::testing::ValuesIn(kCases),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(KeyboardLayout, UnknownLayoutNamesIt) {
  auto layout = KeyboardLayout::create("xx-no-such");
  ASSERT_FALSE(layout.ok());
  EXPECT_NE(layout.error().message.find("hid: layout 'xx-no-such'"), std::string::npos) << layout.error().message;
  auto bad = KeyboardLayout::create("de(nodeadkeys");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("LAYOUT(VARIANT)"), std::string::npos);
}

TEST(KeyboardLayout, StateIsPerKeyboard) {
  auto layout = KeyboardLayout::create("us");
  ASSERT_TRUE(layout.ok());
  KeyboardState one = layout.value().new_state();
  KeyboardState two = layout.value().new_state();
  one.press(usage::kLeftShift);
  EXPECT_EQ(one.press(a).text, U'A');
  EXPECT_EQ(two.press(a).text, U'a');
  one.press(caps);
  EXPECT_TRUE(one.caps_lock());
  EXPECT_FALSE(two.caps_lock());
  EXPECT_TRUE(one.repeats(a));
  EXPECT_FALSE(one.repeats(usage::kLeftShift));
}

TEST(KeyboardLayout, NotAKeyboardDescriptorIsRefused) {
  auto layout = KeyboardLayout::create("us");
  ASSERT_TRUE(layout.ok());
  const Bytes consumer_only = {0x05, 0x0C, 0x09, 0x01, 0xA1, 0x01, 0x15, 0x00, 0x26, 0x3C, 0x02, 0x19, 0x00,
                               0x2A, 0x3C, 0x02, 0x75, 0x10, 0x95, 0x01, 0x81, 0x00, 0xC0};
  auto kb = HidKeyboard::create(consumer_only, layout.value(), {}, "hidraw3");
  ASSERT_FALSE(kb.ok());
  EXPECT_EQ(kb.error().message, "hidraw3: not a keyboard (usage page 0x0c usage 0x01)");
}

TEST(HidUsageTable, MatchesTheKernelsTable) {
  // Spot checks against linux/input-event-codes.h.
  const std::pair<std::uint8_t, std::uint16_t> rows[] = {
      {0x00, 0}, {0x04, 30}, {0x1D, 44}, {0x1E, 2}, {0x27, 11}, {0x28, 28}, {0x2C, 57}, {0x35, 41},
      {0x39, 58}, {0x45, 88}, {0x4F, 106}, {0x58, 96}, {0x64, 86}, {0xE0, 29}, {0xE6, 100}, {0xE7, 126},
  };
  for (auto [u, code] : rows) EXPECT_EQ(hid_usage_to_evdev(u), code) << int(u);
}

}  // namespace
}  // namespace talkface::platform::input
