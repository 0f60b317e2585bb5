#include "dictionary.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "talkface/core/text/lts_model_format.hpp"
#include "talkface/core/text/phoneme.hpp"

namespace talkface::lts_train {

std::vector<DictWord> read_dictionary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<DictWord> words;
  std::unordered_map<std::string, std::size_t> index;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string head;
    if (!(fields >> head)) continue;
    // "word(2)" is the second pronunciation of "word".
    if (auto paren = head.find('('); paren != std::string::npos && head.back() == ')')
      head.resize(paren);
    bool plain = !head.empty();
    for (char c : head) plain = plain && core::lts_format::letter_code(c) != 0;
    if (!plain) continue;
    std::vector<std::uint8_t> phones;
    std::string name;
    bool known = true;
    while (fields >> name) {
      auto p = core::parse_phoneme(name);
      if (!p) {
        known = false;
        break;
      }
      phones.push_back(static_cast<std::uint8_t>(static_cast<int>(*p) + 1));
    }
    if (!known || phones.empty()) continue;
    auto [it, fresh] = index.try_emplace(head, words.size());
    if (fresh) {
      DictWord w;
      w.spelling = head;
      for (char c : head) w.letters.push_back(static_cast<std::uint8_t>(core::lts_format::letter_code(c)));
      words.push_back(std::move(w));
    }
    words[it->second].pronunciations.push_back(std::move(phones));
  }
  if (words.empty()) throw std::runtime_error(path + ": no usable entries");
  return words;
}

bool is_heldout(std::string_view spelling) {
  std::uint64_t h = 14695981039346656037ull;
  for (char c : spelling) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  h ^= kHeldoutSeed;
  // splitmix64's finaliser spreads FNV's weak low bits before the modulus.
  h += 0x9e3779b97f4a7c15ull;
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h % 1000 < 50;
}

}  // namespace talkface::lts_train
