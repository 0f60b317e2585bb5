#include "input/button_debouncer.hpp"

#include <limits>

namespace talkface::platform::input {
namespace {
// Edge times come from a clock in seconds; tables in milliseconds land a hair off exact
// boundaries (0.026 - 0.006 < 0.020 in binary), which must not decide a press.
constexpr double kEpsilon = 1e-9;
}  // namespace

ButtonDebouncer::ButtonDebouncer(ButtonConfig config, bool pressed_at_start)
    : config_(config),
      stable_(pressed_at_start),
      raw_(pressed_at_start),
      press_known_(!pressed_at_start) {}

std::optional<ButtonPress> ButtonDebouncer::confirm(double t) {
  if (raw_ == stable_ || t - raw_since_ < config_.debounce - kEpsilon) return std::nullopt;
  stable_ = raw_;
  if (stable_) {
    press_start_ = raw_since_;
    press_known_ = true;
    return std::nullopt;
  }
  if (!press_known_) {
    press_known_ = true;
    return std::nullopt;
  }
  ButtonPress p;
  p.released = raw_since_;
  p.held = raw_since_ - press_start_;
  p.press = p.held >= config_.long_press - kEpsilon ? Press::Long : Press::Short;
  return p;
}

std::optional<ButtonPress> ButtonDebouncer::edge(double t, bool pressed) {
  std::optional<ButtonPress> p = confirm(t);
  if (pressed != raw_) {
    raw_ = pressed;
    raw_since_ = t;
  }
  return p;
}

std::optional<ButtonPress> ButtonDebouncer::advance(double now) { return confirm(now); }

double ButtonDebouncer::next_wakeup() const {
  return raw_ == stable_ ? std::numeric_limits<double>::infinity() : raw_since_ + config_.debounce;
}

}  // namespace talkface::platform::input
