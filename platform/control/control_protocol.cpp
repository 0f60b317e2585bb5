/// \file control_protocol.cpp
#include "control/control_protocol.hpp"

#include <algorithm>
#include <initializer_list>

namespace talkface::platform::control {
namespace {

constexpr std::initializer_list<std::pair<const char*, Command>> kCommands = {
    {"hello", Command::Hello},        {"say", Command::Say},       {"append", Command::Append},
    {"stop", Command::Stop},          {"status", Command::Status}, {"set", Command::Set},
    {"subscribe", Command::Subscribe}};

// The fields each command takes, besides "cmd" and "id": anything else is refused, so that a
// misspelt "interupt" is heard of rather than silently ignored.
const std::initializer_list<const char*>& fields_of(Command c) {
  static const std::initializer_list<const char*> kNone = {};
  static const std::initializer_list<const char*> kSay = {"text", "interrupt"};
  static const std::initializer_list<const char*> kAppend = {"utterance", "text", "final"};
  static const std::initializer_list<const char*> kStop = {"clear_queue"};
  static const std::initializer_list<const char*> kSet = {"voice", "wpm", "volume", "captions"};
  static const std::initializer_list<const char*> kSubscribe = {"viseme"};
  switch (c) {
    case Command::Say: return kSay;
    case Command::Append: return kAppend;
    case Command::Stop: return kStop;
    case Command::Set: return kSet;
    case Command::Subscribe: return kSubscribe;
    case Command::Hello:
    case Command::Status: break;
  }
  return kNone;
}

std::string in_quotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

// Reads the fields of one request, the first problem kept as its error.
class Fields {
 public:
  Fields(const Json& obj, Command cmd)
      : obj_(obj), prefix_(std::string(command_name(cmd)) + ": ") {}
  const std::string& error() const { return error_; }

  template <class T>
  bool get(const char* name, T& out, bool required) {
    const auto it = obj_.find(name);
    if (it == obj_.end()) {
      if (required) fail("missing " + in_quotes(name));
      return false;
    }
    if constexpr (std::is_same_v<T, bool>) {
      if (!it->is_boolean()) return wrong(name, "a boolean", *it);
      out = it->template get<bool>();
    } else if constexpr (std::is_same_v<T, double>) {
      if (!it->is_number()) return wrong(name, "a number", *it);
      out = it->template get<double>();
    } else {
      if (!it->is_string()) return wrong(name, "a string", *it);
      out = it->template get<std::string>();
    }
    return true;
  }
  template <class T>
  void get(const char* name, std::optional<T>& out) {
    T v{};
    if (get(name, v, false)) out = v;
  }
  void range(const char* name, const std::optional<double>& v, double lo, double hi) {
    if (v && !(*v >= lo && *v <= hi))
      fail(in_quotes(name) + " must be between " + Json(lo).dump() + " and " + Json(hi).dump() +
           ", not " + Json(*v).dump());
  }
  void fail(std::string message) {
    if (error_.empty()) error_ = prefix_ + message;
  }

 private:
  bool wrong(const char* name, const char* want, const Json& got) {
    fail(in_quotes(name) + " must be " + want + ", not " + got.type_name());
    return false;
  }
  const Json& obj_;
  std::string prefix_, error_;
};

bool blank(std::string_view s) {
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; });
}

}  // namespace

const char* command_name(Command c) {
  for (const auto& [name, cmd] : kCommands)
    if (cmd == c) return name;
  return "?";
}

std::string id_text(const Json& id) {
  return id.is_string() ? id.get<std::string>() : id.is_null() ? std::string() : id.dump();
}

std::string overlong_line_message(const ProtocolLimits& limits) {
  return "line over the limit of " + std::to_string(limits.max_line_bytes) +
         " bytes; the rest of it was skipped";
}

std::variant<Request, RequestError> parse_request(std::string_view line,
                                                  const ProtocolLimits& limits) {
  Json obj;
  try {
    obj = Json::parse(line.begin(), line.end());
  } catch (const Json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (a socket line must
    // never end the kiosk: the fuzz target found it). nlohmann's text is
    // "[json.exception.parse_error.101] parse error at ...": keep the words.
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what.erase(0, p + 2);
    return RequestError{nullptr, "malformed JSON: " + what};
  }
  if (!obj.is_object())
    return RequestError{nullptr,
                        std::string("a request must be a JSON object, not ") + obj.type_name()};
  Request r;
  if (const auto id = obj.find("id"); id != obj.end()) {
    if (!id->is_string() && !id->is_number_integer())
      return RequestError{
          nullptr, std::string("\"id\" must be a string or an integer, not ") + id->type_name()};
    r.id = *id;
  }
  const auto cmd = obj.find("cmd");
  if (cmd == obj.end()) return RequestError{r.id, "missing \"cmd\""};
  if (!cmd->is_string())
    return RequestError{r.id, std::string("\"cmd\" must be a string, not ") + cmd->type_name()};
  const auto name = cmd->get<std::string>();
  const auto known = std::find_if(kCommands.begin(), kCommands.end(),
                                  [&](const auto& c) { return name == c.first; });
  if (known == kCommands.end())
    return RequestError{r.id, "unknown command " + in_quotes(name) +
                                  " (commands: hello, say, append, stop, status, set, subscribe)"};
  r.cmd = known->second;

  Fields f(obj, r.cmd);
  for (auto field = obj.begin(); field != obj.end(); ++field) {
    const std::string& key = field.key();  // not a structured binding: clang 14 cannot capture one
    const auto& allowed = fields_of(r.cmd);
    if (key != "cmd" && key != "id" &&
        std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }))
      f.fail("unknown field " + in_quotes(key));
  }
  switch (r.cmd) {
    case Command::Say:
      if (f.get("text", r.text, true) && blank(r.text)) f.fail("\"text\" has nothing to say");
      f.get("interrupt", r.interrupt, false);
      break;
    case Command::Append: {
      const auto u = obj.find("utterance");
      if (u == obj.end())
        f.fail("missing \"utterance\"");
      else if (!u->is_string() && !u->is_number_integer())
        f.fail(std::string("\"utterance\" must be a string or an integer, not ") + u->type_name());
      else if ((r.utterance = id_text(*u)).empty())
        f.fail("\"utterance\" must not be empty");
      f.get("text", r.text, false);
      f.get("final", r.final_text, false);
      break;
    }
    case Command::Stop: f.get("clear_queue", r.clear_queue, false); break;
    case Command::Set:
      f.get("voice", r.voice);
      f.get("wpm", r.wpm);
      f.get("volume", r.volume);
      f.get("captions", r.captions);
      f.range("wpm", r.wpm, 60, 400);
      f.range("volume", r.volume, 0, 100);
      if (!r.voice && !r.wpm && !r.volume && !r.captions && f.error().empty())
        f.fail("nothing to set (settings: voice, wpm, volume, captions)");
      break;
    case Command::Subscribe: {
      bool v = false;
      if (f.get("viseme", v, true)) r.viseme = v;
      break;
    }
    case Command::Hello:
    case Command::Status: break;
  }
  if ((r.cmd == Command::Say || r.cmd == Command::Append) && r.text.size() > limits.max_say_bytes)
    f.fail("\"text\" of " + std::to_string(r.text.size()) + " bytes is over the limit of " +
           std::to_string(limits.max_say_bytes) + " bytes");
  if (!f.error().empty()) return RequestError{r.id, f.error()};
  return r;
}

namespace {
std::string line_of(const Json& j) {
  // Text from the kiosk's own UTF-8 (typed or parsed) is valid; replace rather than throw if
  // a byte is not.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}
}  // namespace

std::string reply_ok(const Json& id, Json fields) {
  Json j = Json::object();
  if (!id.is_null()) j["id"] = id;
  j["ok"] = true;
  if (fields.is_object()) j.update(fields);
  return line_of(j);
}

std::string reply_error(const Json& id, std::string_view message) {
  Json j = Json::object();
  if (!id.is_null()) j["id"] = id;
  j["ok"] = false;
  j["error"] = message;
  return line_of(j);
}

std::string event_line(std::string_view name, Json fields) {
  Json j = Json::object();
  j["event"] = name;
  if (fields.is_object()) j.update(fields);
  return line_of(j);
}

}  // namespace talkface::platform::control
