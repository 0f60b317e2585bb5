#include "talkface/core/utf8.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace talkface::core {
namespace {

// The encoder over a table: ASCII, each sequence length at both of its ends, and the values
// UTF-8 cannot hold (surrogates, beyond U+10FFFF), which become U+FFFD.
struct EncodeCase {
  char32_t code_point;
  std::string_view bytes;
};
constexpr std::array<EncodeCase, 17> kEncodeTable{{
    {0x0000, std::string_view("\0", 1)},
    {U'A', "A"},
    {0x007F, "\x7F"},                // last of one byte
    {0x0080, "\xC2\x80"},            // first of two bytes
    {0x00E9, "\xC3\xA9"},            // é
    {0x07FF, "\xDF\xBF"},            // last of two bytes
    {0x0800, "\xE0\xA0\x80"},        // first of three bytes
    {0x20AC, "\xE2\x82\xAC"},        // €
    {0xD7FF, "\xED\x9F\xBF"},        // last before the surrogates
    {0xD800, "\xEF\xBF\xBD"},        // first surrogate: U+FFFD
    {0xDFFF, "\xEF\xBF\xBD"},        // last surrogate: U+FFFD
    {0xE000, "\xEE\x80\x80"},        // first after the surrogates
    {0xFFFF, "\xEF\xBF\xBF"},        // last of three bytes
    {0x10000, "\xF0\x90\x80\x80"},   // first of four bytes
    {0x10FFFF, "\xF4\x8F\xBF\xBF"},  // last code point
    {0x110000, "\xEF\xBF\xBD"},      // beyond Unicode: U+FFFD
    {0xFFFFFFFF, "\xEF\xBF\xBD"},
}};

TEST(Utf8Test, EncodesTheTable) {
  for (const auto& [c, want] : kEncodeTable) {
    std::array<char, kUtf8MaxBytes> buf{'x', 'x', 'x', 'x'};
    const std::size_t n = encode_utf8(c, buf);
    EXPECT_EQ(std::string_view(buf.data(), n), want) << "U+" << std::hex << std::uint32_t(c);
    for (std::size_t k = n; k < buf.size(); ++k) EXPECT_EQ(buf[k], 'x') << "wrote past the end";
    std::string appended = "<";
    append_utf8(appended, c);
    std::string want_appended = "<";
    want_appended += want;
    EXPECT_EQ(appended, want_appended) << "U+" << std::hex << std::uint32_t(c);
  }
}

bool is_surrogate(char32_t c) { return c >= 0xD800 && c <= 0xDFFF; }

// Every code point survives encode then decode; a surrogate comes back as U+FFFD (the decoder
// would otherwise read its bytes as three CP1252 characters, see DecodeRepairs).
TEST(Utf8Test, RoundTripsEveryCodePoint) {
  std::size_t mismatches = 0;
  for (char32_t c = 0; c <= 0x10FFFF; ++c) {
    char buf[kUtf8MaxBytes];
    const std::size_t n = encode_utf8(c, buf);
    const std::vector<char32_t> back = decode_utf8_lossy(std::string_view(buf, n));
    const char32_t want = is_surrogate(c) ? kReplacementChar : c;
    if (back.size() != 1 || back[0] != want) {
      if (++mismatches <= 5) ADD_FAILURE() << "U+" << std::hex << std::uint32_t(c);
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

// A string of mixed lengths encodes to the concatenation and decodes back whole.
TEST(Utf8Test, AppendsAndDecodesAString) {
  const std::u32string text = U"a\u00E9\u20AC\U0001F600z";
  std::string s;
  for (char32_t c : text) append_utf8(s, c);
  EXPECT_EQ(s, "a\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80z");
  const std::vector<char32_t> back = decode_utf8_lossy(s);
  EXPECT_EQ(std::u32string(back.begin(), back.end()), text);
}

TEST(Utf8Test, FoldTableCoversLatin1AndExtendedA) {
  // Every letter of Latin-1 Supplement and Latin Extended-A folds to a-z, and upper/lower
  // pairs fold alike.
  for (char32_t c = 0xC0; c <= 0x17F; ++c) {
    if (c == 0xD7 || c == 0xF7) {
      EXPECT_EQ(fold_letter(c).ascii, nullptr);
      continue;
    }
    const LetterFold f = fold_letter(c);
    ASSERT_NE(f.ascii, nullptr) << std::hex << static_cast<std::uint32_t>(c);
    for (const char* p = f.ascii; *p != 0; ++p) EXPECT_TRUE(*p >= 'a' && *p <= 'z');
  }
  EXPECT_TRUE(fold_letter(0xC9).upper);   // É
  EXPECT_FALSE(fold_letter(0xE9).upper);  // é
  EXPECT_TRUE(fold_letter(0x141).upper);  // Ł
  EXPECT_FALSE(fold_letter(0x142).upper);
  EXPECT_TRUE(fold_letter(0x179).upper);  // Ź (odd-paired part of the block)
  EXPECT_FALSE(fold_letter(0x17A).upper);
  EXPECT_TRUE(fold_letter(0x178).upper);  // Ÿ
  EXPECT_STREQ(fold_letter(0xDF).ascii, "ss");
  EXPECT_FALSE(fold_letter(0xDF).upper);
}

TEST(Utf8Test, DecodeRepairs) {
  const std::vector<std::pair<std::string, std::u32string>> table{
      {"a\xC3\xA9", U"a\u00E9"},
      {"\xE2\x82\xAC", U"\u20AC"},
      {"\xF0\x9F\x98\x80", U"\U0001F600"},
      {"\xE9", U"\u00E9"},                      // Latin-1
      {"\x80", U"\u20AC"},                      // CP1252 euro
      {"\x81", U"\uFFFD"},                      // undefined in CP1252
      {"\xED\xA0\x80", U"\u00ED\u00A0\u20AC"},  // a surrogate is not UTF-8
      {"\xE2\x82", U"\u00E2\u201A"},            // truncated sequence
  };
  for (const auto& [in, want] : table) {
    const std::vector<char32_t> got = decode_utf8_lossy(in);
    EXPECT_EQ(std::u32string(got.begin(), got.end()), want) << in;
  }
}

}  // namespace
}  // namespace talkface::core
