// The control socket's line protocol: a table of requests that parse, a table of protocol
// errors (each its own message), replies and events as lines, and the line reader's splitting
// and over-long lines.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "control/control_protocol.hpp"
#include "control/line_reader.hpp"

namespace talkface::platform::control {
namespace {

const ProtocolLimits kLimits{};

Request parsed(const std::string& line) {
  auto r = parse_request(line, kLimits);
  if (auto* e = std::get_if<RequestError>(&r)) ADD_FAILURE() << line << ": " << e->message;
  return std::holds_alternative<Request>(r) ? std::get<Request>(r) : Request{};
}

TEST(ControlProtocol, RequestsParseWithTheirFields) {
  Request say = parsed(R"({"cmd":"say","text":"Hello there.","id":7,"interrupt":true})");
  EXPECT_EQ(say.cmd, Command::Say);
  EXPECT_EQ(say.text, "Hello there.");
  EXPECT_TRUE(say.interrupt);
  EXPECT_EQ(say.id, Json(7));
  EXPECT_EQ(id_text(say.id), "7");

  Request app = parsed(R"({"cmd":"append","utterance":"a1","text":"Hel","final":true})");
  EXPECT_EQ(app.cmd, Command::Append);
  EXPECT_EQ(app.utterance, "a1");
  EXPECT_EQ(app.text, "Hel");
  EXPECT_TRUE(app.final_text);
  EXPECT_EQ(parsed(R"({"cmd":"append","utterance":12})").utterance, "12");

  EXPECT_TRUE(parsed(R"({"cmd":"stop"})").clear_queue);
  EXPECT_FALSE(parsed(R"({"cmd":"stop","clear_queue":false})").clear_queue);

  Request set = parsed(R"({"cmd":"set","wpm":200,"captions":false,"volume":50,"voice":"kal"})");
  EXPECT_EQ(set.wpm, 200.0);
  EXPECT_EQ(set.captions, false);
  EXPECT_EQ(set.volume, 50.0);
  EXPECT_EQ(set.voice, "kal");

  EXPECT_EQ(parsed(R"({"cmd":"subscribe","viseme":true})").viseme, true);
  EXPECT_EQ(parsed(R"({"cmd":"hello","id":"h"})").id, Json("h"));
  EXPECT_EQ(parsed(R"( {"cmd":"status"} )").cmd, Command::Status);
  EXPECT_TRUE(parsed(R"({"cmd":"status"})").id.is_null());
}

struct ErrorCase {
  const char* what;
  std::string line;
  const char* message;  // the whole reply text
  bool has_id;          // the request's id is echoed
};

std::vector<ErrorCase> error_cases() {
  return {
      {"malformed JSON", R"({"cmd":"say",)",
       "malformed JSON: parse error at line 1, column 14: syntax error while parsing object key "
       "- unexpected end of input; expected string literal",
       false},
      {"invalid UTF-8", "{\"cmd\":\"say\",\"text\":\"\xff\"}",
       "malformed JSON: parse error at line 1, column 22: syntax error while parsing value - "
       "invalid string: ill-formed UTF-8 byte; last read: '\"\xff'",
       false},
      {"a number too large", R"({"cmd":"set","wpm":1e400})",
       "malformed JSON: number overflow parsing '1e400'", false},
      {"not an object", R"(["say"])", "a request must be a JSON object, not array", false},
      {"id of the wrong type", R"({"cmd":"say","id":[1]})",
       "\"id\" must be a string or an integer, not array", false},
      {"no cmd", R"({"id":1,"text":"hi"})", "missing \"cmd\"", true},
      {"cmd of the wrong type", R"({"id":1,"cmd":5})", "\"cmd\" must be a string, not number",
       true},
      {"unknown command", R"({"id":1,"cmd":"shout"})",
       "unknown command \"shout\" (commands: hello, say, append, stop, status, set, subscribe)",
       true},
      {"unknown field", R"({"id":1,"cmd":"say","text":"hi","interupt":true})",
       "say: unknown field \"interupt\"", true},
      {"say without text", R"({"id":1,"cmd":"say"})", "say: missing \"text\"", true},
      {"say text of the wrong type", R"({"id":1,"cmd":"say","text":42})",
       "say: \"text\" must be a string, not number", true},
      {"say with nothing to say", R"({"id":1,"cmd":"say","text":"  \n "})",
       "say: \"text\" has nothing to say", true},
      {"interrupt of the wrong type", R"({"id":1,"cmd":"say","text":"hi","interrupt":"yes"})",
       "say: \"interrupt\" must be a boolean, not string", true},
      {"over-long say", R"({"id":1,"cmd":"say","text":")" + std::string(16385, 'a') + "\"}",
       "say: \"text\" of 16385 bytes is over the limit of 16384 bytes", true},
      {"append without utterance", R"({"id":1,"cmd":"append","text":"hi"})",
       "append: missing \"utterance\"", true},
      {"append utterance of the wrong type", R"({"id":1,"cmd":"append","utterance":true})",
       "append: \"utterance\" must be a string or an integer, not boolean", true},
      {"append to an empty name", R"({"id":1,"cmd":"append","utterance":""})",
       "append: \"utterance\" must not be empty", true},
      {"append final of the wrong type", R"({"id":1,"cmd":"append","utterance":"u","final":1})",
       "append: \"final\" must be a boolean, not number", true},
      {"stop clear_queue of the wrong type", R"({"id":1,"cmd":"stop","clear_queue":null})",
       "stop: \"clear_queue\" must be a boolean, not null", true},
      {"set nothing", R"({"id":1,"cmd":"set"})",
       "set: nothing to set (settings: voice, wpm, volume, captions)", true},
      {"set wpm of the wrong type", R"({"id":1,"cmd":"set","wpm":"fast"})",
       "set: \"wpm\" must be a number, not string", true},
      {"set wpm out of range", R"({"id":1,"cmd":"set","wpm":1000})",
       "set: \"wpm\" must be between 60.0 and 400.0, not 1000.0", true},
      {"set volume below range", R"({"id":1,"cmd":"set","volume":-0.5})",
       "set: \"volume\" must be between 0.0 and 100.0, not -0.5", true},
      {"set volume above range", R"({"id":1,"cmd":"set","volume":101})",
       "set: \"volume\" must be between 0.0 and 100.0, not 101.0", true},
      {"set volume of the wrong type", R"({"id":1,"cmd":"set","volume":"loud"})",
       "set: \"volume\" must be a number, not string", true},
      {"set voice of the wrong type", R"({"id":1,"cmd":"set","voice":16})",
       "set: \"voice\" must be a string, not number", true},
      {"set captions of the wrong type", R"({"id":1,"cmd":"set","captions":"off"})",
       "set: \"captions\" must be a boolean, not string", true},
      {"subscribe without viseme", R"({"id":1,"cmd":"subscribe"})", "subscribe: missing \"viseme\"",
       true},
      {"hello with a field", R"({"id":1,"cmd":"hello","version":2})",
       "hello: unknown field \"version\"", true},
  };
}

TEST(ControlProtocol, EveryErrorHasItsOwnMessage) {
  std::set<std::string> seen;
  for (const ErrorCase& c : error_cases()) {
    SCOPED_TRACE(c.what);
    auto r = parse_request(c.line, kLimits);
    ASSERT_TRUE(std::holds_alternative<RequestError>(r));
    const RequestError& e = std::get<RequestError>(r);
    EXPECT_EQ(e.message, c.message);
    EXPECT_EQ(e.id.is_null(), !c.has_id);
    if (c.has_id) {
      EXPECT_EQ(e.id, Json(1));
    }
    EXPECT_TRUE(seen.insert(e.message).second) << "the same message twice: " << e.message;
  }
  EXPECT_TRUE(seen.insert(overlong_line_message(kLimits)).second);
  EXPECT_EQ(overlong_line_message(kLimits),
            "line over the limit of 65536 bytes; the rest of it was skipped");
}

TEST(ControlProtocol, TheSayLimitIsConfigurable) {
  ProtocolLimits small;
  small.max_say_bytes = 4;
  EXPECT_TRUE(
      std::holds_alternative<Request>(parse_request(R"({"cmd":"say","text":"four"})", small)));
  auto r = parse_request(R"({"cmd":"append","utterance":"u","text":"fives"})", small);
  ASSERT_TRUE(std::holds_alternative<RequestError>(r));
  EXPECT_EQ(std::get<RequestError>(r).message,
            "append: \"text\" of 5 bytes is over the limit of 4 bytes");
}

TEST(ControlProtocol, RepliesAndEventsAreOneLineEach) {
  EXPECT_EQ(reply_ok(Json(3), {{"utterance", "3"}}),
            "{\"id\":3,\"ok\":true,\"utterance\":\"3\"}\n");
  EXPECT_EQ(reply_ok(nullptr), "{\"ok\":true}\n");
  EXPECT_EQ(reply_error(Json("x"), "no"), "{\"id\":\"x\",\"ok\":false,\"error\":\"no\"}\n");
  EXPECT_EQ(event_line("utterance-end", {{"utterance", "u1"}, {"status", "done"}}),
            "{\"event\":\"utterance-end\",\"utterance\":\"u1\",\"status\":\"done\"}\n");
  EXPECT_EQ(event_line("typed", {{"text", "a\nb"}}), "{\"event\":\"typed\",\"text\":\"a\\nb\"}\n");
}

struct Collected {
  std::vector<std::string> lines;
  int overlong = 0;
};

void feed(LineReader& r, std::string_view bytes, Collected& c) {
  r.feed(
      bytes, [&](std::string_view l) { c.lines.emplace_back(l); }, [&] { ++c.overlong; });
}

TEST(LineReader, SplitsLinesOverAnyChunking) {
  const std::string text = "{\"a\":1}\r\n\n{\"b\":2}\n{\"c\"";
  for (std::size_t step = 1; step <= text.size(); ++step) {
    LineReader r(64);
    Collected c;
    for (std::size_t i = 0; i < text.size(); i += step) feed(r, text.substr(i, step), c);
    EXPECT_EQ(c.lines, (std::vector<std::string>{"{\"a\":1}", "{\"b\":2}"})) << step;
    EXPECT_EQ(r.pending(), 4u);
    EXPECT_EQ(c.overlong, 0);
  }
}

TEST(LineReader, AnOverlongLineIsSaidOnceAndItsRestSkipped) {
  LineReader r(8);
  Collected c;
  feed(r, "12345678\n", c);  // exactly the limit: taken
  feed(r, "123456", c);
  feed(r, "789", c);  // past the limit: said now, before its newline
  EXPECT_EQ(c.overlong, 1);
  feed(r, std::string(100, 'x'), c);
  feed(r, "yy\nnext\n", c);
  EXPECT_EQ(c.overlong, 1);
  EXPECT_EQ(c.lines, (std::vector<std::string>{"12345678", "next"}));
  feed(r, std::string(20, 'z') + "\nok\n", c);  // over-long and ended in one chunk
  EXPECT_EQ(c.overlong, 2);
  EXPECT_EQ(c.lines.back(), "ok");
  EXPECT_EQ(r.pending(), 0u);
}

}  // namespace
}  // namespace talkface::platform::control
