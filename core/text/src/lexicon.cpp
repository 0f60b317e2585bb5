#include "talkface/core/text/lexicon.hpp"

#include <algorithm>
#include <cstring>
#include <map>

namespace talkface::core {
namespace {

constexpr char kMagic[4] = {'T', 'F', 'L', 'X'};
constexpr std::size_t kHeaderWords = 6;  // magic, version, W, P, S, F

std::uint32_t read_u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}

char ascii_lower(char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; }

// Compares a stored (lower-case) word with a query, folding the query's ASCII case.
int compare_folded(std::string_view stored, std::string_view query) {
  const std::size_t n = std::min(stored.size(), query.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = static_cast<unsigned char>(stored[i]);
    const auto b = static_cast<unsigned char>(ascii_lower(query[i]));
    if (a != b) return a < b ? -1 : 1;
  }
  if (stored.size() == query.size()) return 0;
  return stored.size() < query.size() ? -1 : 1;
}

Error bad(std::string_view name, const std::string& why) {
  return Error{std::string(name) + ": corrupt lexicon: " + why};
}

}  // namespace

Result<Lexicon> Lexicon::from_bytes(std::vector<std::uint8_t> bytes, std::string_view name) {
  const std::span<const std::uint8_t> view_of(bytes);
  return check(std::move(bytes), view_of, name);  // a moved vector keeps its buffer
}

Result<Lexicon> Lexicon::view(std::span<const std::uint8_t> bytes, std::string_view name) {
  return check({}, bytes, name);
}

Result<Lexicon> Lexicon::check(std::vector<std::uint8_t> owned, std::span<const std::uint8_t> bytes,
                               std::string_view name) {
  if (bytes.size() < kHeaderWords * 4) return bad(name, "file too short for its header");
  if (std::memcmp(bytes.data(), kMagic, 4) != 0)
    return bad(name, "bad magic (not a talkface lexicon)");
  const std::uint8_t* p = bytes.data();
  const std::uint32_t version = read_u32(p + 4);
  if (version != kVersion)
    return bad(name,
               "version " + std::to_string(version) + ", expected " + std::to_string(kVersion));
  const std::uint64_t w = read_u32(p + 8), np = read_u32(p + 12), s = read_u32(p + 16),
                      f = read_u32(p + 20);
  if (w == 0 || np < w) return bad(name, "no words, or fewer pronunciations than words");
  const std::uint64_t need = kHeaderWords * 4 + 4 * ((w + 1) * 2 + (np + 1)) + s + f;
  if (need != bytes.size())
    return bad(name, "size " + std::to_string(bytes.size()) + " bytes, header implies " +
                         std::to_string(need));

  Lexicon lex;
  lex.word_count_ = std::uint32_t(w);
  lex.pron_count_ = std::uint32_t(np);
  lex.string_bytes_ = std::uint32_t(s);
  lex.phone_bytes_ = std::uint32_t(f);
  lex.word_offset_at_ = kHeaderWords * 4;
  lex.pron_first_at_ = lex.word_offset_at_ + 4 * (w + 1);
  lex.pron_offset_at_ = lex.pron_first_at_ + 4 * (w + 1);
  lex.strings_at_ = lex.pron_offset_at_ + 4 * (np + 1);
  lex.phones_at_ = lex.strings_at_ + s;
  lex.name_ = std::string(name);
  lex.owned_ = std::move(owned);
  lex.bytes_ = bytes;
  return lex;
}

// Every offset array must start at 0, never decrease and end at its pool's size; words must be
// non-empty, sorted and unique; every phone byte a phoneme. Lookups do not rely on it (they
// bound what they read), but a file that fails it is damaged and would give wrong answers.
Status Lexicon::verify() const {
  const std::uint8_t* p = bytes_.data();
  auto u32_at = [&](std::size_t base, std::size_t i) { return read_u32(p + base + 4 * i); };
  auto monotone = [&](std::size_t base, std::uint64_t count, std::uint64_t end) {
    if (u32_at(base, 0) != 0 || u32_at(base, count) != end) return false;
    for (std::size_t i = 0; i < count; ++i)
      if (u32_at(base, i + 1) <= u32_at(base, i)) return false;
    return true;
  };
  if (!monotone(word_offset_at_, word_count_, string_bytes_))
    return bad(name_, "word offsets out of order or out of range");
  if (!monotone(pron_first_at_, word_count_, pron_count_))
    return bad(name_, "pronunciation index out of order or out of range");
  if (!monotone(pron_offset_at_, pron_count_, phone_bytes_))
    return bad(name_, "phone offsets out of order or out of range");
  for (std::uint64_t i = 0; i < phone_bytes_; ++i)
    if (p[phones_at_ + i] >= kPhonemeCount) return bad(name_, "phone byte out of range");
  for (std::size_t i = 1; i < word_count_; ++i)
    if (!(word_at(i - 1) < word_at(i))) return bad(name_, "words not sorted or not unique");
  return {};
}

std::vector<std::uint8_t> Lexicon::compile(
    const std::vector<std::pair<std::string, std::vector<std::vector<Phoneme>>>>& entries) {
  std::map<std::string, std::vector<std::vector<Phoneme>>> sorted;
  for (const auto& [word, prons] : entries) {
    std::string key(word);
    std::transform(key.begin(), key.end(), key.begin(), ascii_lower);
    if (key.empty() || prons.empty()) continue;
    auto& dst = sorted[key];
    for (const auto& pr : prons)
      if (!pr.empty()) dst.push_back(pr);
    if (dst.empty()) sorted.erase(key);
  }
  std::vector<std::uint32_t> word_offset{0}, pron_first{0}, pron_offset{0};
  std::string strings;
  std::vector<std::uint8_t> phones;
  for (const auto& [word, prons] : sorted) {
    strings += word;
    word_offset.push_back(std::uint32_t(strings.size()));
    for (const auto& pr : prons) {
      for (Phoneme ph : pr) phones.push_back(std::uint8_t(ph));
      pron_offset.push_back(std::uint32_t(phones.size()));
    }
    pron_first.push_back(std::uint32_t(pron_offset.size() - 1));
  }
  std::vector<std::uint8_t> out(kMagic, kMagic + 4);
  put_u32(out, kVersion);
  put_u32(out, std::uint32_t(sorted.size()));
  put_u32(out, std::uint32_t(pron_offset.size() - 1));
  put_u32(out, std::uint32_t(strings.size()));
  put_u32(out, std::uint32_t(phones.size()));
  for (auto v : word_offset) put_u32(out, v);
  for (auto v : pron_first) put_u32(out, v);
  for (auto v : pron_offset) put_u32(out, v);
  out.insert(out.end(), strings.begin(), strings.end());
  out.insert(out.end(), phones.begin(), phones.end());
  return out;
}

// The accessors bound every offset they read by its pool (only a damaged file, which verify()
// would refuse, breaks them): a bad word reads as empty, a bad pronunciation as none.
std::string_view Lexicon::word_at(std::size_t i) const {
  const auto* p = bytes_.data();
  const auto a = read_u32(p + word_offset_at_ + 4 * i),
             b = read_u32(p + word_offset_at_ + 4 * (i + 1));
  if (a > b || b > string_bytes_) return {};
  return {reinterpret_cast<const char*>(p + strings_at_ + a), std::size_t(b - a)};
}

Pronunciation Lexicon::pron_at(std::size_t k) const {
  if (k >= pron_count_) return {};
  const auto* p = bytes_.data();
  const auto a = read_u32(p + pron_offset_at_ + 4 * k),
             b = read_u32(p + pron_offset_at_ + 4 * (k + 1));
  if (a > b || b > phone_bytes_) return {};
  for (auto at = a; at < b; ++at)
    if (p[phones_at_ + at] >= kPhonemeCount) return {};
  return {reinterpret_cast<const Phoneme*>(p + phones_at_ + a), std::size_t(b - a)};
}

long Lexicon::find(std::string_view word) const {
  if (word.empty()) return -1;
  std::size_t lo = 0, hi = word_count_;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    const int c = compare_folded(word_at(mid), word);
    if (c == 0) return long(mid);
    if (c < 0)
      lo = mid + 1;
    else
      hi = mid;
  }
  return -1;
}

std::vector<Pronunciation> Lexicon::lookup(std::string_view word) const {
  std::vector<Pronunciation> out;
  const long i = find(word);
  if (i < 0) return out;
  const auto* p = bytes_.data();
  const auto a = read_u32(p + pron_first_at_ + 4 * std::size_t(i));
  const auto b = std::min(read_u32(p + pron_first_at_ + 4 * std::size_t(i + 1)), pron_count_);
  for (auto k = a; k < b; ++k)
    if (const Pronunciation pr = pron_at(k); !pr.empty()) out.push_back(pr);
  return out;
}

Pronunciation Lexicon::first(std::string_view word) const {
  const long i = find(word);
  if (i < 0) return {};
  return pron_at(read_u32(bytes_.data() + pron_first_at_ + 4 * std::size_t(i)));
}

}  // namespace talkface::core
