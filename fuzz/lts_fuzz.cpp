// LetterToSound::view on any bytes, searched in place as the app searches a mapped lts.bin (a
// corrupt one); when it accepts them, pronounce() runs on a few words, including long and odd
// ones, and gives valid phonemes: load reads only the header and small tables, so the search
// meets the damage itself. Then verify() reads it all.
#include <span>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "talkface/core/text/letter_to_sound.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using talkface::core::LetterToSound;
  auto r = LetterToSound::view(std::span(data, size), "fuzz.bin");
  if (!r) {
    TALKFACE_FUZZ_CHECK(!r.error().message.empty());
    return 0;
  }
  const std::string long_word(40, 'q');  // past the decoder's 32-letter fast path
  for (std::string_view w :
       {std::string_view("cat"), std::string_view("hello"), std::string_view("x"),
        std::string_view("don't"), std::string_view(""), std::string_view(long_word)}) {
    for (auto ph : r.value().pronounce(w))
      TALKFACE_FUZZ_CHECK(int(ph) < talkface::core::kPhonemeCount);
  }
  const talkface::core::Status v = r.value().verify();
  TALKFACE_FUZZ_CHECK(v.ok() || v.error().message.rfind("fuzz.bin: ", 0) == 0);
  return 0;
}
