#pragma once
/// \file gpio_button_source.hpp
/// GpioButtonSource: a push button on a GPIO line, through libgpiod's v1 API (Debian 12 ships
/// 1.6). Both edges are requested from the kernel; their timestamps go through a
/// ButtonDebouncer, and the presses it confirms come out as InputEvent::Kind::Button.
///
/// The chip is given by name ("gpiochip0"), path ("/dev/gpiochip0"), label ("pinctrl-bcm2711")
/// or number ("0"), as gpiod_chip_open_lookup() takes them; the line by offset ("17") or by
/// name ("GPIO17"); with no chip, a line name is searched on every chip. Active-low is applied
/// in software, so the kernel reports physical levels and the debouncer sees logical ones.
///
/// Log lines begin "gpio:". No gpiod type leaves gpio_button_source.cpp.

#include <memory>
#include <string>

#include "input/button_debouncer.hpp"
#include "input/input_source.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::input {

/// Line bias, where the kernel and the chip support it (Linux >= 5.5).
enum class GpioBias { AsIs, PullUp, PullDown, Disable };

struct GpioConfig {
  std::string chip = "gpiochip0";  ///< name, path, label or number; empty: search line names
  std::string line;                ///< offset ("17") or line name ("GPIO17")
  bool active_low = true;          ///< pressed reads 0 (a button to ground with a pull-up)
  GpioBias bias = GpioBias::AsIs;
  ButtonConfig button;
};

/// "as-is" / "pull-up" / "pull-down" / "disable" to GpioBias; false for anything else.
bool parse_gpio_bias(const std::string& text, GpioBias* out);

namespace detail {
struct GpioState;
}

class GpioButtonSource final : public InputSource {
 public:
  /// Opens the chip, finds the line and requests both-edge events. Errors name the chip and
  /// line and say why: "gpio: chip 'gpiochip0' not found (No such file or directory)",
  /// "gpio: line 'BUTTON' not found on gpiochip0 [pinctrl-bcm2711]", "... busy".
  static core::Result<std::unique_ptr<GpioButtonSource>> open(const GpioConfig& config, LogFn log);

  void poll(double now, EventQueue& out) override;
  int fd() const override;
  double next_wakeup(double now) const override;
  /// "gpiochip0 [pinctrl-bcm2711] line 17 (GPIO17), active-low".
  const std::string& description() const;

  ~GpioButtonSource() override;

 private:
  explicit GpioButtonSource(std::unique_ptr<detail::GpioState> s);
  std::unique_ptr<detail::GpioState> s_;
};

}  // namespace talkface::platform::input
