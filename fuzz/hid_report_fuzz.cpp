// HID report descriptors and the reports that follow them: the first byte gives the
// descriptor's length, the next that many bytes are the descriptor (parse_report_descriptor,
// find_keyboards, describe_collections), and the rest is cut into reports at 0xFF 0xFE marks
// (or fixed 9-byte reports when there are none) fed to HidKeyDecoder, as hidraw would.
#include <algorithm>
#include <vector>

#include "fuzz_support.hpp"
#include "input/hid_key_decoder.hpp"
#include "input/hid_report_descriptor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::platform::input;
  if (size == 0) return 0;
  const std::size_t dlen = std::min<std::size_t>(data[0], size - 1);
  auto desc = parse_report_descriptor({data + 1, dlen});
  if (!desc) {
    TALKFACE_FUZZ_CHECK(!desc.error().message.empty());
    return 0;
  }
  (void)describe_collections(desc.value());
  auto formats = find_keyboards(desc.value());
  for (const auto& f : formats) {
    for (const auto& b : f.bits) TALKFACE_FUZZ_CHECK(b.bit_offset < f.payload_bytes * 8u);
  }
  if (formats.empty()) return 0;
  HidKeyDecoder decoder(formats, desc.value().uses_report_ids);
  KeyTransition out[kMaxTransitionsPerReport];
  const std::uint8_t* p = data + 1 + dlen;
  const std::uint8_t* end = data + size;
  static constexpr std::uint8_t kMark[2] = {0xFF, 0xFE};
  const bool marked = std::search(p, end, kMark, kMark + 2) != end;
  while (p < end) {
    const std::uint8_t* q = marked ? std::search(p, end, kMark, kMark + 2) : p + std::min<std::ptrdiff_t>(9, end - p);
    const std::size_t n = decoder.decode({p, std::size_t(q - p)}, out, kMaxTransitionsPerReport);
    TALKFACE_FUZZ_CHECK(n <= kMaxTransitionsPerReport);
    // A transition's direction agrees with the decoder's held keys afterwards.
    for (std::size_t i = 0; i < n; ++i) TALKFACE_FUZZ_CHECK(decoder.pressed().test(out[i].usage) == out[i].down);
    p = q == end ? end : q + (marked ? 2 : 0);
  }
  const std::size_t n = decoder.release_all(out, kMaxTransitionsPerReport);
  for (std::size_t i = 0; i < n; ++i) TALKFACE_FUZZ_CHECK(!out[i].down);
  TALKFACE_FUZZ_CHECK(decoder.pressed().none());
  return 0;
}
