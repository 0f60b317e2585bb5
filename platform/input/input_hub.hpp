#pragma once
/// \file input_hub.hpp
/// InputHub: the app's one door to input. It owns the sources the configuration asks for (HID
/// keyboards, the GPIO button, standard input) plus any the app adds (a ScriptSource for
/// headless runs), gathers their events into one bounded queue and hands them out in time
/// order. The app sees InputEvent only.
///
/// Use, once per loop turn (a page flip, or poll(2) waking):
///
///     auto hub = InputHub::create(config);            // fails only on a bad layout
///     ...
///     std::vector<pollfd> fds = ...hub.fds()...;      // POLLIN on each
///     ::poll(fds, n, hub.timeout_ms(now));
///     InputEvent ev[32];
///     for (size_t n = hub.poll(now, ev, 32), i = 0; i < n; ++i) handle(ev[i]);
///
/// A source that cannot start (no keyboard support, a missing chip or line) is one warning in
/// the log and left out; the app runs on without it. The queue's capacity is fixed; events
/// that find it full are dropped, counted (dropped()) and said once in the log.
///
/// Threading: one thread. Time: `now` is the app's monotonic clock in seconds (simulated in
/// tests); events carry times on that clock.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "input/gpio_button_source.hpp"
#include "input/hid_keyboard_source.hpp"
#include "input/input_source.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::input {

struct InputConfig {
  bool hid = true;           ///< HID keyboards through hidraw
  bool gpio = false;         ///< the GPIO button (needs gpio.line)
  bool stdin_lines = false;  ///< lines of standard input as typed text
  HidConfig hid_config;
  GpioConfig gpio_config;
  std::size_t queue_capacity = 64;  ///< events; fixed at creation
};

class InputHub {
 public:
  /// Starts the configured sources. Fails only for configuration errors a person must fix (a
  /// layout XKB does not know); missing devices are warnings.
  static core::Result<InputHub> create(const InputConfig& config, LogFn log = log_to_stderr);

  InputHub(InputHub&&) noexcept;
  InputHub& operator=(InputHub&&) noexcept;
  ~InputHub();

  /// Adds a source the app made (a ScriptSource, a test's source). The hub owns it.
  void add_source(std::unique_ptr<InputSource> source);

  /// Polls every source without blocking, then moves up to `max` events, oldest first, into
  /// `out`; returns how many. Events beyond `max` stay queued for the next call.
  std::size_t poll(double now, InputEvent* out, std::size_t max);

  /// The file descriptors to wait on with poll(2) for POLLIN; written to `out` (at most
  /// `max`), returns how many.
  std::size_t fds(int* out, std::size_t max) const;
  /// The latest time to call poll() again even if no fd wakes (repeat, debounce, hot-plug,
  /// script); +infinity when there is none.
  double next_wakeup(double now) const;
  /// next_wakeup() as a poll(2) timeout from `now`: 0 when due, -1 when never, else rounded up.
  int timeout_ms(double now) const;

  /// Events dropped because the queue was full.
  std::uint64_t dropped() const;
  /// Number of sources running (for the start-up log and tests).
  std::size_t source_count() const;

 private:
  struct State;
  explicit InputHub(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

}  // namespace talkface::platform::input
