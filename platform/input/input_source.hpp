#pragma once
/// \file input_source.hpp
/// InputSource: what InputHub asks of every producer of InputEvents (HID keyboards, the GPIO
/// button, standard input, a script). Sources never block: poll() reads what is ready and
/// produces the events due up to `now`; fd() and next_wakeup() tell the app's poll(2) loop
/// how long it may sleep.
///
/// Threading: a source is used from the app's thread only.

#include <functional>
#include <limits>
#include <string>

#include "input/event_queue.hpp"

namespace talkface::platform::input {

/// Receives one log line (no newline), already prefixed with its component ("hid: ...").
using LogFn = std::function<void(const std::string&)>;

/// Writes the line and a newline to stderr.
void log_to_stderr(const std::string& line);

class InputSource {
 public:
  virtual ~InputSource() = default;
  /// Reads whatever is ready without blocking and pushes the events due at or before `now`
  /// (seconds on the app's clock) into `out`.
  virtual void poll(double now, EventQueue& out) = 0;
  /// A file descriptor that becomes readable (POLLIN) when poll() has something to read, or -1.
  virtual int fd() const { return -1; }
  /// The latest time the app should call poll() again even if fd() stays quiet (repeats,
  /// debounce, hot-plug scans); +infinity when only fd() matters.
  virtual double next_wakeup(double now) const {
    (void)now;
    return std::numeric_limits<double>::infinity();
  }
};

}  // namespace talkface::platform::input
