// platform::input::parse_input_script on any text: a script whose events are in time order and
// within kMaxScriptEvents (a burst flag for each, set only on typed keys), or an error naming
// the script.
#include <cmath>

#include "fuzz_support.hpp"
#include "input/script_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::platform::input;
  using talkface::platform::InputEvent;
  auto r = parse_input_script(talkface::fuzz::as_text(data, size), "fuzz.script");
  if (!r) {
    TALKFACE_FUZZ_CHECK(r.error().message.rfind("fuzz.script", 0) == 0);
    return 0;
  }
  const auto& s = r.value();
  TALKFACE_FUZZ_CHECK(s.events.size() <= kMaxScriptEvents);
  TALKFACE_FUZZ_CHECK(s.burst.size() == s.events.size());  // one flag an event
  double last = 0;
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const InputEvent& e = s.events[i];
    TALKFACE_FUZZ_CHECK(std::isfinite(e.time) && e.time >= 0);
    if (s.burst[i]) TALKFACE_FUZZ_CHECK(e.kind == InputEvent::Kind::Text || e.kind == InputEvent::Kind::Key);
    TALKFACE_FUZZ_CHECK(e.time >= last);
    last = e.time;
    if (s.end) TALKFACE_FUZZ_CHECK(e.time <= *s.end);  // nothing happens after `end`
  }
  return 0;
}
