// talkface say | stop | events: the control socket's own client (docs/control.md).
//
//   talkface say [--control PATH] [--wait] [--interrupt] TEXT   (TEXT "-": stdin, line by line,
//                                                                 into one utterance)
//   talkface stop [--control PATH] [--keep-queue]
//   talkface events [--control PATH] [--viseme]
//
// PATH defaults to $TALKFACE_CONTROL, else the unit's /run/talkface/control.sock. A socket that
// cannot be reached exits 7 naming the path; a request the kiosk refuses exits 1 with its reason.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>

#include "commands.hpp"
#include "control/control_protocol.hpp"
#include "exit_codes.hpp"
#include "io/unique_fd.hpp"

#include <CLI/CLI.hpp>

namespace talkface::app {
namespace {

using Json = platform::control::Json;

constexpr const char* kDefaultControlPath = "/run/talkface/control.sock";

std::string default_path() {
  const char* env = std::getenv("TALKFACE_CONTROL");
  return env && *env ? env : kDefaultControlPath;
}

// A blocking connection that reads and writes whole lines.
class Connection {
 public:
  static std::optional<Connection> open(const std::string& path, const char* who) {
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    if (path.size() >= sizeof a.sun_path) {
      std::fprintf(stderr, "talkface %s: control socket %s: path too long\n", who, path.c_str());
      return std::nullopt;
    }
    std::memcpy(a.sun_path, path.data(), path.size());
    platform::UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (!fd || ::connect(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      const int e = errno;
      std::fprintf(stderr, "talkface %s: control socket %s: %s%s\n", who, path.c_str(),
                   std::strerror(e),
                   e == ENOENT || e == ECONNREFUSED ? " (is `talkface run --control PATH` running?)"
                   : e == EACCES                    ? " (is this user in group talkface?)"
                                                    : "");
      return std::nullopt;
    }
    return Connection(std::move(fd));
  }
  bool send(const Json& request) {
    const std::string line = request.dump() + "\n";
    for (std::size_t off = 0; off < line.size();) {
      const ssize_t n = ::send(fd_.get(), line.data() + off, line.size() - off, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      off += std::size_t(n);
    }
    return true;
  }
  /// The next line as JSON; nullopt when the kiosk closed the connection.
  std::optional<Json> next() {
    for (;;) {
      if (const auto nl = buf_.find('\n'); nl != std::string::npos) {
        std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        Json j = Json::parse(line, nullptr, false);
        if (!j.is_discarded()) return j;
        continue;
      }
      char chunk[4096];
      const ssize_t n = ::recv(fd_.get(), chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return std::nullopt;
      buf_.append(chunk, std::size_t(n));
    }
  }
  /// The reply to the last request (events before it are skipped, or printed with `echo`).
  std::optional<Json> reply(bool echo = false) {
    while (auto j = next()) {
      if (j->contains("ok")) return j;
      if (echo) std::printf("%s\n", j->dump().c_str());
    }
    return std::nullopt;
  }

 private:
  explicit Connection(platform::UniqueFd fd) : fd_(std::move(fd)) {}
  platform::UniqueFd fd_;
  std::string buf_;
};

int refused(const char* who, const std::optional<Json>& reply) {
  if (!reply) {
    std::fprintf(stderr, "talkface %s: the kiosk closed the connection\n", who);
    return kExitControl;
  }
  std::fprintf(stderr, "talkface %s: %s\n", who,
               reply->value("error", std::string("refused")).c_str());
  return kExitFailure;
}

// CLI11's parse: an exit code when the command line says to stop here (--help, or an error).
std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

bool ok(const std::optional<Json>& reply) { return reply && reply->value("ok", false); }

// Waits for the utterance's end: 0 when it was said to its end, 1 when cut or dropped.
int wait_for_end(Connection& c, const std::string& utterance) {
  while (auto j = c.next()) {
    if (j->value("event", "") != "utterance-end" || j->value("utterance", "") != utterance)
      continue;
    const std::string status = j->value("status", "");
    if (status == "done") return kExitOk;
    std::fprintf(stderr, "talkface say: utterance %s %s\n", utterance.c_str(), status.c_str());
    return kExitFailure;
  }
  std::fprintf(stderr, "talkface say: the kiosk closed the connection before the end\n");
  return kExitControl;
}

}  // namespace

int cmd_say(int argc, char** argv) {
  CLI::App app{"Say a text through a running kiosk's control socket", "talkface say"};
  std::string path = default_path(), text;
  bool wait = false, interrupt = false;
  app.add_option("--control", path, "The control socket")->capture_default_str();
  app.add_flag("--wait", wait, "Return once the text has been said (exit 1 if cut short)");
  app.add_flag("--interrupt", interrupt, "Cut what is being said and say this now");
  app.add_option("TEXT", text, "The text; - streams standard input, line by line")->required();
  if (const auto code = parse(app, argc, argv)) return *code;
  auto c = Connection::open(path, "say");
  if (!c) return kExitControl;
  const std::string name = "say-" + std::to_string(::getpid());
  if (text != "-") {
    if (!c->send({{"cmd", "say"}, {"id", name}, {"text", text}, {"interrupt", interrupt}}))
      return refused("say", std::nullopt);
    const auto r = c->reply();
    if (!ok(r)) return refused("say", r);
    return wait ? wait_for_end(*c, name) : kExitOk;
  }
  // stdin: each line appended as it comes, so speech starts at the first sentence's end
  if (interrupt) {
    if (!c->send({{"cmd", "stop"}, {"clear_queue", false}})) return refused("say", std::nullopt);
    if (const auto r = c->reply(); !ok(r)) return refused("say", r);
  }
  std::string line;
  while (std::getline(std::cin, line)) {
    if (!c->send({{"cmd", "append"}, {"utterance", name}, {"text", line + "\n"}}))
      return refused("say", std::nullopt);
    if (const auto r = c->reply(); !ok(r)) return refused("say", r);
  }
  if (!c->send({{"cmd", "append"}, {"utterance", name}, {"final", true}}))
    return refused("say", std::nullopt);
  if (const auto r = c->reply(); !ok(r)) return refused("say", r);
  return wait ? wait_for_end(*c, name) : kExitOk;
}

int cmd_stop(int argc, char** argv) {
  CLI::App app{"Stop what a running kiosk is saying (barge-in)", "talkface stop"};
  std::string path = default_path();
  bool keep = false;
  app.add_option("--control", path, "The control socket")->capture_default_str();
  app.add_flag("--keep-queue", keep, "Only the current utterance: the queued ones play on");
  if (const auto code = parse(app, argc, argv)) return *code;
  auto c = Connection::open(path, "stop");
  if (!c) return kExitControl;
  if (!c->send({{"cmd", "stop"}, {"clear_queue", !keep}})) return refused("stop", std::nullopt);
  const auto r = c->reply();
  return ok(r) ? kExitOk : refused("stop", r);
}

int cmd_events(int argc, char** argv) {
  CLI::App app{"Print a running kiosk's events as JSON lines until interrupted", "talkface events"};
  std::string path = default_path();
  bool viseme = false;
  app.add_option("--control", path, "The control socket")->capture_default_str();
  app.add_flag("--viseme", viseme, "Also the viseme events (every cue as it is seen)");
  if (const auto code = parse(app, argc, argv)) return *code;
  auto c = Connection::open(path, "events");
  if (!c) return kExitControl;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line as each event comes, into a pipe too
  if (viseme) {
    if (!c->send({{"cmd", "subscribe"}, {"viseme", true}})) return refused("events", std::nullopt);
    if (const auto r = c->reply(true); !ok(r)) return refused("events", r);
  }
  while (auto j = c->next()) std::printf("%s\n", j->dump().c_str());
  std::fprintf(stderr, "talkface events: the kiosk closed the connection\n");
  return kExitControl;
}

}  // namespace talkface::app
