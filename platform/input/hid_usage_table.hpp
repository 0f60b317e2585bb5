#pragma once
/// \file hid_usage_table.hpp
/// HID keyboard usages (page 0x07) to Linux evdev key codes, the table the kernel's hid-input
/// uses, so that a layout written for evdev (every XKB layout) reads HID keys unchanged. XKB
/// key codes are evdev codes + 8.

#include <cstdint>

namespace talkface::platform::input {

/// The evdev key code (KEY_A = 30, ...) of a page-0x07 usage, or 0 for usages without one
/// (0x00..0x03 are "no key" and error codes).
std::uint16_t hid_usage_to_evdev(std::uint8_t usage);

/// Page-0x07 usages the rest of the input code names.
namespace usage {
inline constexpr std::uint8_t kA = 0x04;
inline constexpr std::uint8_t kEnter = 0x28;
inline constexpr std::uint8_t kEscape = 0x29;
inline constexpr std::uint8_t kBackspace = 0x2A;
inline constexpr std::uint8_t kSpace = 0x2C;
inline constexpr std::uint8_t kCapsLock = 0x39;
inline constexpr std::uint8_t kLeftCtrl = 0xE0;
inline constexpr std::uint8_t kLeftShift = 0xE1;
inline constexpr std::uint8_t kLeftAlt = 0xE2;
inline constexpr std::uint8_t kRightShift = 0xE5;
inline constexpr std::uint8_t kRightAlt = 0xE6;  ///< AltGr on most non-US layouts
}  // namespace usage

}  // namespace talkface::platform::input
