#include "input_script.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <string>

#include "talkface/core/utf8.hpp"

namespace talkface::app {
namespace {

constexpr std::size_t kMaxEvents = 100000;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string_view next_word(std::string_view& s) {
  s = trim(s);
  std::size_t i = 0;
  while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
  std::string_view w = s.substr(0, i);
  s.remove_prefix(i);
  s = trim(s);
  return w;
}

std::optional<double> number(std::string_view w) {
  double v = 0;
  const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
  if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

platform::InputEvent device_event(platform::InputEvent::Kind kind, double t) {
  platform::InputEvent e;
  e.kind = kind;
  e.time = t;
  std::strncpy(e.device, "script keyboard", sizeof e.device - 1);
  return e;
}

}  // namespace

core::Result<InputScript> parse_input_script(std::string_view text, std::string_view name) {
  InputScript out;
  double rate = 10, last = 0;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = trim(text.substr(0, nl));
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    auto fail = [&](const std::string& why) {
      return core::Error{std::string(name) + ":" + std::to_string(line_no) + ": " + why};
    };
    if (line.empty() || line.front() == '#') continue;
    std::string_view first = next_word(line);
    if (first == "rate") {
      const auto r = number(line);
      if (!r || *r <= 0 || *r > 1000) return fail("rate must be characters per second, above 0 and at most 1000");
      rate = *r;
      continue;
    }
    const auto t = number(first);
    if (!t || *t < 0) return fail("expected a time in seconds or 'rate', got '" + std::string(first) + "'");
    if (*t < last) return fail("time " + std::string(first) + " is before the line above");
    last = *t;
    const std::string_view what = next_word(line);
    platform::InputEvent e;
    e.time = *t;
    if (what == "type") {
      if (line.empty()) return fail("'type' needs text");
      double at = *t;
      for (char32_t c : core::decode_utf8_lossy(line)) {
        e.kind = platform::InputEvent::Kind::Text;
        e.text = c;
        e.time = at;
        if (out.events.size() >= kMaxEvents) return fail("more than 100000 events");
        out.events.push_back(e);
        at += 1.0 / rate;
      }
      last = at - 1.0 / rate;
      continue;
    }
    if (what == "key") {
      using platform::Key;
      e.kind = platform::InputEvent::Kind::Key;
      if (line == "enter") e.key = Key::Enter;
      else if (line == "backspace") e.key = Key::Backspace;
      else if (line == "escape") e.key = Key::Escape;
      else if (line == "delete") e.key = Key::Delete;
      else if (line == "tab") e.key = Key::Tab;
      else return fail("unknown key '" + std::string(line) + "' (enter, backspace, escape, delete, tab)");
    } else if (what == "button") {
      e.kind = platform::InputEvent::Kind::Button;
      if (line == "short") e.press = platform::Press::Short;
      else if (line == "long") e.press = platform::Press::Long;
      else return fail("button press must be short or long");
    } else if (what == "unplug") {
      e = device_event(platform::InputEvent::Kind::DeviceRemoved, *t);
    } else if (what == "plug") {
      e = device_event(platform::InputEvent::Kind::DeviceAdded, *t);
    } else if (what == "end") {
      out.end = *t;
      continue;
    } else {
      return fail("unknown event '" + std::string(what) + "' (type, key, button, unplug, plug, end)");
    }
    if (out.events.size() >= kMaxEvents) return fail("more than 100000 events");
    out.events.push_back(e);
  }
  if (out.end && !out.events.empty() && *out.end < out.events.back().time)
    return core::Error{std::string(name) + ": 'end' comes before the last event"};
  return out;
}

}  // namespace talkface::app
