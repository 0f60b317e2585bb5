#include "app_config.hpp"

#include <ini.h>
#include <charconv>
#include <cmath>

namespace talkface::app {
namespace {

struct ParseState {
  AppConfig config;
  std::string name;
  std::vector<std::string> errors;
};

bool parse_bool(std::string_view v, bool& out) {
  if (v == "true" || v == "yes" || v == "on" || v == "1") {
    out = true;
    return true;
  }
  if (v == "false" || v == "no" || v == "off" || v == "0") {
    out = false;
    return true;
  }
  return false;
}

bool parse_int(std::string_view v, int lo, int hi, int& out) {
  int x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x < lo || x > hi) return false;
  out = x;
  return true;
}

bool parse_double(std::string_view v, double lo, double hi, double& out) {
  // std::from_chars for double is in libstdc++ 11+; strtod would follow the locale.
  double x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !std::isfinite(x) || x < lo || x > hi)
    return false;
  out = x;
  return true;
}

bool parse_action(std::string_view v, ButtonAction& out) {
  if (v == "say-or-repeat")
    out = ButtonAction::SayOrRepeat;
  else if (v == "say")
    out = ButtonAction::Say;
  else if (v == "repeat")
    out = ButtonAction::Repeat;
  else if (v == "clear")
    out = ButtonAction::Clear;
  else if (v == "none")
    out = ButtonAction::None;
  else
    return false;
  return true;
}

// One key of one section: returns "" when accepted, else the reason.
std::string apply(AppConfig& c, std::string_view section, std::string_view key,
                  std::string_view v) {
  auto range = [](int lo, int hi) {
    return "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  };
  if (section == "display") {
    if (key == "backend") {
      if (v == "kms")
        c.display = DisplayBackend::Kms;
      else if (v == "headless")
        c.display = DisplayBackend::Headless;
      else
        return "must be kms or headless";
      return "";
    }
    if (key == "headless_fallback")
      return parse_bool(v, c.headless_fallback) ? "" : "must be true or false";
    if (key == "device") {
      c.drm_device = v;
      return "";
    }
    if (key == "mode") {
      c.mode = v;
      return "";
    }  // parsed and checked by the display backend
    if (key == "kms_api") {
      const auto api = parse_kms_api(v);
      if (!api) return kKmsApiChoices;
      c.kms_api = *api;
      return "";
    }
    if (key == "fit") {
      if (v == "fit")
        c.fit = FitMode::Fit;
      else if (v == "fill")
        c.fit = FitMode::Fill;
      else
        return "must be fit or fill";
      return "";
    }
    if (key == "passes") {
      const auto m = platform::gl::parse_pass_mode(v);
      if (m) c.passes = *m;
      return m ? "" : "must be auto or exact";
    }
  } else if (section == "input") {
    if (key == "sources") {
      const auto st = parse_input_list(v, c);
      return st.ok() ? "" : st.error().message;
    }
    if (key == "layout") {
      if (v.empty()) return "must name an XKB layout, e.g. us or de";
      c.layout = v;
      return "";
    }
    if (key == "variant") {
      c.layout_variant = v;
      return "";
    }
    if (key == "repeat_delay_ms")
      return parse_int(v, 100, 5000, c.repeat_delay_ms) ? "" : range(100, 5000);
    if (key == "repeat_rate_hz") return parse_int(v, 0, 100, c.repeat_rate_hz) ? "" : range(0, 100);
  } else if (section == "gpio") {
    if (key == "chip") {
      if (v.empty()) return "must name a chip";
      c.gpio_chip = v;
      return "";
    }
    if (key == "line") {
      if (v.empty()) return "must be a line offset or name";
      c.gpio_line = v;
      return "";
    }
    if (key == "active_low") return parse_bool(v, c.gpio_active_low) ? "" : "must be true or false";
    if (key == "debounce_ms") return parse_int(v, 0, 500, c.debounce_ms) ? "" : range(0, 500);
    if (key == "long_press_ms")
      return parse_int(v, 100, 10000, c.long_press_ms) ? "" : range(100, 10000);
    if (key == "short_press" || key == "long_press") {
      ButtonAction& a = key == "short_press" ? c.short_press : c.long_press;
      return parse_action(v, a) ? "" : "must be say-or-repeat, say, repeat, clear or none";
    }
  } else if (section == "face") {
    if (key == "dir") {
      c.face_dir = v;
      return "";
    }
  } else if (section == "speech") {
    if (key == "audio_device") {
      if (v.empty()) return "must name an ALSA PCM, e.g. default or plughw:CARD=Device";
      c.audio_device = v;
      return "";
    }
    if (key == "speech") {
      const auto e = parse_speech_engine(v);
      if (e) c.speech.engine = *e;
      return e ? "" : "must be flite or none";
    }
    if (key == "voice") {
      if (v.empty()) return "must name a voice (slt, awb, rms, kal16) or a .flitevox file";
      c.speech.voice = v;
      return "";
    }
    if (key == "volume") return parse_int(v, 0, 100, c.speech.volume) ? "" : range(0, 100);
    if (key == "pronunciations") {
      c.speech.pronunciations = v;
      return "";
    }
    if (key == "wpm")
      return parse_double(v, 60, 400, c.wpm) ? "" : "must be a number from 60 to 400";
    if (key == "max_chars") return parse_int(v, 1, 100000, c.max_chars) ? "" : range(1, 100000);
    if (key == "queue") return parse_int(v, 0, 64, c.queue) ? "" : range(0, 64);
    if (key == "coarticulation") {
      const auto m = core::parse_coarticulation(v);
      if (m) c.coarticulation = *m;
      return m ? "" : "must be on or off";
    }
  } else if (section == "control") {
    if (key == "control_socket") {
      c.control_socket = v;
      return "";
    }
    if (key == "on_enter") {
      const auto e = parse_on_enter(v);
      if (e) c.on_enter = *e;
      return e ? "" : kOnEnterChoices;
    }
    if (key == "append_quiet_s")
      return parse_double(v, 0.1, 60, c.append_quiet_s) ? "" : "must be a number from 0.1 to 60";
    if (key == "answer_timeout_s")
      return parse_double(v, 1, 600, c.answer_timeout_s) ? "" : "must be a number from 1 to 600";
    if (key == "max_say_bytes")
      return parse_int(v, 64, 1 << 20, c.max_say_bytes) ? "" : range(64, 1 << 20);
  } else if (section == "caption") {
    if (key == "font") {
      c.font = v;
      return "";
    }
    if (key == "size_px") return parse_int(v, 8, 200, c.font_px) ? "" : range(8, 200);
  } else if (section == "idle") {
    if (key == "blink") return parse_bool(v, c.blink) ? "" : "must be true or false";
    if (key == "blink_min_s")
      return parse_double(v, 0.5, 60, c.blink_min_s) ? "" : "must be a number from 0.5 to 60";
    if (key == "blink_max_s")
      return parse_double(v, 0.5, 60, c.blink_max_s) ? "" : "must be a number from 0.5 to 60";
    if (key == "motion")
      return parse_double(v, 0, 1, c.motion) ? "" : "must be a number from 0 to 1";
  } else {
    return "unknown section [" + std::string(section) + "]";
  }
  return "unknown key";
}

int on_value(void* user, const char* section, const char* key, const char* value) {
  auto* st = static_cast<ParseState*>(user);
  const std::string why = apply(st->config, section, key, value);
  if (!why.empty())
    st->errors.push_back(st->name + ": [" + section + "] " + key + " = '" + value + "': " + why);
  return 1;  // keep going: report every error at once
}

}  // namespace

std::optional<OnEnter> parse_on_enter(std::string_view v) {
  if (v == "say") return OnEnter::Say;
  if (v == "send") return OnEnter::Send;
  if (v == "both") return OnEnter::Both;
  return std::nullopt;
}

std::optional<KmsApi> parse_kms_api(std::string_view v) {
  if (v == "auto") return KmsApi::Automatic;
  if (v == "atomic") return KmsApi::Atomic;
  if (v == "legacy") return KmsApi::Legacy;
  return std::nullopt;
}

core::Status parse_input_list(std::string_view list, AppConfig& c) {
  bool hid = false, gpio = false, in = false;
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    list.remove_prefix(comma == std::string_view::npos ? list.size() : comma + 1);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == "hid")
      hid = true;
    else if (item == "gpio")
      gpio = true;
    else if (item == "stdin")
      in = true;
    else if (item.empty())
      continue;
    else
      return core::Error{"unknown input '" + std::string(item) + "' (inputs: hid, gpio, stdin)"};
  }
  c.input_hid = hid;
  c.input_gpio = gpio;
  c.input_stdin = in;
  return {};
}

core::Result<AppConfig> parse_config(std::string_view text, std::string_view name, AppConfig base) {
  ParseState st{std::move(base), std::string(name), {}};
  const std::string buf(text);  // ini_parse_string wants a NUL-terminated string
  const int line = ini_parse_string(buf.c_str(), on_value, &st);
  if (line > 0)
    st.errors.insert(st.errors.begin(), st.name + ":" + std::to_string(line) +
                                            ": not a section, key = value or comment");
  if (st.config.blink_min_s > st.config.blink_max_s)
    st.errors.push_back(st.name + ": [idle] blink_min_s is above blink_max_s");
  if (!st.errors.empty()) {
    std::string msg;
    for (const auto& e : st.errors) msg += (msg.empty() ? "" : "\n") + e;
    return core::Error{msg};
  }
  return std::move(st.config);
}

}  // namespace talkface::app
