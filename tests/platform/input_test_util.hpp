#pragma once
// Helpers for the input tests: descriptors of real keyboard shapes, report builders, and
// events to a readable string ("hello<Enter>").

#include <cstdint>
#include <string>
#include <vector>

#include "input/event_queue.hpp"

namespace talkface::platform::input::test {

using Bytes = std::vector<std::uint8_t>;

// HID 1.11, Appendix E.6 (Report Descriptor, keyboard) = Appendix B.1 (boot keyboard): modifier
// byte, reserved byte, 5 LED bits + 3 padding out, six 8-bit key slots 0..101.
inline const Bytes kBootKeyboard = {
    0x05, 0x01, 0x09, 0x06, 0xA1, 0x01,              // Generic Desktop, Keyboard, Application
    0x05, 0x07, 0x19, 0xE0, 0x29, 0xE7, 0x15, 0x00,  // Key Codes, usages E0..E7, logical 0..
    0x25, 0x01, 0x75, 0x01, 0x95, 0x08, 0x81, 0x02,  // ..1, 8 x 1 bit, Input (Data,Var,Abs)
    0x95, 0x01, 0x75, 0x08, 0x81, 0x01,              // 1 x 8 bits, Input (Constant): reserved
    0x95, 0x05, 0x75, 0x01, 0x05, 0x08, 0x19, 0x01,  // 5 x 1 bit, LEDs 1..
    0x29, 0x05, 0x91, 0x02,                          // ..5, Output (Data,Var,Abs)
    0x95, 0x01, 0x75, 0x03, 0x91, 0x01,              // 1 x 3 bits, Output (Constant)
    0x95, 0x06, 0x75, 0x08, 0x15, 0x00, 0x25, 0x65,  // 6 x 8 bits, logical 0..101
    0x05, 0x07, 0x19, 0x00, 0x29, 0x65, 0x81, 0x00,  // Key Codes 0..101, Input (Data,Array)
    0xC0,
};

// A media keyboard's shape (as Logitech and Cherry ship them): report 1 is the keyboard with a
// 16-bit Logical Maximum (0x26 0xFF 0x00) over usages 0..255, report 2 a consumer-control
// collection (16-bit usage array), report 3 system control (Generic Desktop 0x80).
inline const Bytes kMediaKeyboard = {
    0x05, 0x01, 0x09, 0x06, 0xA1, 0x01, 0x85, 0x01,  // Keyboard, Report ID 1
    0x05, 0x07, 0x19, 0xE0, 0x29, 0xE7, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x08, 0x81, 0x02,
    0x95, 0x01, 0x75, 0x08, 0x81, 0x03,
    0x95, 0x05, 0x75, 0x01, 0x05, 0x08, 0x19, 0x01, 0x29, 0x05, 0x91, 0x02,
    0x95, 0x01, 0x75, 0x03, 0x91, 0x03,
    0x95, 0x06, 0x75, 0x08, 0x15, 0x00, 0x26, 0xFF, 0x00, 0x05, 0x07, 0x19, 0x00, 0x2A, 0xFF, 0x00,
    0x81, 0x00,
    0xC0,
    0x05, 0x0C, 0x09, 0x01, 0xA1, 0x01, 0x85, 0x02,  // Consumer Control, Report ID 2
    0x15, 0x00, 0x26, 0x3C, 0x02, 0x19, 0x00, 0x2A, 0x3C, 0x02, 0x75, 0x10, 0x95, 0x01, 0x81, 0x00,
    0xC0,
    0x05, 0x01, 0x09, 0x80, 0xA1, 0x01, 0x85, 0x03,  // System Control, Report ID 3
    0x19, 0x81, 0x29, 0x83, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x03, 0x81, 0x02,
    0x95, 0x05, 0x81, 0x01,
    0xC0,
};

// An NKRO keyboard (the shape of QMK's and Zephyr's NKRO reports): Report ID 4, modifier byte,
// reserved byte, then a bitmap of usages 0x00..0x7F, one bit each (16 bytes).
inline const Bytes kNkroKeyboard = {
    0x05, 0x01, 0x09, 0x06, 0xA1, 0x01, 0x85, 0x04,
    0x05, 0x07, 0x19, 0xE0, 0x29, 0xE7, 0x15, 0x00, 0x25, 0x01, 0x95, 0x08, 0x75, 0x01, 0x81, 0x02,
    0x95, 0x01, 0x75, 0x08, 0x81, 0x01,
    0x05, 0x07, 0x19, 0x00, 0x29, 0x7F, 0x15, 0x00, 0x25, 0x01, 0x95, 0x80, 0x75, 0x01, 0x81, 0x02,
    0xC0,
};

// Boot report: modifiers, reserved, up to six usages.
inline Bytes boot(std::uint8_t modifiers, std::vector<std::uint8_t> keys = {}) {
  Bytes r{modifiers, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < keys.size() && i < 6; ++i) r[2 + i] = keys[i];
  return r;
}

// NKRO report: ID 4, modifiers, reserved, bitmap of `keys`.
inline Bytes nkro(std::uint8_t modifiers, std::vector<std::uint8_t> keys = {}) {
  Bytes r(19, 0);
  r[0] = 4;
  r[1] = modifiers;
  for (std::uint8_t k : keys) r[3 + k / 8] |= static_cast<std::uint8_t>(1u << (k % 8));
  return r;
}

// Modifier bits of the boot report's first byte.
inline constexpr std::uint8_t kCtrl = 0x01, kShift = 0x02, kAlt = 0x04, kRightShift = 0x20, kAltGr = 0x40;

inline void append_utf8(std::string& s, char32_t c) {
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (c >> 18));
    s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
}

inline std::string describe(const InputEvent& e) {
  static const char* keys[] = {"Enter", "Backspace", "Escape", "Delete", "Left", "Right", "Home", "End", "Tab"};
  std::string s;
  switch (e.kind) {
    case InputEvent::Kind::Text: append_utf8(s, e.text); break;
    case InputEvent::Kind::Key: s = std::string("<") + keys[static_cast<int>(e.key)] + ">"; break;
    case InputEvent::Kind::Button: s = e.press == Press::Short ? "<short>" : "<long>"; break;
    case InputEvent::Kind::DeviceAdded: s = std::string("<+") + e.device + ">"; break;
    case InputEvent::Kind::DeviceRemoved: s = std::string("<-") + e.device + ">"; break;
  }
  return s;
}

// Empties `q` into a string.
inline std::string drain(EventQueue& q, std::vector<double>* times = nullptr) {
  std::string s;
  InputEvent e;
  while (q.pop(&e)) {
    s += describe(e);
    if (times) times->push_back(e.time);
  }
  return s;
}

}  // namespace talkface::platform::input::test
