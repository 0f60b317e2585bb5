// platform::input::parse_input_script on any text: a script whose events are in time order and
// within kMaxScriptEvents, or an error naming the script.
#include <cmath>

#include "fuzz_support.hpp"
#include "input/script_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::platform::input;
  auto r = parse_input_script(talkface::fuzz::as_text(data, size), "fuzz.script");
  if (!r) {
    TALKFACE_FUZZ_CHECK(r.error().message.rfind("fuzz.script", 0) == 0);
    return 0;
  }
  const auto& s = r.value();
  TALKFACE_FUZZ_CHECK(s.events.size() <= kMaxScriptEvents);
  double last = 0;
  for (const auto& e : s.events) {
    TALKFACE_FUZZ_CHECK(std::isfinite(e.time) && e.time >= 0);
    TALKFACE_FUZZ_CHECK(e.time >= last);
    last = e.time;
    if (s.end) TALKFACE_FUZZ_CHECK(e.time <= *s.end);  // nothing happens after `end`
  }
  return 0;
}
