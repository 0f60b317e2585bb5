#include "app_config.hpp"

#include <gtest/gtest.h>

namespace talkface::app {
namespace {

TEST(AppConfigTest, EveryKeyParses) {
  const char* text = R"(# a kiosk
[display]
backend = headless
headless_fallback = yes
device = /dev/dri/card1
mode = 1280x720@60
fit = fill
passes = exact
kms_api = legacy
[input]
sources = hid, stdin
layout = de
variant = nodeadkeys
repeat_delay_ms = 400
repeat_rate_hz = 25
[gpio]
chip = pinctrl-bcm2711
line = BUTTON
active_low = false
debounce_ms = 30
long_press_ms = 1000
short_press = say
long_press = none
[face]
dir = /srv/faces/anna
[speech]
wpm = 150.5
max_chars = 500
queue = 2
coarticulation = off
audio_device = plughw:CARD=Device
[caption]
font = /usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf
size_px = 48
[idle]
blink = off
blink_min_s = 3
blink_max_s = 8
motion = 0.7
)";
  auto r = parse_config(text, "kiosk.conf");
  ASSERT_TRUE(r) << r.error().message;
  const AppConfig& c = r.value();
  EXPECT_EQ(c.display, DisplayBackend::Headless);
  EXPECT_TRUE(c.headless_fallback);
  EXPECT_EQ(c.drm_device, "/dev/dri/card1");
  EXPECT_EQ(c.mode, "1280x720@60");
  EXPECT_EQ(c.fit, FitMode::Fill);
  EXPECT_EQ(c.passes, PassMode::Exact);
  EXPECT_EQ(c.kms_api, KmsApi::Legacy);
  EXPECT_TRUE(c.input_hid);
  EXPECT_FALSE(c.input_gpio);
  EXPECT_TRUE(c.input_stdin);
  EXPECT_EQ(c.layout, "de");
  EXPECT_EQ(c.layout_variant, "nodeadkeys");
  EXPECT_EQ(c.repeat_delay_ms, 400);
  EXPECT_EQ(c.repeat_rate_hz, 25);
  EXPECT_EQ(c.gpio_chip, "pinctrl-bcm2711");
  EXPECT_EQ(c.gpio_line, "BUTTON");
  EXPECT_FALSE(c.gpio_active_low);
  EXPECT_EQ(c.debounce_ms, 30);
  EXPECT_EQ(c.long_press_ms, 1000);
  EXPECT_EQ(c.short_press, ButtonAction::Say);
  EXPECT_EQ(c.long_press, ButtonAction::None);
  EXPECT_EQ(c.face_dir, "/srv/faces/anna");
  EXPECT_DOUBLE_EQ(c.wpm, 150.5);
  EXPECT_EQ(c.max_chars, 500);
  EXPECT_EQ(c.queue, 2);
  EXPECT_EQ(c.coarticulation, core::Coarticulation::Off);
  EXPECT_EQ(c.audio_device, "plughw:CARD=Device");
  EXPECT_EQ(c.font_px, 48);
  EXPECT_FALSE(c.blink);
  EXPECT_DOUBLE_EQ(c.blink_max_s, 8);
  EXPECT_DOUBLE_EQ(c.motion, 0.7);
}

TEST(AppConfigTest, EmptyTextKeepsDefaults) {
  auto r = parse_config("", "empty.conf");
  ASSERT_TRUE(r);
  EXPECT_EQ(r.value().display, DisplayBackend::Kms);
  EXPECT_EQ(r.value().kms_api, KmsApi::Automatic);
  EXPECT_EQ(r.value().queue, 4);
  EXPECT_EQ(r.value().audio_device, "default");
  EXPECT_EQ(r.value().coarticulation, core::Coarticulation::On);
  EXPECT_EQ(r.value().passes, PassMode::Auto);
  EXPECT_EQ(r.value().debounce_ms, 20);
  EXPECT_EQ(r.value().long_press_ms, 800);
  EXPECT_DOUBLE_EQ(r.value().motion, 0.3);
}

struct BadCase {
  const char* text;
  const char* expect;  // a part of the message
};

const BadCase kBad[] = {
    {"[display]\nbackend = x11\n", "bad.conf: [display] backend = 'x11': must be kms or headless"},
    {"[display]\nbrightness = 3\n", "bad.conf: [display] brightness = '3': unknown key"},
    {"[sound]\nvolume = 3\n", "unknown section [sound]"},
    {"[speech]\nwpm = fast\n", "[speech] wpm = 'fast': must be a number from 60 to 400"},
    {"[speech]\nwpm = 1000\n", "must be a number from 60 to 400"},
    {"[speech]\nqueue = -1\n", "[speech] queue = '-1': must be a whole number from 0 to 64"},
    {"[speech]\naudio_device =\n", "[speech] audio_device = '': must name an ALSA PCM"},
    {"[speech]\nmax_chars = 12abc\n", "must be a whole number from 1 to 100000"},
    {"[speech]\ncoarticulation = yes\n", "[speech] coarticulation = 'yes': must be on or off"},
    {"[display]\npasses = one\n", "[display] passes = 'one': must be auto or exact"},
    {"[gpio]\nactive_low = maybe\n", "must be true or false"},
    {"[gpio]\nshort_press = dance\n", "must be say-or-repeat, say, repeat, clear or none"},
    {"[input]\nsources = hid,mouse\n", "unknown input 'mouse'"},
    {"[idle]\nblink_min_s = 9\nblink_max_s = 3\n", "blink_min_s is above blink_max_s"},
    {"[idle]\nmotion = 2\n", "[idle] motion = '2': must be a number from 0 to 1"},
    {"[display]\nkms_api = atomc\n", "bad.conf: [display] kms_api = 'atomc': must be auto, atomic or legacy"},
    {"[display]\nkms_api = Atomic\n", "kms_api = 'Atomic': must be auto, atomic or legacy"},
    {"[display\nbackend = kms\n", "bad.conf:1: not a section"},
    {"just words\n", "bad.conf:1: not a section, key = value or comment"},
};

TEST(AppConfigTest, BadValuesNameFileKeyAndReason) {
  for (const auto& c : kBad) {
    auto r = parse_config(c.text, "bad.conf");
    ASSERT_FALSE(r) << c.text;
    EXPECT_NE(r.error().message.find(c.expect), std::string::npos) << c.text << "\n got: " << r.error().message;
  }
}

struct KmsApiCase {
  const char* text;
  std::optional<KmsApi> api;
};

TEST(AppConfigTest, KmsApiNamesEachApiAndNothingElse) {
  const KmsApiCase cases[] = {
      {"auto", KmsApi::Automatic}, {"atomic", KmsApi::Atomic}, {"legacy", KmsApi::Legacy},
      {"", std::nullopt},          {"automatic", std::nullopt}, {"Legacy", std::nullopt},
      {" atomic", std::nullopt},   {"atomic,legacy", std::nullopt},
  };
  for (const auto& c : cases) EXPECT_EQ(parse_kms_api(c.text), c.api) << "'" << c.text << "'";
  for (const auto& c : cases) {
    if (!c.api) continue;
    auto r = parse_config(std::string("[display]\nkms_api = ") + c.text + "\n", "api.conf");
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r.value().kms_api, *c.api) << c.text;
  }
}

TEST(AppConfigTest, EveryErrorIsReported) {
  auto r = parse_config("[speech]\nwpm = 1\nqueue = 999\n[display]\nfit = stretch\n", "multi.conf");
  ASSERT_FALSE(r);
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("wpm"), std::string::npos);
  EXPECT_NE(m.find("queue"), std::string::npos);
  EXPECT_NE(m.find("fit"), std::string::npos);
}

TEST(AppConfigTest, LaterFilesOverrideEarlier) {
  auto base = parse_config("[speech]\nwpm = 120\nqueue = 2\n", "a.conf");
  ASSERT_TRUE(base);
  auto over = parse_config("[speech]\nwpm = 200\n", "b.conf", base.value());
  ASSERT_TRUE(over);
  EXPECT_DOUBLE_EQ(over.value().wpm, 200);
  EXPECT_EQ(over.value().queue, 2);
}

// [speech] speech, voice, volume, pronunciations (docs/speech.md): parsed, and bad values named.
TEST(AppConfigTest, SpeechEngineVoiceVolumePronunciations) {
  auto r = parse_config(
      "[speech]\nspeech = none\nvoice = /usr/share/talkface/voices/x.flitevox\nvolume = 40\n"
      "pronunciations = /etc/talkface/words.txt\n",
      "s.conf");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r.value().speech.engine, SpeechEngine::None);
  EXPECT_EQ(r.value().speech.voice, "/usr/share/talkface/voices/x.flitevox");
  EXPECT_EQ(r.value().speech.volume, 40);
  EXPECT_EQ(r.value().speech.pronunciations, "/etc/talkface/words.txt");
  const AppConfig defaults;
  EXPECT_EQ(defaults.speech.engine, SpeechEngine::Flite);
  EXPECT_EQ(defaults.speech.voice, "slt");
  EXPECT_EQ(defaults.speech.volume, 100);
  const std::pair<const char*, const char*> bad_cases[] = {
      {"[speech]\nspeech = espeak\n", "must be flite or none"},
      {"[speech]\nvolume = 101\n", "volume"},
      {"[speech]\nvoice =\n", "must name a voice"}};
  for (const auto& [text, expect] : bad_cases) {
    auto bad = parse_config(text, "bad.conf");
    ASSERT_FALSE(bad) << text;
    EXPECT_NE(bad.error().message.find(expect), std::string::npos) << bad.error().message;
  }
}

}  // namespace
}  // namespace talkface::app
