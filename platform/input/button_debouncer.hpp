#pragma once
/// \file button_debouncer.hpp
/// ButtonDebouncer: raw edges of a push button in, debounced short and long presses out. A
/// pure state machine over edge timestamps (seconds), so it is tested on tables of edge
/// timings; GpioButtonSource feeds it the kernel's edge events.
///
/// Debounce is by stability: a new level counts once the line has held it for `debounce`
/// seconds with no further edge, so contact bounce and glitches shorter than that are
/// ignored. A press lasts from the edge that began the stable pressed level to the edge that
/// began the stable released level; it is long when it lasts `long_press` or more. The press
/// is reported when the release is confirmed (the event means "pressed and released").

#include <cstdint>
#include <optional>

#include "input/input_event.hpp"

namespace talkface::platform::input {

struct ButtonConfig {
  double debounce = 0.020;    ///< seconds a level must hold to count
  double long_press = 0.800;  ///< seconds held from which a press is long
};

/// A press that ended: how long it was held, and when it was released (seconds).
struct ButtonPress {
  Press press = Press::Short;
  double released = 0;
  double held = 0;
};

class ButtonDebouncer {
 public:
  /// `pressed_at_start`: the line's level when watching began. A button held then gives no
  /// press when let go, since when it went down is unknown.
  explicit ButtonDebouncer(ButtonConfig config = {}, bool pressed_at_start = false);

  /// An edge at `t`: the line now reads `pressed` (active-low already applied). Edges come in
  /// time order. Returns the press that a release confirmed by this edge's time, if any.
  std::optional<ButtonPress> edge(double t, bool pressed);
  /// No edge until `now`: confirms a level that has been stable long enough.
  std::optional<ButtonPress> advance(double now);

  /// The debounced level.
  bool pressed() const { return stable_; }
  /// When advance() may confirm something; +infinity when no change is pending.
  double next_wakeup() const;

 private:
  std::optional<ButtonPress> confirm(double t);
  ButtonConfig config_;
  bool stable_;
  bool raw_;
  double raw_since_ = 0;
  double press_start_ = 0;
  bool press_known_;  // false while a press that began before watching is held
};

}  // namespace talkface::platform::input
