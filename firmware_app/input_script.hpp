#pragma once
/// \file input_script.hpp
/// Timed input scripts for `talkface run --display headless --script FILE`: the whole kiosk runs
/// and is tested without devices. One event a line, time in seconds first:
///
///     # comment
///     0.5  type hello          characters typed at `rate` per second (default 10)
///     1.2  key enter           enter, backspace, escape, delete, tab
///     3.0  button short        the GPIO button: short or long
///     4.0  unplug              a keyboard goes away (typed text must survive)
///     4.5  plug                a keyboard comes back
///     9.0  end                 the run stops here (else: when the kiosk is idle after the last event)
///     rate 20                  typing speed for the `type` lines that follow
///
/// Times never go backwards. Errors name the file, the line and the reason.

#include <optional>
#include <string_view>
#include <vector>

#include "input/input_event.hpp"
#include "talkface/core/result.hpp"

namespace talkface::app {

struct InputScript {
  std::vector<platform::InputEvent> events;  ///< in time order; InputEvent::time is set
  std::optional<double> end;                 ///< `end` line, if any
};

/// Parses a script. Bounded: at most 100,000 events, so a runaway script cannot exhaust memory.
core::Result<InputScript> parse_input_script(std::string_view text, std::string_view name);

}  // namespace talkface::app
