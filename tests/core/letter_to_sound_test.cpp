#include "talkface/core/text/letter_to_sound.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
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
void reseal(std::vector<std::uint8_t>& b) {  // a valid checksum over damaged contents
  put32(b, b.size() - 4, lts_format::fnv1a32(b.data(), b.size() - 4));
}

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
         std::swap(b[lts_format::kHeaderSize + 4 * 2 + i], b[lts_format::kHeaderSize + 4 * 300 + i]);
       reseal(b);
     },
     "graphones not sorted by their letters"},
    {"child range past the end",
     [](auto& b) {
       put32(b, b.size() - 8, 0xFFFFFFu);
       reseal(b);
     },
     "child ranges"},
    {"child range pointing backwards",
     [](auto& b) {
       put32(b, b.size() - 4 - 4 * 2000, 3);
       reseal(b);
     },
     "trie"},
};

class LetterToSoundCorruptTest : public ::testing::TestWithParam<CorruptCase> {};

TEST_P(LetterToSoundCorruptTest, RejectsWithFileAndReason) {
  auto bytes = read_bytes(kAssets + "/lts.bin");
  ASSERT_GT(bytes.size(), 100000u) << "build the talkface_lts_assets target first";
  ASSERT_TRUE(LetterToSound::from_bytes(bytes, "lts.bin").ok());
  GetParam().damage(bytes);
  auto r = LetterToSound::from_bytes(std::move(bytes), "damaged-lts.bin");
  ASSERT_FALSE(r.ok()) << GetParam().what;
  EXPECT_EQ(r.error().message.rfind("damaged-lts.bin: ", 0), 0u) << r.error().message;
  EXPECT_NE(r.error().message.find(GetParam().reason), std::string::npos) << r.error().message;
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
    {"cat", "K AE T"},         {"ship", "SH IH P"},        {"string", "S T R IH NG"},
    {"blick", "B L IH K"},     {"thrip", "TH R IH P"},     {"snork", "S N AO R K"},
    {"plimming", "P L IH M IH NG"}, {"chumped", "CH AH M P T"}, {"fleep", "F L IY P"},
    {"don't", "D OW N T"},     {"grake", "G R EY K"},      {"quist", "K W IH S T"},
};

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
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  const auto ratio = [](std::size_t a, std::size_t b) { return static_cast<double>(a) / static_cast<double>(b); };
  const double acc = ratio(right, words.size());
  const double per = ratio(edits, phones);
  std::printf("held-out words %zu: word accuracy %.4f, PER %.4f (any variant); "
              "%.4f, %.4f (first pronunciation only); %.1f us/word\n",
              words.size(), acc, per, ratio(right_first, words.size()), ratio(edits_first, phones_first),
              us / static_cast<double>(words.size()));
  EXPECT_GE(acc, 0.68);
  EXPECT_LE(per, 0.08);
}

}  // namespace
}  // namespace talkface::core
