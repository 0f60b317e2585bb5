#include "talkface/core/utf8.hpp"

#include <array>
#include <cstdint>

namespace talkface::core {
namespace {

// Windows-1252 bytes 0x80-0x9F (the rest of the upper half equals Latin-1). Zero marks the
// five undefined bytes.
constexpr std::array<char16_t, 32> kCp1252High{
    0x20AC, 0,      0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
    0x2039, 0x0152, 0,      0x017D, 0,      0,      0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
    0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0,      0x017E, 0x0178,
};

char32_t cp1252(unsigned char b) {
  if (b < 0x80 || b >= 0xA0) return b;
  const char16_t c = kCp1252High[b - 0x80];
  return c == 0 ? char32_t{0xFFFD} : char32_t{c};
}

bool is_cont(unsigned char b) { return (b & 0xC0) == 0x80; }

// U+00C0-U+00FF. nullptr: not a letter (× and ÷). Upper case is C0-DE, lower DF-FF.
constexpr std::array<const char*, 64> kLatin1{
    "a", "a", "a", "a", "a", "a", "ae", "c",     "e", "e", "e", "e", "i", "i", "i",  "i",   //
    "d", "n", "o", "o", "o", "o", "o",  nullptr, "o", "u", "u", "u", "u", "y", "th", "ss",  //
    "a", "a", "a", "a", "a", "a", "ae", "c",     "e", "e", "e", "e", "i", "i", "i",  "i",   //
    "d", "n", "o", "o", "o", "o", "o",  nullptr, "o", "u", "u", "u", "u", "y", "th", "y",   //
};

// U+0100-U+017F, one entry per code point; case follows the block's pairing (see
// latin_ext_a_upper).
constexpr std::array<const char*, 128> kLatinExtA{
    "a", "a", "a",  "a",  "a", "a", "c", "c", "c", "c", "c",  "c",  "c", "c", "d", "d",  // 0100
    "d", "d", "e",  "e",  "e", "e", "e", "e", "e", "e", "e",  "e",  "g", "g", "g", "g",  // 0110
    "g", "g", "g",  "g",  "h", "h", "h", "h", "i", "i", "i",  "i",  "i", "i", "i", "i",  // 0120
    "i", "i", "ij", "ij", "j", "j", "k", "k", "k", "l", "l",  "l",  "l", "l", "l", "l",  // 0130
    "l", "l", "l",  "n",  "n", "n", "n", "n", "n", "n", "ng", "ng", "o", "o", "o", "o",  // 0140
    "o", "o", "oe", "oe", "r", "r", "r", "r", "r", "r", "s",  "s",  "s", "s", "s", "s",  // 0150
    "s", "s", "t",  "t",  "t", "t", "t", "t", "u", "u", "u",  "u",  "u", "u", "u", "u",  // 0160
    "u", "u", "u",  "u",  "w", "w", "y", "y", "y", "z", "z",  "z",  "z", "z", "z", "s",  // 0170
};

bool latin_ext_a_upper(char32_t c) {
  // Pairs start on even code points up to U+0137 and from U+014A to U+0177, on odd ones from
  // U+0139 to U+0148 and from U+0179 to U+017E. U+0138 (kra), U+0149 (ŉ) and U+017F (long s)
  // are lower case; U+0178 (Ÿ) is upper case.
  if (c == 0x138 || c == 0x149 || c == 0x17F) return false;
  if (c == 0x178) return true;
  const bool odd_pairs = (c >= 0x139 && c <= 0x148) || (c >= 0x179 && c <= 0x17E);
  return odd_pairs ? (c & 1) == 1 : (c & 1) == 0;
}

}  // namespace

std::vector<char32_t> decode_utf8_lossy(std::string_view bytes) {
  std::vector<char32_t> out;
  out.reserve(bytes.size());
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  auto at = [&](std::size_t k) { return static_cast<unsigned char>(bytes[k]); };
  while (i < n) {
    const unsigned char b = at(i);
    if (b < 0x80) {
      out.push_back(b);
      ++i;
      continue;
    }
    // Length and the allowed range of the second byte (this excludes overlong forms,
    // surrogates and code points beyond U+10FFFF in one check).
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (b >= 0xC2 && b <= 0xDF) {
      len = 2;
    } else if (b >= 0xE0 && b <= 0xEF) {
      len = 3;
      if (b == 0xE0) lo = 0xA0;
      if (b == 0xED) hi = 0x9F;
    } else if (b >= 0xF0 && b <= 0xF4) {
      len = 4;
      if (b == 0xF0) lo = 0x90;
      if (b == 0xF4) hi = 0x8F;
    }
    bool ok = len != 0 && i + len <= n && at(i + 1) >= lo && at(i + 1) <= hi;
    for (std::size_t k = 2; ok && k < len; ++k) ok = is_cont(at(i + k));
    if (!ok) {
      out.push_back(cp1252(b));
      ++i;
      continue;
    }
    char32_t c = b & (len == 2 ? 0x1F : len == 3 ? 0x0F : 0x07);
    for (std::size_t k = 1; k < len; ++k) c = (c << 6) | (at(i + k) & 0x3F);
    out.push_back(c);
    i += len;
  }
  return out;
}

std::size_t encode_utf8(char32_t c, std::span<char, kUtf8MaxBytes> out) {
  auto byte = [](char32_t v) { return static_cast<char>(static_cast<unsigned char>(v)); };
  if (c < 0x80) {
    out[0] = byte(c);
    return 1;
  }
  if (c < 0x800) {
    out[0] = byte(0xC0 | (c >> 6));
    out[1] = byte(0x80 | (c & 0x3F));
    return 2;
  }
  if ((c >= 0xD800 && c <= 0xDFFF) || c > 0x10FFFF) c = kReplacementChar;
  if (c < 0x10000) {
    out[0] = byte(0xE0 | (c >> 12));
    out[1] = byte(0x80 | ((c >> 6) & 0x3F));
    out[2] = byte(0x80 | (c & 0x3F));
    return 3;
  }
  out[0] = byte(0xF0 | (c >> 18));
  out[1] = byte(0x80 | ((c >> 12) & 0x3F));
  out[2] = byte(0x80 | ((c >> 6) & 0x3F));
  out[3] = byte(0x80 | (c & 0x3F));
  return 4;
}

void append_utf8(std::string& out, char32_t c) {
  char bytes[kUtf8MaxBytes];
  out.append(bytes, encode_utf8(c, bytes));
}

LetterFold fold_letter(char32_t c) {
  static constexpr std::array<const char*, 26> kAscii{"a", "b", "c", "d", "e", "f", "g", "h", "i",
                                                      "j", "k", "l", "m", "n", "o", "p", "q", "r",
                                                      "s", "t", "u", "v", "w", "x", "y", "z"};
  if (c >= 'a' && c <= 'z') return {kAscii[c - 'a'], false};
  if (c >= 'A' && c <= 'Z') return {kAscii[c - 'A'], true};
  if (c >= 0xC0 && c <= 0xFF) {
    const char* a = kLatin1[c - 0xC0];
    if (a == nullptr) return {};
    return {a, c <= 0xDE};
  }
  if (c >= 0x100 && c <= 0x17F) return {kLatinExtA[c - 0x100], latin_ext_a_upper(c)};
  switch (c) {
    case 0xAA: return {"a", false};    // ª feminine ordinal indicator
    case 0xBA: return {"o", false};    // º masculine ordinal indicator
    case 0x192: return {"f", false};   // ƒ
    case 0x218: return {"s", true};    // Ș
    case 0x219: return {"s", false};   // ș
    case 0x21A: return {"t", true};    // Ț
    case 0x21B: return {"t", false};   // ț
    case 0x1E9E: return {"ss", true};  // ẞ capital sharp s
    case 0xFB00: return {"ff", false};
    case 0xFB01: return {"fi", false};
    case 0xFB02: return {"fl", false};
    case 0xFB03: return {"ffi", false};
    case 0xFB04: return {"ffl", false};
    case 0xFB05:
    case 0xFB06: return {"st", false};
    default: return {};
  }
}

bool is_combining_mark(char32_t c) {
  return (c >= 0x300 && c <= 0x36F) || (c >= 0x1AB0 && c <= 0x1AFF) ||
         (c >= 0x1DC0 && c <= 0x1DFF) || (c >= 0x20D0 && c <= 0x20FF) ||
         (c >= 0xFE20 && c <= 0xFE2F);
}

}  // namespace talkface::core
