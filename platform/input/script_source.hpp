#pragma once
/// \file script_source.hpp
/// ScriptSource: a timed list of InputEvents released as the clock passes their times, so the
/// whole app runs headless and in tests without devices. parse_input_script() reads the text
/// form:
///
///     # seconds  action  argument           (blank lines and lines starting with # skipped)
///     pace 0.1                              seconds between the characters of `type`
///     0.5  type   hello world               one Text event per character, `pace` apart
///     0.9  burst  hello world               the same, all at that time and delivered as a
///                                           device delivers them: no waiting for room in
///                                           the queue (what does not fit is dropped)
///     1.8  key    enter                     enter backspace escape delete left right home end tab
///     2.0  button short                     short | long
///     3.0  unplug                           a keyboard goes away (the typed text must survive)
///     3.5  plug                             a keyboard comes back
///     9.0  end                              the run stops here (else when idle after the last
///     event)
///
/// Times are seconds from the start of the run and must not go backwards (a `type` line's
/// last character counts as its time).

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "input/input_source.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::input {

/// At most this many events a script, so that a runaway script cannot exhaust memory.
inline constexpr std::size_t kMaxScriptEvents = 100000;

struct InputScript {
  std::vector<InputEvent> events;  ///< in time order
  /// Parallel to events: true for a `burst` line's events, which are delivered like a device's
  /// (pushed whether or not the queue has room) instead of waiting for room.
  std::vector<bool> burst;
  std::optional<double> end;  ///< the `end` line's time, if any
};

/// Parses a script; errors name the script (`name`, a file name), the line number and what is
/// wrong ("hello.script line 3: unknown key 'entr'").
core::Result<InputScript> parse_input_script(std::string_view text,
                                             std::string_view name = "script");

class ScriptSource final : public InputSource {
 public:
  /// `events` in time order; `start` is added to every time (the app's clock at the start).
  explicit ScriptSource(std::vector<InputEvent> events, double start = 0);
  /// A parsed script, `burst` lines included.
  explicit ScriptSource(InputScript script, double start = 0);
  void poll(double now, EventQueue& out) override;
  double next_wakeup(double now) const override;
  /// True once every event was delivered.
  bool finished() const { return next_ == events_.size(); }
  /// The time of the last event (start included); start when empty.
  double end_time() const;

 private:
  std::vector<InputEvent> events_;
  std::vector<bool> burst_;  // empty, or one flag an event
  std::size_t next_ = 0;
  double start_;
};

}  // namespace talkface::platform::input
