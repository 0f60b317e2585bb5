#pragma once
/// \file hid_report_descriptor.hpp
/// HID report descriptors (HID 1.11, section 6.2.2): the item parser and what the keyboard
/// decoder needs from it. Pure: bytes in, a description out; no device, no hidapi.
///
/// parse_report_descriptor() walks short and long items, keeps the global state (with Push and
/// Pop), the local usages, the collection stack and the running bit offset of every input
/// report (one per report ID), and lists every Input main item as an HidField.
/// find_keyboards() then picks the application collections of usage page 0x01 (Generic
/// Desktop), usage 0x06 (Keyboard) and turns their usage-page-0x07 fields into a
/// KeyboardReportFormat per report ID: the modifier byte and NKRO bitmaps are variable
/// fields (one bit per usage), the boot-protocol 6KRO key list is an array field (one usage
/// index per slot).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "talkface/core/result.hpp"

namespace talkface::platform::input {

/// HID usage pages the keyboard code looks at.
inline constexpr std::uint16_t kUsagePageGenericDesktop = 0x01;
inline constexpr std::uint16_t kUsagePageKeyboard = 0x07;  ///< "Keyboard/Keypad"
inline constexpr std::uint16_t kUsagePageConsumer = 0x0C;
inline constexpr std::uint16_t kUsageKeyboard = 0x06;  ///< on page 0x01

/// One Input main item: `count` slots of `bit_size` bits from `bit_offset` in its report (bit
/// offsets count from the first byte after the report ID, if any).
struct HidField {
  std::uint8_t report_id = 0;  ///< 0 when the descriptor uses no report IDs
  std::uint32_t bit_offset = 0;
  std::uint32_t bit_size = 0;
  std::uint32_t count = 0;
  bool constant = false;         ///< Input flag bit 0: padding or fixed data
  bool variable = false;         ///< Input flag bit 1: one value per usage (else an array)
  std::uint16_t usage_page = 0;  ///< the page in force when the item was read
  /// Usages of the item, each as (page << 16) | id. For a variable field slot i has usages[i]
  /// (the last usage repeats when there are fewer); for an array field a slot's value v means
  /// usages[v - logical_min]. Usage Minimum/Maximum ranges are expanded here.
  std::vector<std::uint32_t> usages;
  std::int32_t logical_min = 0;
  std::int32_t logical_max = 0;
  /// Index into HidReportDescriptor::collections of the innermost application collection
  /// holding the item, or -1 outside every collection.
  int application = -1;
};

/// A top-level (application) collection.
struct HidApplication {
  std::uint16_t usage_page = 0;
  std::uint16_t usage = 0;
};

struct HidReportDescriptor {
  std::vector<HidApplication> collections;  ///< application collections, in descriptor order
  std::vector<HidField> inputs;             ///< every Input main item, in descriptor order
  bool uses_report_ids = false;
  /// Size in bits of each input report's payload, by report ID (index 0 when no IDs are used).
  std::vector<std::uint32_t> input_report_bits = std::vector<std::uint32_t>(256, 0);
};

/// Parses a report descriptor. Fails on a truncated item, an End Collection or Pop without
/// its opener, a Report ID of 0 and absurd sizes (Report Size > 32, more than 65535 slots);
/// the message names the byte offset and the item.
core::Result<HidReportDescriptor> parse_report_descriptor(std::span<const std::uint8_t> bytes);

/// Where the keys are in one input report of a keyboard collection.
struct KeyboardReportFormat {
  std::uint8_t report_id = 0;       ///< 0: the device uses no report IDs
  std::uint32_t payload_bytes = 0;  ///< report length without the report ID byte
  /// One bit per key usage (modifier byte, NKRO bitmaps): the bit at bit_offset + i is usage
  /// first_usage... listed here one by one, since gaps are allowed.
  struct Bit {
    std::uint32_t bit_offset;
    std::uint8_t usage;  ///< page-0x07 usage 0x00..0xFF
  };
  std::vector<Bit> bits;
  /// Key arrays (boot 6KRO): `count` slots of `bit_size` bits, each an index into `usages`.
  struct Array {
    std::uint32_t bit_offset;
    std::uint32_t bit_size;
    std::uint32_t count;
    std::int32_t logical_min;
    std::vector<std::uint32_t> usages;  ///< full (page << 16 | id) usages, by value - logical_min
  };
  std::vector<Array> arrays;
};

/// The keyboard reports of a descriptor: one format per input report ID that carries
/// usage-page-0x07 data inside a Generic Desktop / Keyboard application collection. Empty when
/// the device is no keyboard (a mouse, the consumer-control half of a keyboard, a gamepad).
std::vector<KeyboardReportFormat> find_keyboards(const HidReportDescriptor& descriptor);

/// "usage page 0x01 usage 0x06, usage page 0x0c usage 0x01" for logs.
std::string describe_collections(const HidReportDescriptor& descriptor);

}  // namespace talkface::platform::input
