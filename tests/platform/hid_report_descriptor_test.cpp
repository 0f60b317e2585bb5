// Report descriptors of three real keyboard shapes parsed into fields and keyboard formats;
// report streams decoded into key transitions; malformed descriptors rejected with the byte.

#include "input/hid_report_descriptor.hpp"

#include <gtest/gtest.h>

#include "input/hid_key_decoder.hpp"
#include "input_test_util.hpp"

namespace talkface::platform::input {
namespace {

using test::Bytes;

struct DescriptorCase {
  const char* name;
  const Bytes* bytes;
  bool report_ids;
  std::size_t collections;
  std::size_t keyboard_reports;
  std::uint8_t report_id;
  std::uint32_t payload_bytes;
  std::size_t key_bits;      // variable one-bit key usages (modifiers + bitmap)
  std::size_t arrays;
  std::uint32_t array_slots; // of the first array
  std::uint32_t array_usages;
  const char* summary;
};

const DescriptorCase kDescriptors[] = {
    {"boot", &test::kBootKeyboard, false, 1, 1, 0, 8, 8, 1, 6, 102,
     "usage page 0x01 usage 0x06"},
    {"media", &test::kMediaKeyboard, true, 3, 1, 1, 8, 8, 1, 6, 256,
     "usage page 0x01 usage 0x06, usage page 0x0c usage 0x01, usage page 0x01 usage 0x80"},
    {"nkro", &test::kNkroKeyboard, true, 1, 1, 4, 18, 8 + 128, 0, 0, 0,
     "usage page 0x01 usage 0x06"},
};

class DescriptorTest : public ::testing::TestWithParam<DescriptorCase> {};

TEST_P(DescriptorTest, FindsTheKeyboardReport) {
  const DescriptorCase& c = GetParam();
  auto parsed = parse_report_descriptor(*c.bytes);
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  const HidReportDescriptor& d = parsed.value();
  EXPECT_EQ(d.uses_report_ids, c.report_ids);
  EXPECT_EQ(d.collections.size(), c.collections);
  EXPECT_EQ(describe_collections(d), c.summary);
  const auto formats = find_keyboards(d);
  ASSERT_EQ(formats.size(), c.keyboard_reports);
  const KeyboardReportFormat& f = formats[0];
  EXPECT_EQ(f.report_id, c.report_id);
  EXPECT_EQ(f.payload_bytes, c.payload_bytes);
  EXPECT_EQ(f.bits.size(), c.key_bits);
  ASSERT_EQ(f.arrays.size(), c.arrays);
  // The modifier byte comes first in all three: bits 0..7 are usages E0..E7.
  for (std::uint32_t b = 0; b < 8; ++b) {
    EXPECT_EQ(f.bits[b].bit_offset, b);
    EXPECT_EQ(f.bits[b].usage, 0xE0 + b);
  }
  if (c.arrays > 0) {
    EXPECT_EQ(f.arrays[0].bit_offset, 16u);  // after the modifier and reserved bytes
    EXPECT_EQ(f.arrays[0].bit_size, 8u);
    EXPECT_EQ(f.arrays[0].count, c.array_slots);
    EXPECT_EQ(f.arrays[0].usages.size(), c.array_usages);
  }
}

INSTANTIATE_TEST_SUITE_P(Keyboards, DescriptorTest, ::testing::ValuesIn(kDescriptors),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(HidReportDescriptor, BootKeyboardFields) {
  auto parsed = parse_report_descriptor(test::kBootKeyboard);
  ASSERT_TRUE(parsed.ok());
  const auto& in = parsed.value().inputs;
  ASSERT_EQ(in.size(), 3u);  // modifiers, reserved, key array; outputs are not listed
  EXPECT_TRUE(in[0].variable);
  EXPECT_TRUE(in[1].constant);
  EXPECT_FALSE(in[2].variable);
  EXPECT_EQ(in[2].logical_max, 101);
  EXPECT_EQ(in[2].usages.front(), 0x00070000u);
  EXPECT_EQ(in[2].usages.back(), 0x00070065u);
  EXPECT_EQ(parsed.value().input_report_bits[0], 64u);
}

TEST(HidReportDescriptor, SixteenBitLogicalMaximumReadsUnsigned) {
  auto parsed = parse_report_descriptor(test::kMediaKeyboard);
  ASSERT_TRUE(parsed.ok());
  EXPECT_EQ(parsed.value().inputs[2].logical_max, 255);   // 0x26 0xFF 0x00
  EXPECT_EQ(parsed.value().inputs[3].logical_max, 572);   // consumer 0x26 0x3C 0x02
  EXPECT_EQ(parsed.value().inputs[3].bit_size, 16u);
  EXPECT_EQ(parsed.value().input_report_bits[2], 16u);
  EXPECT_EQ(parsed.value().input_report_bits[3], 8u);
}

TEST(HidReportDescriptor, NotAKeyboard) {
  // A three-button mouse: Generic Desktop / Mouse (0x02), buttons and X/Y.
  const Bytes mouse = {0x05, 0x01, 0x09, 0x02, 0xA1, 0x01, 0x09, 0x01, 0xA1, 0x00, 0x05, 0x09, 0x19, 0x01,
                       0x29, 0x03, 0x15, 0x00, 0x25, 0x01, 0x95, 0x03, 0x75, 0x01, 0x81, 0x02, 0x95, 0x01,
                       0x75, 0x05, 0x81, 0x01, 0x05, 0x01, 0x09, 0x30, 0x09, 0x31, 0x15, 0x81, 0x25, 0x7F,
                       0x75, 0x08, 0x95, 0x02, 0x81, 0x06, 0xC0, 0xC0};
  auto parsed = parse_report_descriptor(mouse);
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_TRUE(find_keyboards(parsed.value()).empty());
  EXPECT_EQ(parsed.value().inputs[2].logical_min, -127);  // 0x15 0x81 sign-extends
  EXPECT_EQ(describe_collections(parsed.value()), "usage page 0x01 usage 0x02");
}

struct BadDescriptor {
  Bytes bytes;
  const char* message;
};

TEST(HidReportDescriptor, MalformedDescriptorsNameTheByte) {
  const BadDescriptor cases[] = {
      {{0x05, 0x01, 0x09}, "byte 2: truncated item"},
      {{0x05, 0x01, 0xC0}, "byte 2: End Collection without Collection"},
      {{0xB4}, "byte 0: Pop without Push"},
      {{0x85, 0x00}, "byte 0: Report ID must be 1..255"},
      {{0xA1, 0x01, 0x05, 0x07}, "byte 4: Collection not closed"},
      {{0x75, 0x40, 0x95, 0x01, 0x81, 0x02}, "byte 4: Input with Report Size over 32"},
      {{0xFE, 0x05, 0x10, 0x00}, "byte 0: truncated long item"},
  };
  for (const auto& c : cases) {
    auto parsed = parse_report_descriptor(c.bytes);
    ASSERT_FALSE(parsed.ok()) << c.message;
    EXPECT_EQ(parsed.error().message, std::string("report descriptor: ") + c.message);
  }
}

TEST(HidReportDescriptor, PushPopAndLongItems) {
  // Push the keyboard page, change it, Pop back; a long item in between is skipped.
  const Bytes d = {0x05, 0x01, 0x09, 0x06, 0xA1, 0x01, 0x05, 0x07, 0xA4, 0x05, 0x08, 0xFE, 0x02, 0x33, 0xAA,
                   0xBB, 0xB4, 0x19, 0x04, 0x29, 0x05, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x02,
                   0x81, 0x02, 0x95, 0x06, 0x81, 0x01, 0xC0};
  auto parsed = parse_report_descriptor(d);
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  const auto formats = find_keyboards(parsed.value());
  ASSERT_EQ(formats.size(), 1u);
  ASSERT_EQ(formats[0].bits.size(), 2u);
  EXPECT_EQ(formats[0].bits[1].usage, 0x05);
  EXPECT_EQ(formats[0].payload_bytes, 1u);
}

// ---- decoding report streams ----

struct Step {
  Bytes report;
  std::vector<KeyTransition> expect;
};

std::vector<KeyTransition> decode(HidKeyDecoder& d, const Bytes& r) {
  std::vector<KeyTransition> t(kMaxTransitionsPerReport);
  t.resize(d.decode(r, t.data(), t.size()));
  return t;
}

HidKeyDecoder decoder_for(const Bytes& descriptor) {
  auto parsed = parse_report_descriptor(descriptor);
  EXPECT_TRUE(parsed.ok());
  return HidKeyDecoder(find_keyboards(parsed.value()), parsed.value().uses_report_ids);
}

void run(const Bytes& descriptor, const std::vector<Step>& steps) {
  HidKeyDecoder d = decoder_for(descriptor);
  for (std::size_t i = 0; i < steps.size(); ++i) EXPECT_EQ(decode(d, steps[i].report), steps[i].expect) << "step " << i;
}

using test::boot;
using test::nkro;
constexpr std::uint8_t A = 0x04, B = 0x05, H = 0x0B, I = 0x0C, LShift = 0xE1;

TEST(HidKeyDecoder, BootStream) {
  run(test::kBootKeyboard, {
      {boot(0, {H}), {{H, true}}},
      {boot(0, {H, I}), {{I, true}}},
      {boot(0, {I}), {{H, false}}},
      {boot(0), {{I, false}}},
      // Shift and A in one report: the modifier goes down first.
      {boot(test::kShift, {A}), {{LShift, true}, {A, true}}},
      // Keys up (in usage order) before keys down.
      {boot(0, {B}), {{A, false}, {LShift, false}, {B, true}}},
      // Phantom state (ErrorRollOver in every slot): nothing changes, B stays down.
      {Bytes{0, 0, 1, 1, 1, 1, 1, 1}, {}},
      {boot(0), {{B, false}}},
      // Too short: ignored (counted).
      {Bytes{0, 0, A}, {}},
      // Out of the logical range (0..101): no key.
      {boot(0, {0x70}), {}},
  });
}

TEST(HidKeyDecoder, MediaKeyboardIgnoresConsumerReports) {
  run(test::kMediaKeyboard, {
      {Bytes{1, 0, 0, A, 0, 0, 0, 0, 0}, {{A, true}}},
      {Bytes{2, 0xE9, 0x00}, {}},  // Volume Up on the consumer report
      {Bytes{3, 0x01}, {}},        // System Power Down
      {Bytes{1, 0, 0, 0, 0, 0, 0, 0, 0}, {{A, false}}},
      {Bytes{9, 0, 0}, {}},  // an ID the descriptor does not have
  });
}

TEST(HidKeyDecoder, NkroBitmapHoldsManyKeys) {
  std::vector<std::uint8_t> ten = {0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A, 0x0B, 0x0C, 0x0D};
  std::vector<KeyTransition> downs;
  for (auto u : ten) downs.push_back({u, true});
  std::vector<KeyTransition> ups;
  for (auto u : ten) ups.push_back({u, false});
  run(test::kNkroKeyboard, {
      {nkro(0, ten), downs},  // ten keys at once: more than a boot report can say
      {nkro(test::kRightShift, ten), {{0xE5, true}}},
      {nkro(0), [&] {
         auto v = ups;
         v.insert(v.begin() + 10, {0xE5, false});  // ups in usage order: 0x04.. then 0xE5
         return v;
       }()},
      {nkro(0, {0x7F}), {{0x7F, true}}},  // the last bit of the bitmap
  });
}

TEST(HidKeyDecoder, ReleaseAllAndMalformedCount) {
  HidKeyDecoder d = decoder_for(test::kBootKeyboard);
  decode(d, boot(test::kCtrl, {A, B}));
  std::vector<KeyTransition> t(16);
  t.resize(d.release_all(t.data(), t.size()));
  EXPECT_EQ(t, (std::vector<KeyTransition>{{A, false}, {B, false}, {0xE0, false}}));
  EXPECT_TRUE(d.pressed().none());
  decode(d, Bytes{0});
  EXPECT_EQ(d.malformed(), 1u);
}

TEST(HidKeyDecoder, ExtractBits) {
  const Bytes b = {0b10110100, 0xFF, 0x01};
  EXPECT_EQ(extract_bits(b, 2, 1), 1u);
  EXPECT_EQ(extract_bits(b, 0, 8), 0b10110100u);
  EXPECT_EQ(extract_bits(b, 4, 8), 0xFBu);
  EXPECT_EQ(extract_bits(b, 16, 16), 1u);  // bits past the end read 0
}

}  // namespace
}  // namespace talkface::platform::input
