// platform::speech::parse_pronunciations on any text: a table or an error naming the file and
// line; every word of a table is lower-case letters and apostrophes, and the phones it gives
// Flite are its phonemes, in order, vowels with stress 0 or 1.
#include "fuzz_support.hpp"
#include "speech/flite_phones.hpp"
#include "speech/pronunciation_file.hpp"

namespace sp = talkface::platform::speech;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto r = sp::parse_pronunciations(talkface::fuzz::as_text(data, size), "fuzz.txt");
  if (!r) {
    TALKFACE_FUZZ_CHECK(r.error().message.rfind("fuzz.txt:", 0) == 0);
    return 0;
  }
  for (const auto& [word, pron] : r.value()) {
    TALKFACE_FUZZ_CHECK(!word.empty());
    for (char c : word) TALKFACE_FUZZ_CHECK((c >= 'a' && c <= 'z') || c == '\'');
    TALKFACE_FUZZ_CHECK(!pron.phonemes.empty() && pron.line >= 1);
    std::size_t k = 0, at = 0;
    const std::string& f = pron.flite_phones;
    while (at < f.size()) {
      std::size_t e = f.find(' ', at);
      if (e == std::string::npos) e = f.size();
      std::string_view ph(f.data() + at, e - at);
      const bool stress = ph.back() == '0' || ph.back() == '1';
      if (stress) ph.remove_suffix(1);
      const auto m = sp::map_flite_phone(ph);
      TALKFACE_FUZZ_CHECK(m && !m->rest && k < pron.phonemes.size() &&
                          m->phoneme == pron.phonemes[k]);
      TALKFACE_FUZZ_CHECK(stress == talkface::core::is_vowel(m->phoneme));
      ++k;
      at = e + 1;
    }
    TALKFACE_FUZZ_CHECK(k == pron.phonemes.size());
  }
  return 0;
}
