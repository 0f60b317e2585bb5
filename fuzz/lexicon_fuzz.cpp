// Lexicon::view on any bytes, searched in place as the app searches a mapped lexicon.bin (a
// corrupt or truncated one); when it accepts them, every word can be looked up and every
// pronunciation read without leaving the buffer (load reads only the header, so lookups meet the
// damage themselves); then verify() reads it all.
#include <span>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "talkface/core/text/lexicon.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using talkface::core::Lexicon;
  auto r = Lexicon::view(std::span(data, size), "fuzz.bin");
  if (!r) {
    TALKFACE_FUZZ_CHECK(!r.error().message.empty());
    return 0;
  }
  const Lexicon& lex = r.value();
  // Words the seeds hold, and odd ones: lookups must stay inside the buffer whatever it says.
  for (const char* w : {"", "a", "hello", "HELLO", "zebra", "don't", "\xff", "zzzzzzzzzzzz"}) {
    for (const auto& p : lex.lookup(w)) {
      for (auto ph : p) TALKFACE_FUZZ_CHECK(int(ph) < talkface::core::kPhonemeCount);
    }
    (void)lex.first(w);
    (void)lex.contains(w);
  }
  const talkface::core::Status v = lex.verify();
  TALKFACE_FUZZ_CHECK(v.ok() || v.error().message.rfind("fuzz.bin: corrupt lexicon: ", 0) == 0);
  return 0;
}
