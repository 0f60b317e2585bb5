#include "caption/caption_layout.hpp"

namespace talkface::platform::caption {
namespace {

// Byte length of the UTF-8 sequence starting with `lead` (1 for stray bytes, so it always
// advances).
std::size_t seq_len(unsigned char lead) {
  if (lead >= 0xF0 && lead < 0xF8) return 4;
  if (lead >= 0xE0) return lead < 0xF0 ? 3 : 1;
  if (lead >= 0xC0) return 2;
  return 1;
}

// Splits an over-long word into pieces that fit, between code points.
void break_word(std::string_view word, int max_width, const MeasureFn& measure,
                std::vector<std::string>& out) {
  std::string piece;
  for (std::size_t i = 0; i < word.size();) {
    const std::size_t n = std::min(seq_len(static_cast<unsigned char>(word[i])), word.size() - i);
    std::string next = piece;
    next.append(word.substr(i, n));
    if (!piece.empty() && measure(next) > max_width) {
      out.push_back(piece);
      piece.assign(word.substr(i, n));
    } else {
      piece = std::move(next);
    }
    i += n;
  }
  if (!piece.empty()) out.push_back(piece);
}

}  // namespace

std::vector<std::string> wrap_text(std::string_view text, int max_width, const MeasureFn& measure) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ') ++j;
    if (j == i) break;
    const std::string_view word = text.substr(i, j - i);
    i = j;
    std::string candidate = line.empty() ? std::string(word) : line + " " + std::string(word);
    if (measure(candidate) <= max_width) {
      line = std::move(candidate);
      continue;
    }
    if (!line.empty()) lines.push_back(std::move(line));
    line.clear();
    if (measure(word) <= max_width) {
      line.assign(word);
    } else {
      std::vector<std::string> pieces;
      break_word(word, max_width, measure, pieces);
      for (std::size_t k = 0; k + 1 < pieces.size(); ++k) lines.push_back(pieces[k]);
      if (!pieces.empty()) line = pieces.back();
    }
  }
  // A trailing space typed after the last word stays visible, so the cursor moves.
  if (!text.empty() && text.back() == ' ' && !line.empty()) line += ' ';
  if (!line.empty()) lines.push_back(std::move(line));
  return lines;
}

std::vector<std::string> limit_lines(std::vector<std::string> lines, std::size_t max_lines,
                                     bool keep_end) {
  if (lines.size() <= max_lines) return lines;
  if (max_lines == 0) return {};
  if (keep_end) return {lines.end() - std::ptrdiff_t(max_lines), lines.end()};
  lines.resize(max_lines);
  lines.back() += "\xE2\x80\xA6";  // …
  return lines;
}

}  // namespace talkface::platform::caption
