// platform::speech::map_flite_phone on any phone names (the input split at spaces, as Flite's
// phone strings are): a name maps exactly when it is in Flite's own US English phone set, a
// mapped phoneme's Flite name maps back to it, and a pronunciation written for Flite maps back
// phone by phone.
#include <algorithm>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "speech/flite_phones.hpp"

namespace sp = talkface::platform::speech;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> set = sp::flite_phone_set();
  const std::string_view text = talkface::fuzz::as_text(data, size);
  std::vector<talkface::core::Phoneme> said;
  std::size_t i = 0;
  while (i <= text.size()) {
    std::size_t j = text.find(' ', i);
    if (j == std::string_view::npos) j = text.size();
    const std::string_view name = text.substr(i, j - i);
    i = j + 1;
    const auto m = sp::map_flite_phone(name);
    const bool in_set = std::find(set.begin(), set.end(), name) != set.end();
    TALKFACE_FUZZ_CHECK(bool(m) == in_set);
    if (!m || m->rest) continue;
    const auto back = sp::map_flite_phone(sp::flite_phone(m->phoneme));
    TALKFACE_FUZZ_CHECK(back && !back->rest && back->phoneme == m->phoneme);
    said.push_back(m->phoneme);
  }
  // Written for Flite with stress and read back without it: the same phonemes.
  const std::string pron =
      sp::flite_pronunciation(said, said.empty() ? -1 : int(size % said.size()));
  std::size_t k = 0, at = 0;
  while (at < pron.size()) {
    std::size_t e = pron.find(' ', at);
    if (e == std::string::npos) e = pron.size();
    std::string_view ph(pron.data() + at, e - at);
    if (ph.back() == '0' || ph.back() == '1') ph.remove_suffix(1);
    const auto m = sp::map_flite_phone(ph);
    TALKFACE_FUZZ_CHECK(m && !m->rest && k < said.size() && m->phoneme == said[k]);
    ++k;
    at = e + 1;
  }
  TALKFACE_FUZZ_CHECK(k == said.size());
  return 0;
}
