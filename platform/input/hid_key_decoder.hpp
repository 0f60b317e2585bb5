#pragma once
/// \file hid_key_decoder.hpp
/// HidKeyDecoder: input reports of one keyboard in, key-down and key-up transitions of HID
/// usages (page 0x07) out. Pure: the bytes come from wherever (hidraw, a test table).
///
/// The decoder keeps the set of keys held. Each report replaces the state of the keys that
/// its format covers (so split reports, e.g. modifiers and 6KRO in report 1 and an NKRO
/// bitmap in report 2, combine); the difference to the previous state is the transitions.
/// A boot-protocol report in phantom state (slots reading ErrorRollOver, usage 0x01) is
/// ignored, so too many keys at once change nothing rather than releasing everything.

#include <bitset>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "input/hid_report_descriptor.hpp"

namespace talkface::platform::input {

/// A key went down or up: a page-0x07 usage (0x04 = A, 0xE1 = Left Shift, ...).
struct KeyTransition {
  std::uint8_t usage = 0;
  bool down = false;
  bool operator==(const KeyTransition&) const = default;
};

/// Upper bound on the transitions one report can give (every usage changing).
inline constexpr std::size_t kMaxTransitionsPerReport = 256;

class HidKeyDecoder {
 public:
  /// `formats` from find_keyboards(); `uses_report_ids` from the same descriptor (then every
  /// report starts with its ID byte).
  HidKeyDecoder(std::vector<KeyboardReportFormat> formats, bool uses_report_ids);

  /// Decodes one report as hidraw delivers it. Writes at most `max` transitions to `out`,
  /// key-ups first, then key-downs with modifiers (0xE0..0xE7) before other keys, so that
  /// Shift pressed in the same report as a letter applies to it. Returns how many. A report
  /// of another ID (the consumer-control half of a keyboard) gives none; a report shorter than
  /// its format is counted in malformed() and gives none.
  std::size_t decode(std::span<const std::uint8_t> report, KeyTransition* out, std::size_t max);

  /// Key-ups for every key held (the keyboard went away). Clears the state.
  std::size_t release_all(KeyTransition* out, std::size_t max);

  const std::bitset<256>& pressed() const { return pressed_; }
  std::size_t malformed() const { return malformed_; }

 private:
  struct Format {
    KeyboardReportFormat format;
    std::bitset<256> covered;  // usages this report reports on
  };
  std::size_t diff(const std::bitset<256>& next, KeyTransition* out, std::size_t max);

  std::vector<Format> formats_;
  bool uses_report_ids_;
  std::bitset<256> pressed_;
  std::size_t malformed_ = 0;
};

/// Bits [bit_offset, bit_offset + bit_size) of `payload`, least significant bit first (the
/// HID bit order); bits past the end read as 0. bit_size <= 32.
std::uint32_t extract_bits(std::span<const std::uint8_t> payload, std::uint32_t bit_offset,
                           std::uint32_t bit_size);

}  // namespace talkface::platform::input
