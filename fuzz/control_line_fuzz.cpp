// The control socket's line protocol on any bytes: split by the LineReader as a socket would
// deliver them, each line parsed, every outcome a request or an error with a message, and every
// reply a single line of JSON.
#include "control/control_protocol.hpp"
#include "control/line_reader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace talkface::platform::control;
  ProtocolLimits limits;
  limits.max_line_bytes = 4096;  // small, so that over-long lines are reached too
  limits.max_say_bytes = 512;
  LineReader reader(limits.max_line_bytes);
  const std::string_view bytes = talkface::fuzz::as_text(data, size);
  auto one_line = [](const std::string& reply) {
    TALKFACE_FUZZ_CHECK(!reply.empty() && reply.back() == '\n');
    TALKFACE_FUZZ_CHECK(reply.find('\n') == reply.size() - 1);
    TALKFACE_FUZZ_CHECK(Json::accept(reply));
  };
  auto on_line = [&](std::string_view line) {
    TALKFACE_FUZZ_CHECK(line.size() <= limits.max_line_bytes);
    TALKFACE_FUZZ_CHECK(line.find('\n') == std::string_view::npos);
    auto r = parse_request(line, limits);
    if (auto* e = std::get_if<RequestError>(&r)) {
      TALKFACE_FUZZ_CHECK(!e->message.empty());
      one_line(reply_error(e->id, e->message));
      return;
    }
    const Request& q = std::get<Request>(r);
    TALKFACE_FUZZ_CHECK(q.text.size() <= limits.max_say_bytes);
    TALKFACE_FUZZ_CHECK(q.cmd != Command::Append || !q.utterance.empty());
    one_line(reply_ok(q.id, {{"text", q.text}}));
  };
  // The input in two pieces, split where its first byte says, as reads from a socket split.
  const std::size_t cut = size ? data[0] % (size + 1) : 0;
  reader.feed(bytes.substr(0, cut), on_line, [] {});
  reader.feed(bytes.substr(cut), on_line, [] {});
  TALKFACE_FUZZ_CHECK(reader.pending() <= limits.max_line_bytes);
  return 0;
}
