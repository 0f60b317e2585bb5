// app::parse_config (INI through inih) on any text: a config or an error naming the file.
#include "app_config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = talkface::app::parse_config(talkface::fuzz::as_text(data, size), "fuzz.conf");
  if (!r) {
    TALKFACE_FUZZ_CHECK(r.error().message.find("fuzz.conf") != std::string::npos);
    return 0;
  }
  const auto& c = r.value();
  TALKFACE_FUZZ_CHECK(c.blink_min_s <= c.blink_max_s);
  return 0;
}
