#include "talkface/core/text/cmudict_reader.hpp"

#include <unordered_map>

namespace talkface::core {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Splits off the next whitespace-separated field of `line`.
std::string_view next_field(std::string_view& line) {
  std::size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  std::size_t j = i;
  while (j < line.size() && !is_space(line[j])) ++j;
  std::string_view field = line.substr(i, j - i);
  line.remove_prefix(j);
  return field;
}

// "word(2)" -> "word"; a word that merely contains '(' elsewhere is left alone.
std::string_view strip_variant(std::string_view w) {
  if (w.size() > 3 && w.back() == ')') {
    const auto open = w.rfind('(');
    if (open != std::string_view::npos && open > 0) {
      bool digits = open + 1 < w.size() - 1;
      for (std::size_t k = open + 1; k + 1 < w.size(); ++k)
        digits = digits && w[k] >= '0' && w[k] <= '9';
      if (digits) return w.substr(0, open);
    }
  }
  return w;
}

}  // namespace

Result<CmudictContents> read_cmudict(std::string_view text, std::string_view name) {
  CmudictContents out;
  std::unordered_map<std::string, std::size_t> index;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    if (line.substr(0, 3) == ";;;") continue;
    const std::string_view word = next_field(line);
    if (word.empty()) continue;  // blank line
    auto where = [&] { return std::string(name) + ":" + std::to_string(line_no) + ": "; };
    std::vector<Phoneme> pron;
    for (std::string_view f = next_field(line); !f.empty(); f = next_field(line)) {
      if (f[0] == '#') break;  // trailing comment, as in newer CMUdict releases
      const auto ph = parse_phoneme(f);
      if (!ph)
        return Error{where() + "unknown phoneme '" + std::string(f) + "' for '" +
                     std::string(word) + "'"};
      pron.push_back(*ph);
    }
    if (pron.empty()) return Error{where() + "no pronunciation for '" + std::string(word) + "'"};
    const std::string base(strip_variant(word));
    auto [it, inserted] = index.try_emplace(base, out.entries.size());
    if (inserted) out.entries.push_back({base, {}});
    out.entries[it->second].second.push_back(std::move(pron));
    ++out.lines;
  }
  if (out.entries.empty()) return Error{std::string(name) + ": no pronunciations found"};
  return out;
}

}  // namespace talkface::core
