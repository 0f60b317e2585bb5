#include "input/hid_key_decoder.hpp"

namespace talkface::platform::input {
namespace {
constexpr std::uint32_t kErrorRollOver = 0x01;  // usages 0x01..0x03: error codes, not keys
constexpr std::uint32_t kFirstKeyUsage = 0x04;
constexpr std::uint8_t kFirstModifier = 0xE0;
constexpr std::uint8_t kLastModifier = 0xE7;
}  // namespace

std::uint32_t extract_bits(std::span<const std::uint8_t> payload, std::uint32_t bit_offset,
                           std::uint32_t bit_size) {
  std::uint32_t v = 0;
  for (std::uint32_t b = 0; b < bit_size; ++b) {
    const std::uint32_t bit = bit_offset + b;
    const std::size_t byte = bit / 8;
    if (byte >= payload.size()) break;
    v |= static_cast<std::uint32_t>((payload[byte] >> (bit % 8)) & 1u) << b;
  }
  return v;
}

HidKeyDecoder::HidKeyDecoder(std::vector<KeyboardReportFormat> formats, bool uses_report_ids)
    : uses_report_ids_(uses_report_ids) {
  for (auto& f : formats) {
    Format entry{std::move(f), {}};
    for (const auto& bit : entry.format.bits) entry.covered.set(bit.usage);
    for (const auto& a : entry.format.arrays)
      for (std::uint32_t u : a.usages)
        if ((u >> 16) == kUsagePageKeyboard && (u & 0xFFFF) >= kFirstKeyUsage &&
            (u & 0xFFFF) <= 0xFF)
          entry.covered.set(u & 0xFF);
    formats_.push_back(std::move(entry));
  }
}

std::size_t HidKeyDecoder::decode(std::span<const std::uint8_t> report, KeyTransition* out,
                                  std::size_t max) {
  if (report.empty()) return 0;
  std::uint8_t id = 0;
  if (uses_report_ids_) {
    id = report[0];
    report = report.subspan(1);
  }
  const Format* fmt = nullptr;
  for (const Format& f : formats_)
    if (f.format.report_id == id) fmt = &f;
  if (fmt == nullptr) return 0;
  if (report.size() < fmt->format.payload_bytes) {
    ++malformed_;
    return 0;
  }
  std::bitset<256> next = pressed_ & ~fmt->covered;
  for (const auto& bit : fmt->format.bits)
    if (extract_bits(report, bit.bit_offset, 1)) next.set(bit.usage);
  for (const auto& a : fmt->format.arrays) {
    for (std::uint32_t slot = 0; slot < a.count; ++slot) {
      const std::uint32_t raw = extract_bits(report, a.bit_offset + slot * a.bit_size, a.bit_size);
      const std::int64_t index = std::int64_t{raw} - a.logical_min;
      if (index < 0 || index >= static_cast<std::int64_t>(a.usages.size())) continue;  // no key
      const std::uint32_t usage = a.usages[static_cast<std::size_t>(index)];
      if ((usage >> 16) != kUsagePageKeyboard) continue;
      const std::uint32_t id16 = usage & 0xFFFF;
      if (id16 == kErrorRollOver) return 0;  // phantom state: the report says nothing
      if (id16 >= kFirstKeyUsage && id16 <= 0xFF) next.set(id16);
    }
  }
  return diff(next, out, max);
}

std::size_t HidKeyDecoder::release_all(KeyTransition* out, std::size_t max) {
  return diff(std::bitset<256>{}, out, max);
}

std::size_t HidKeyDecoder::diff(const std::bitset<256>& next, KeyTransition* out, std::size_t max) {
  const std::bitset<256> changed = next ^ pressed_;
  std::size_t n = 0;
  auto emit = [&](unsigned u, bool down) {
    if (n < max) out[n++] = {static_cast<std::uint8_t>(u), down};
  };
  for (unsigned u = 0; u < 256; ++u)
    if (changed[u] && !next[u]) emit(u, false);
  for (unsigned u = kFirstModifier; u <= kLastModifier; ++u)
    if (changed[u] && next[u]) emit(u, true);
  for (unsigned u = 0; u < 256; ++u)
    if (changed[u] && next[u] && (u < kFirstModifier || u > kLastModifier)) emit(u, true);
  pressed_ = next;
  return n;
}

}  // namespace talkface::platform::input
