#pragma once
/// \file control_protocol.hpp
/// The control socket's line protocol (docs/control.md): UTF-8 JSON, one object a line, both
/// ways. Pure: a line in, a typed request or an error message out; replies and events out as
/// lines. No I/O, no kiosk: the server (control_server.hpp) moves the lines, firmware_app acts
/// on the requests.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

namespace talkface::platform::control {

/// Ordered, so that lines read as written: "id" and "ok" first.
using Json = nlohmann::ordered_json;

/// The protocol's version, said by `hello`.
inline constexpr int kProtocolVersion = 1;

struct ProtocolLimits {
  std::size_t max_line_bytes = 64 * 1024;  ///< a longer line is refused, the rest skipped
  std::size_t max_say_bytes = 16 * 1024;   ///< the longest say (or appended text, in all)
};

enum class Command { Hello, Say, Append, Stop, Status, Set, Subscribe };
/// "hello", "say", ...: as the protocol spells them.
const char* command_name(Command c);

/// One request as parsed. Only the fields of its command are set.
struct Request {
  Command cmd = Command::Hello;
  Json id;  ///< the request's "id" as sent (a string or an integer), null when absent
  // say, append
  std::string text;
  bool interrupt = false;  ///< say: end the current utterance and start this one now
  // append
  std::string utterance;    ///< the streamed utterance's name (an integer is taken as its digits)
  bool final_text = false;  ///< append: the utterance ends with this text
  // stop
  bool clear_queue = true;  ///< stop: queued utterances end as dropped
  // set
  std::optional<std::string> voice;
  std::optional<double> wpm;
  std::optional<double> volume;  ///< 0..100, as [speech] volume
  std::optional<bool> captions;
  // subscribe
  std::optional<bool> viseme;
};

/// A line that cannot be taken: the message to reply with, and the id when one was readable.
struct RequestError {
  Json id;
  std::string message;
};

/// Parses one line (without its newline). Every way a line can be refused has its own message:
/// malformed JSON, not an object, no or a non-string "cmd", an unknown command, an unknown
/// field, a field of the wrong type or out of range, a say over the limit.
std::variant<Request, RequestError> parse_request(std::string_view line,
                                                  const ProtocolLimits& limits);

/// The message for a line over limits.max_line_bytes (no id can be read from it).
std::string overlong_line_message(const ProtocolLimits& limits);

/// `{"id": …, "ok": true, …fields}` and a newline; no "id" when `id` is null. `fields` must be
/// an object (or null).
std::string reply_ok(const Json& id, Json fields = Json::object());
/// `{"id": …, "ok": false, "error": message}` and a newline.
std::string reply_error(const Json& id, std::string_view message);
/// `{"event": name, …fields}` and a newline.
std::string event_line(std::string_view name, Json fields = Json::object());
/// An utterance's name from a request id: a string as it is, an integer in decimal.
std::string id_text(const Json& id);

}  // namespace talkface::platform::control
