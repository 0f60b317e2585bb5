#pragma once
/// \file app_config.hpp
/// The kiosk's settings: /etc/talkface/talkface.conf (or --config FILE), an INI file whose every
/// key docs/config.md documents, then command-line flags over it. Parsing is strict: an unknown
/// section or key, or a value out of range, is an error that names the file, the line's key and
/// the reason, so a typo never silently falls back to a default on an unattended kiosk.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "display/kms_display.hpp"
#include "gl/fit_mode.hpp"
#include "gl/pass_mode.hpp"
#include "speech_options.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/text/coarticulation.hpp"

namespace talkface::app {

enum class DisplayBackend { Kms, Headless };
enum class ButtonAction { SayOrRepeat, Say, Repeat, Clear, None };
/// What Enter does with the visitor's text: say it, send it to the agent (a `typed` event on
/// the control socket), or both.
enum class OnEnter { Say, Send, Both };
/// The renderer's FitMode, one type from the config file to the GL and CPU paths.
using FitMode = platform::gl::FitMode;
/// One pass per frame where measured indistinguishable, or always one pass per key.
using PassMode = platform::gl::PassMode;
/// The display's modesetting API, set by [display] kms_api or --kms-api.
using KmsApi = platform::display::KmsApi;

struct AppConfig {
  // [display]
  DisplayBackend display = DisplayBackend::Kms;
  bool headless_fallback = false;  ///< no KMS display: run headless instead of failing
  std::string drm_device;          ///< empty: the first card with a connected connector
  std::string mode;                ///< "WxH[@Hz]"; empty: the connector's preferred mode
  FitMode fit = FitMode::Fit;
  PassMode passes = PassMode::Auto;    ///< auto: one pass where within the bound (rendering.md)
  KmsApi kms_api = KmsApi::Automatic;  ///< auto: atomic where the driver accepts it, else legacy
  // [input]
  bool input_hid = true;
  bool input_gpio = true;
  bool input_stdin = false;
  std::string layout = "us";  ///< XKB layout name
  std::string layout_variant;
  int repeat_delay_ms = 500;
  int repeat_rate_hz = 30;
  // [gpio]
  std::string gpio_chip = "gpiochip0";  ///< name, path or label
  std::string gpio_line = "17";         ///< offset or line name
  bool gpio_active_low = true;
  int debounce_ms = 20;
  int long_press_ms = 800;
  ButtonAction short_press = ButtonAction::SayOrRepeat;
  ButtonAction long_press = ButtonAction::Clear;
  // [face]
  std::string face_dir;  ///< empty: the default face
  // [speech]
  std::string audio_device = "default";  ///< the ALSA PCM the voice plays on (docs/speech.md)
  SpeechOptions speech;  ///< speech =, voice =, volume =, pronunciations = (docs/speech.md)
  double wpm = 165;
  int max_chars = 1000;
  int queue = 4;  ///< utterances waiting while one is spoken
  core::Coarticulation coarticulation = core::Coarticulation::On;  ///< dominance model or pairwise
  // [control] (docs/control.md)
  std::string control_socket;  ///< empty: no control socket
  OnEnter on_enter = OnEnter::Say;
  double append_quiet_s = 1.5;    ///< streamed text with no sentence end is said after this quiet
  double answer_timeout_s = 10;   ///< waiting for an agent's answer: "no answer" after this
  int max_say_bytes = 16 * 1024;  ///< the longest say (or appended utterance)
  // [caption]
  std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  int font_px = 36;
  // [idle]
  bool blink = true;
  double blink_min_s = 2.0;
  double blink_max_s = 6.0;
  double motion = 0.3;  ///< head motion and breathing, 0..1 (docs/motion.md)
};

/// Parses config text over `base` (defaults, or an earlier file). `name` labels errors.
/// Every error found is reported, one per line of the message.
core::Result<AppConfig> parse_config(std::string_view text, std::string_view name,
                                     AppConfig base = {});

/// Parses a comma-separated input list ("hid,gpio,stdin") into the config.
core::Status parse_input_list(std::string_view list, AppConfig& config);

/// Parses a kms_api value: "auto", "atomic" or "legacy"; nullopt for anything else.
std::optional<KmsApi> parse_kms_api(std::string_view v);
/// The reason given for a kms_api value that is none of them.
inline constexpr const char* kKmsApiChoices = "must be auto, atomic or legacy";

/// Parses an on_enter value: "say", "send" or "both"; nullopt for anything else.
std::optional<OnEnter> parse_on_enter(std::string_view v);
inline constexpr const char* kOnEnterChoices = "must be say, send or both";

/// The default config file's path.
inline constexpr const char* kDefaultConfigPath = "/etc/talkface/talkface.conf";

}  // namespace talkface::app
