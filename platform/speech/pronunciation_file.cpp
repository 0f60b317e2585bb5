#include "speech/pronunciation_file.hpp"

#include "io/file_io.hpp"
#include "speech/flite_phones.hpp"

namespace talkface::platform::speech {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// A word as the normaliser makes them: letters and apostrophes, folded to lower case.
bool fold_word(std::string_view w, std::string& out) {
  out.clear();
  bool letter = false;
  for (char c : w) {
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    if (c >= 'a' && c <= 'z') {
      letter = true;
    } else if (c != '\'') {
      return false;
    }
    out += c;
  }
  return letter;
}

// Shows a field in an error without letting control bytes or a megabyte line through.
std::string shown(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (s.size() > 40) out += "...";
  return out;
}

// 'S', built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
std::string quoted(std::string_view s) {
  std::string q(1, '\'');
  q.append(s);
  q += '\'';
  return q;
}

// The stressed vowel when the line gives no digits: the first full vowel (AH and IH only when
// nothing else is there), as core::phonemize infers it.
int inferred_stress(const std::vector<core::Phoneme>& ph) {
  int first = -1;
  for (std::size_t i = 0; i < ph.size(); ++i) {
    if (!core::is_vowel(ph[i])) continue;
    if (first < 0) first = int(i);
    if (ph[i] != core::Phoneme::AH && ph[i] != core::Phoneme::IH) return int(i);
  }
  return first;
}

}  // namespace

core::Result<PronunciationTable> parse_pronunciations(std::string_view text,
                                                      std::string_view name) {
  PronunciationTable table;
  std::string errors;
  auto fail = [&](int line, const std::string& why) {
    if (!errors.empty()) errors += '\n';
    errors += std::string(name) + ':' + std::to_string(line) + ": " + why;
  };
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    const auto fields = fields_of(line);
    if (fields.empty()) continue;
    std::string word;
    if (!fold_word(fields[0], word)) {
      fail(line_no, quoted(shown(fields[0])) + " is not a word (letters and apostrophes)");
      continue;
    }
    if (fields.size() < 2) {
      fail(line_no, quoted(word) + " has no phonemes (WORD PH ON EMES)");
      continue;
    }
    UserPronunciation pron;
    pron.line = line_no;
    std::vector<int> stress;  // per phoneme: -1 none given, 0 or 1
    bool bad = false, any_digit = false;
    for (std::size_t f = 1; f < fields.size(); ++f) {
      std::string upper(fields[f]);
      for (char& c : upper)
        if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
      const auto p = core::parse_phoneme(upper);
      if (!p) {
        fail(line_no, "unknown phoneme " + quoted(shown(fields[f])) + " in " + quoted(word) +
                          " (CMU phonemes: AA AE AH ... ZH, vowels with an optional 0, 1 or 2)");
        bad = true;
        break;
      }
      const char last = upper.back();
      const bool digit = last >= '0' && last <= '9';
      if (digit && !core::is_vowel(*p)) {
        fail(line_no,
             "stress digit on the consonant " + quoted(shown(fields[f])) + " in " + quoted(word));
        bad = true;
        break;
      }
      any_digit = any_digit || digit;
      pron.phonemes.push_back(*p);
      stress.push_back(digit ? (last == '0' ? 0 : 1) : -1);
    }
    if (bad) continue;
    if (const auto it = table.find(word); it != table.end()) {
      fail(line_no, quoted(word) + " is given twice (first on line " +
                        std::to_string(it->second.line) + ")");
      continue;
    }
    if (any_digit) {
      for (std::size_t i = 0; i < pron.phonemes.size(); ++i) {
        if (!pron.flite_phones.empty()) pron.flite_phones += ' ';
        pron.flite_phones += flite_phone(pron.phonemes[i]);
        if (core::is_vowel(pron.phonemes[i])) pron.flite_phones += stress[i] == 1 ? '1' : '0';
      }
    } else {
      pron.flite_phones = flite_pronunciation(pron.phonemes, inferred_stress(pron.phonemes));
    }
    table.emplace(std::move(word), std::move(pron));
  }
  if (!errors.empty()) return core::Error{errors};
  return table;
}

core::Result<PronunciationTable> load_pronunciations(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return core::Error{"pronunciations: " + text.error().message};
  return parse_pronunciations(text.value(), path);
}

}  // namespace talkface::platform::speech
