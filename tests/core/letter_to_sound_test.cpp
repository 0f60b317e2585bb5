#include "talkface/core/text/letter_to_sound.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "talkface/core/text/lts_model_format.hpp"

namespace talkface::core {
namespace {

const std::string kAssets = TALKFACE_BUILD_ASSETS_DIR;

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<Phoneme> parse_phones(const std::string& text) {
  std::vector<Phoneme> out;
  std::istringstream in(text);
  std::string name;
  while (in >> name) {
    auto p = parse_phoneme(name);
    EXPECT_TRUE(p) << name;
    if (p) out.push_back(*p);
  }
  return out;
}

std::string names(const std::vector<Phoneme>& ps) {
  std::string s;
  for (Phoneme p : ps) {
    if (!s.empty()) s += ' ';
    s += phoneme_name(p);
  }
  return s;
}

std::size_t edit_distance(const std::vector<Phoneme>& a, const std::vector<Phoneme>& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

void put32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void reseal(std::vector<std::uint8_t>& b) {  // a valid checksum over damaged contents
  put32(b, b.size() - 4, lts_format::checksum(b.data(), b.size() - 4));
}

// Where node i's record starts, and the record itself (lts_model_format.hpp).
std::size_t node_at(const std::vector<std::uint8_t>& b, std::uint32_t i) {
  std::uint32_t g = 0;
  std::memcpy(&g, b.data() + 16, 4);
  return lts_format::nodes_offset(g) + sizeof(lts_format::NodeRecord) * i;
}
lts_format::NodeRecord node(const std::vector<std::uint8_t>& b, std::uint32_t i) {
  lts_format::NodeRecord n;
  std::memcpy(&n, b.data() + node_at(b, i), sizeof n);
  return n;
}
std::uint32_t node_count(const std::vector<std::uint8_t>& b) {
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 20, 4);
  return n;
}
// The first node past the unigrams (depth 2 or more) with children, or without.
std::uint32_t first_deep_node(const std::vector<std::uint8_t>& b, bool with_children) {
  const auto root = node(b, 0);
  for (std::uint32_t i = root.child_begin + root.child_count; i < node_count(b); ++i)
    if ((node(b, i).child_count != 0) == with_children) return i;
  return 0;
}
// Offsets of the fields inside a node record.
constexpr std::size_t kChildBegin = 0, kLink = 4, kToken = 8, kChildCount = 14;

// Each case damages a good model; the loader must refuse it with a message naming the file
// and containing the reason.
struct CorruptCase {
  const char* what;
  std::function<void(std::vector<std::uint8_t>&)> damage;
  const char* reason;
};

const std::vector<CorruptCase> kCorrupt{
    {"empty", [](auto& b) { b.clear(); }, "empty"},
    {"half a header", [](auto& b) { b.resize(20); }, "truncated header"},
    {"bad magic", [](auto& b) { b[0] = 'X'; }, "bad magic"},
    {"future version", [](auto& b) { put32(b, 8, 99); }, "unsupported version"},
    {"the unmapped version 1", [](auto& b) { put32(b, 8, 1); }, "unsupported version 1"},
    {"order zero", [](auto& b) { put32(b, 12, 0); }, "order out of range"},
    {"truncated body", [](auto& b) { b.resize(b.size() - 1000); }, "does not match its header"},
    {"trailing bytes", [](auto& b) { b.push_back(0); }, "does not match its header"},
    {"node count too big", [](auto& b) { put32(b, 20, 1u << 20); }, "does not match its header"},
    {"flipped byte", [](auto& b) { b[b.size() / 2] ^= 0x40; }, "checksum mismatch"},
    {"graphone out of range",
     [](auto& b) {
       b[lts_format::kHeaderSize + 4 * 5 + 2] = 200;
       reseal(b);
     },
     "graphone 5 out of range"},
    {"graphones out of letter order",  // the decoder relies on each letter chunk being one id range
     [](auto& b) {
       for (int i = 0; i < 4; ++i)
         std::swap(b[lts_format::kHeaderSize + 4 * 2 + i],
                   b[lts_format::kHeaderSize + 4 * 300 + i]);
       reseal(b);
     },
     "graphones not sorted by their letters"},
    {"child range past the end",
     [](auto& b) {
       put16(b, node_at(b, node_count(b) - 1) + kChildCount, 5);
       reseal(b);
     },
     "child ranges do not cover the nodes"},
    {"child range pointing backwards",
     [](auto& b) {
       put32(b, node_at(b, node_count(b) - 2000) + kChildBegin, 3);
       reseal(b);
     },
     "child ranges out of order"},
    {"order below the depth of the trie",
     [](auto& b) {
       put32(b, 12, 2);
       reseal(b);
     },
     "trie deeper than the model order"},
    {"token out of range",
     [](auto& b) {
       put16(b, node_at(b, 3) + kToken, 0xFFFF);
       reseal(b);
     },
     "trie token out of range at node 3"},
    {"unigrams out of order",
     [](auto& b) {
       const auto t1 = node(b, 1).token, t2 = node(b, 2).token;
       put16(b, node_at(b, 1) + kToken, t2);
       put16(b, node_at(b, 2) + kToken, t1);
       reseal(b);
     },
     "trie children not sorted"},
    {"history linked to the wrong suffix",
     [](auto& b) {
       const std::uint32_t c = first_deep_node(b, true);
       put32(b, node_at(b, c) + kLink, node(b, c).link + 1);
       reseal(b);
     },
     "trie lacks the backoff n-gram of node"},
    {"leaf linked forward",
     [](auto& b) {
       const std::uint32_t c = first_deep_node(b, false);
       put32(b, node_at(b, c) + kLink, c + 1);
       reseal(b);
     },
     "trie lacks the backoff n-gram of node"},
};

class LetterToSoundCorruptTest : public ::testing::TestWithParam<CorruptCase> {};

// Loading reads the header and the small tables; verify() reads the rest. Every damage is
// refused by one or the other, with the file's name and the reason; a model that loads in spite
// of its damage still answers every word with phonemes, and ends.
TEST_P(LetterToSoundCorruptTest, RejectsWithFileAndReason) {
  auto bytes = read_bytes(kAssets + "/lts.bin");
  ASSERT_GT(bytes.size(), 100000u) << "build the talkface_lts_assets target first";
  {
    auto good = LetterToSound::from_bytes(bytes, "lts.bin");
    ASSERT_TRUE(good.ok()) << good.error().message;
    ASSERT_TRUE(good.value().verify().ok());
  }
  GetParam().damage(bytes);
  auto r = LetterToSound::from_bytes(std::move(bytes), "damaged-lts.bin");
  std::string error;
  if (!r.ok()) {
    error = r.error().message;
  } else {
    for (const char* w : {"cat", "blorptastic", "don't", "zzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzz"})
      for (Phoneme ph : r.value().pronounce(w)) EXPECT_LT(int(ph), kPhonemeCount) << w;
    const Status v = r.value().verify();
    ASSERT_FALSE(v.ok()) << GetParam().what << ": loads and verifies";
    error = v.error().message;
  }
  EXPECT_EQ(error.rfind("damaged-lts.bin: ", 0), 0u) << error;
  EXPECT_NE(error.find(GetParam().reason), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(Cases, LetterToSoundCorruptTest, ::testing::ValuesIn(kCorrupt),
                         [](const ::testing::TestParamInfo<CorruptCase>& param_info) {
                           std::string n = param_info.param.what;
                           std::replace(n.begin(), n.end(), ' ', '_');
                           return n;
                         });

// Regular spellings, most of them not dictionary words, read the way English spelling rules
// read them: the evaluation model has to generalise, not recall.
struct WordCase {
  const char* word;
  const char* phones;
};
const std::vector<WordCase> kRegular{
    {"cat", "K AE T"},
    {"ship", "SH IH P"},
    {"string", "S T R IH NG"},
    {"blick", "B L IH K"},
    {"thrip", "TH R IH P"},
    {"snork", "S N AO R K"},
    {"plimming", "P L IH M IH NG"},
    {"chumped", "CH AH M P T"},
    {"fleep", "F L IY P"},
    {"don't", "D OW N T"},
    {"grake", "G R EY K"},
    {"quist", "K W IH S T"},
};

// A view searches the caller's bytes in place, at any alignment, and reads as the adopted copy.
TEST(LetterToSoundTest, ViewOfUnalignedBytesReadsAsTheCopy) {
  const auto bytes = read_bytes(kAssets + "/lts.bin");
  std::vector<std::uint8_t> shifted(bytes.size() + 1);
  std::memcpy(shifted.data() + 1, bytes.data(), bytes.size());
  auto copy = LetterToSound::from_bytes(bytes, "lts.bin");
  auto view = LetterToSound::view(std::span(shifted).subspan(1), "lts.bin");
  ASSERT_TRUE(copy.ok()) << copy.error().message;
  ASSERT_TRUE(view.ok()) << view.error().message;
  const LetterToSound moved = std::move(view).value();  // the bytes stay where they are
  for (const char* w : {"blorptastic", "zorgle", "talkface", "antidisestablishmentarianism"})
    EXPECT_EQ(names(moved.pronounce(w)), names(copy.value().pronounce(w))) << w;
  auto damaged = shifted;
  damaged[1 + bytes.size() / 2] ^= 0x40;
  auto bad = LetterToSound::view(std::span(damaged).subspan(1), "view.bin");
  ASSERT_TRUE(bad.ok()) << "a trie node's damage is not read at load";
  const Status v = bad.value().verify();
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().message, "view.bin: checksum mismatch");
}

TEST(LetterToSoundTest, RegularWords) {
  auto r = LetterToSound::from_bytes(read_bytes(kAssets + "/lts-eval.bin"), "lts-eval.bin");
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (const auto& c : kRegular) EXPECT_EQ(names(r.value().pronounce(c.word)), c.phones) << c.word;
}

TEST(LetterToSoundTest, IgnoresOtherCharactersAndEmptyWords) {
  auto r = LetterToSound::from_bytes(read_bytes(kAssets + "/lts.bin"), "lts.bin");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const LetterToSound& lts = r.value();
  EXPECT_TRUE(lts.pronounce("").empty());
  EXPECT_TRUE(lts.pronounce("123 -!").empty());
  EXPECT_EQ(lts.pronounce("c-a-t"), lts.pronounce("cat"));
  EXPECT_FALSE(lts.pronounce("'").size() > 1);
  // A long run of letters must decode without trouble.
  EXPECT_FALSE(lts.pronounce(std::string(200, 'a')).empty());
}

// The held-out 5% (tools/lts_train/dictionary.hpp: is_heldout), which lts-eval.bin never saw.
// A word counts as correct if the output equals any of its reference pronunciations; its phone
// errors are the edits to the nearest reference. The figures against the first (default)
// pronunciation only are printed too.
TEST(LetterToSoundTest, HeldoutAccuracy) {
  auto r = LetterToSound::from_bytes(read_bytes(kAssets + "/lts-eval.bin"), "lts-eval.bin");
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::ifstream in(kAssets + "/lts-heldout.txt");
  ASSERT_TRUE(in) << "missing lts-heldout.txt";
  std::vector<std::pair<std::string, std::vector<std::vector<Phoneme>>>> words;
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    ASSERT_NE(space, std::string::npos) << line;
    std::string w = line.substr(0, space);
    if (words.empty() || words.back().first != w) words.push_back({w, {}});
    words.back().second.push_back(parse_phones(line.substr(space + 1)));
  }
  ASSERT_GT(words.size(), 5000u);
  std::size_t right = 0, right_first = 0, edits = 0, phones = 0, edits_first = 0, phones_first = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [w, refs] : words) {
    const auto got = r.value().pronounce(w);
    std::size_t best = SIZE_MAX, best_len = 0;
    for (const auto& ref : refs) {
      const std::size_t d = edit_distance(got, ref);
      if (d < best) {
        best = d;
        best_len = ref.size();
      }
    }
    right += best == 0;
    edits += best;
    phones += best_len;
    const std::size_t d0 = edit_distance(got, refs.front());
    right_first += d0 == 0;
    edits_first += d0;
    phones_first += refs.front().size();
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  const auto ratio = [](std::size_t a, std::size_t b) {
    return static_cast<double>(a) / static_cast<double>(b);
  };
  const double acc = ratio(right, words.size());
  const double per = ratio(edits, phones);
  std::printf(
      "held-out words %zu: word accuracy %.4f, PER %.4f (any variant); "
      "%.4f, %.4f (first pronunciation only); %.1f us/word\n",
      words.size(), acc, per, ratio(right_first, words.size()), ratio(edits_first, phones_first),
      us / static_cast<double>(words.size()));
  EXPECT_GE(acc, 0.68);
  EXPECT_LE(per, 0.08);
}

}  // namespace
}  // namespace talkface::core
