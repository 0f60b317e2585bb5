#include "input/script_source.hpp"

#include <charconv>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "input/stdin_source.hpp"

namespace talkface::platform::input {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::string_view next_word(std::string_view& s) {
  s = trim(s);
  std::size_t n = 0;
  while (n < s.size() && s[n] != ' ' && s[n] != '\t') ++n;
  std::string_view w = s.substr(0, n);
  s.remove_prefix(n);
  return w;
}

bool parse_seconds(std::string_view w, double* out) {
  const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), *out);
  return ec == std::errc() && p == w.data() + w.size() && *out >= 0 && *out < 1e7;
}

struct KeyName {
  const char* name;
  Key key;
};
constexpr KeyName kKeys[] = {
    {"enter", Key::Enter},   {"backspace", Key::Backspace},
    {"escape", Key::Escape}, {"delete", Key::Delete},
    {"left", Key::Left},     {"right", Key::Right},
    {"home", Key::Home},     {"end", Key::End},
    {"tab", Key::Tab},
};

}  // namespace

core::Result<InputScript> parse_input_script(std::string_view text, std::string_view name) {
  InputScript script;
  std::vector<InputEvent>& events = script.events;
  double pace = 0.1, last = 0;
  int line_no = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    auto fail = [&](const std::string& why) {
      return core::Error{std::string(name) + " line " + std::to_string(line_no) + ": " + why};
    };
    std::string_view rest = line;
    const std::string_view first = next_word(rest);
    if (first == "pace") {
      if (!parse_seconds(trim(rest), &pace))
        return fail("pace needs seconds, got '" + std::string(trim(rest)) + "'");
      continue;
    }
    double t = 0;
    if (!parse_seconds(first, &t))
      return fail("expected a time in seconds, got '" + std::string(first) + "'");
    if (t < last) return fail("time " + std::string(first) + " goes backwards");
    const std::string_view action = next_word(rest);
    const std::string_view arg = trim(rest);
    if (action == "type" || action == "burst") {
      const bool burst = action == "burst";
      if (arg.empty()) return fail(std::string(action) + " needs text");
      if (script.end) return fail("events after 'end'");  // as for every other action
      EventQueue q(arg.size() + 1);                       // at most one event per byte
      Utf8KeyDecoder decoder;
      decoder.feed(arg.data(), arg.size(), 0, q);
      InputEvent e;
      for (std::size_t k = 0; q.pop(&e); ++k) {
        if (events.size() >= kMaxScriptEvents)
          return fail("more than " + std::to_string(kMaxScriptEvents) + " events");
        e.time = burst ? t : t + static_cast<double>(k) * pace;
        last = e.time;
        events.push_back(e);
        script.burst.push_back(burst);
      }
      continue;
    }
    InputEvent e;
    e.time = t;
    if (action == "key") {
      bool found = false;
      for (const KeyName& k : kKeys)
        if (arg == k.name) {
          e.kind = InputEvent::Kind::Key;
          e.key = k.key;
          found = true;
        }
      if (!found) return fail("unknown key '" + std::string(arg) + "'");
    } else if (action == "button") {
      e.kind = InputEvent::Kind::Button;
      if (arg == "short")
        e.press = Press::Short;
      else if (arg == "long")
        e.press = Press::Long;
      else
        return fail("button needs short or long, got '" + std::string(arg) + "'");
    } else if (action == "unplug" || action == "plug") {
      e.kind = action == "unplug" ? InputEvent::Kind::DeviceRemoved : InputEvent::Kind::DeviceAdded;
      std::strncpy(e.device, "script keyboard", sizeof e.device - 1);
    } else if (action == "end") {
      script.end = t;
      last = t;
      continue;
    } else {
      return fail("unknown action '" + std::string(action) +
                  "' (type, burst, key, button, unplug, plug, end)");
    }
    if (script.end) return fail("events after 'end'");
    if (events.size() >= kMaxScriptEvents)
      return fail("more than " + std::to_string(kMaxScriptEvents) + " events");
    last = t;
    events.push_back(e);
    script.burst.push_back(false);
  }
  return script;
}

ScriptSource::ScriptSource(std::vector<InputEvent> events, double start)
    : events_(std::move(events)), start_(start) {
  for (InputEvent& e : events_) e.time += start_;
}

ScriptSource::ScriptSource(InputScript script, double start)
    : ScriptSource(std::move(script.events), start) {
  burst_ = std::move(script.burst);
  burst_.resize(events_.size(), false);
}

void ScriptSource::poll(double now, EventQueue& out) {
  // A script waits for room rather than losing events: a full queue delays it. A burst does
  // not wait, like a device whose read returned more reports than the queue holds: the queue
  // drops and counts what does not fit.
  while (next_ < events_.size() && events_[next_].time <= now) {
    const bool burst = next_ < burst_.size() && burst_[next_];
    if (!burst && out.size() >= out.capacity()) break;
    out.push(events_[next_++]);
  }
}

double ScriptSource::next_wakeup(double) const {
  return finished() ? std::numeric_limits<double>::infinity() : events_[next_].time;
}

double ScriptSource::end_time() const { return events_.empty() ? start_ : events_.back().time; }

}  // namespace talkface::platform::input
