#pragma once
/// \file hid_keyboard_source.hpp
/// HidKeyboardSource: every USB/Bluetooth HID keyboard on the machine, through hidapi's
/// hidraw backend. A device is a keyboard when its report descriptor (read from sysfs, or
/// with HIDIOCGRDESC when sysfs lacks it: hidapi 0.13 has no call for it) holds a Generic
/// Desktop / Keyboard application collection; mice, gamepads and the consumer-control nodes of
/// keyboards are passed over. Several keyboards work at once, each with its own modifier
/// state.
///
/// Hot-plug: /dev is looked at every `rescan_interval` seconds (default 1 s, so a new keyboard
/// types within 2 s): which hidraw nodes exist and their inode and ctime, which tell a
/// replugged device from the one before it. A keyboard whose read fails or whose node went or
/// was replaced is dropped with one line "hid: NAME (PATH) removed" and a DeviceRemoved event;
/// a node that is no keyboard (or failed to open) is said once and passed over until it goes
/// or is replaced. hidapi's enumeration (sysfs, for product names) runs only when a node is
/// new. Reads are non-blocking; hidapi keeps the hidraw fds to itself, so fd() is -1 and
/// next_wakeup() asks to be polled every 8 ms (a USB keyboard's report interval) while a keyboard
/// is open.
///
/// Log lines begin "hid:". The first scan says which keyboards were chosen.
/// No hidapi type leaves hid_keyboard_source.cpp.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "input/input_source.hpp"
#include "input/key_repeat.hpp"
#include "input/keyboard_layout.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::input {

struct HidConfig {
  std::string layout = "us";  ///< XKB layout, see KeyboardLayout::create
  RepeatConfig repeat;
  double rescan_interval = 1.0;  ///< seconds between hot-plug scans
  std::string dev_dir = "/dev";  ///< where the hidraw* nodes are (tests point it elsewhere)
};

/// What tells one device node from another made later at the same path.
struct NodeStamp {
  std::uint64_t inode = 0;
  std::int64_t ctime_ns = 0;
  bool operator==(const NodeStamp&) const = default;
};

/// The hidraw* entries of `dir` ("/dev/hidraw0" -> its stamp); none when `dir` cannot be read.
std::map<std::string, NodeStamp> list_hidraw_nodes(const std::string& dir);

/// The report descriptor of a hidraw node ("/dev/hidraw0"): from
/// /sys/class/hidraw/hidraw0/device/report_descriptor, else by HIDIOCGRDESC on the node.
/// The error names the path and the reason ("hid: /dev/hidraw9: cannot read report
/// descriptor: No such file or directory").
core::Result<std::vector<std::uint8_t>> read_report_descriptor(const std::string& hidraw_path);

namespace detail {
struct HidState;
}

class HidKeyboardSource final : public InputSource {
 public:
  /// Initialises hidapi and compiles the layout; fails for a layout XKB does not know or when
  /// hidapi cannot start. Finding no keyboard is no error: one may be plugged in later.
  static core::Result<std::unique_ptr<HidKeyboardSource>> create(const HidConfig& config,
                                                                 LogFn log);
  /// As above with the layout already compiled (config.layout is then only its name).
  static core::Result<std::unique_ptr<HidKeyboardSource>> create(const HidConfig& config,
                                                                 KeyboardLayout layout, LogFn log);

  /// Opens one hidraw node as a keyboard now (also used by scans). Fails with a message
  /// naming the path: missing node, no permission, not a keyboard.
  core::Status open_path(const std::string& hidraw_path, double now, EventQueue& out);

  void poll(double now, EventQueue& out) override;
  double next_wakeup(double now) const override;

  /// Paths of the keyboards open now.
  std::vector<std::string> open_paths() const;

  ~HidKeyboardSource() override;

 private:
  explicit HidKeyboardSource(std::unique_ptr<detail::HidState> s);
  void rescan(double now, EventQueue& out);
  void drop(std::size_t index, double now, EventQueue& out);
  core::Status open_named(const std::string& path, NodeStamp stamp, const std::string& product,
                          double now, EventQueue& out);
  std::unique_ptr<detail::HidState> s_;
};

}  // namespace talkface::platform::input
