// The control socket server on a real Unix socket in a temporary folder: mode 0660, lines to
// the handler and replies back, the 17th client refused with a reason, an over-long line
// answered and skipped, a client that reads nothing dropped at the unread limit, a stale socket
// replaced and a live one refused, and no descriptor left open.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "control/control_server.hpp"
#include "io/unique_fd.hpp"

namespace talkface::platform::control {
namespace {

namespace fs = std::filesystem;

std::size_t open_fds() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

class ControlServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/talkface-control-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/control.sock";
  }
  void TearDown() override { fs::remove_all(dir_); }

  ControlServer listen(ServerOptions o = {}) {
    o.path = path_;
    auto s = ControlServer::listen(o, [this](const std::string& l) { log_.push_back(l); });
    if (!s) ADD_FAILURE() << s.error().message;
    return std::move(s.value());
  }
  UniqueFd connect() {
    UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    EXPECT_EQ(::connect(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << path_;
    return fd;
  }
  // Polls the server until `done` or 2 s, the handler echoing each line back as a reply.
  template <class Done>
  void pump(ControlServer& s, Done done) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!done() && std::chrono::steady_clock::now() < until) {
      s.poll(
          [&](ClientId c, std::string_view line) {
            lines_.emplace_back(line);
            s.send(c, reply_ok(nullptr, {{"echo", std::string(line)}}));
          },
          [&](ClientId c) { gone_.push_back(c); });
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  static std::string read_some(int fd) {
    char buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, std::size_t(n)) : std::string();
  }
  static void write_all(int fd, const std::string& s) {
    ASSERT_EQ(::send(fd, s.data(), s.size(), MSG_NOSIGNAL), ssize_t(s.size()));
  }

  std::string dir_, path_;
  std::vector<std::string> log_, lines_;
  std::vector<ClientId> gone_;
};

TEST_F(ControlServerTest, SocketIsMode0660AndLinesComeAndRepliesGo) {
  const mode_t old = ::umask(077);  // as the unit's UMask=0077
  ControlServer s = listen();
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::lstat(path_.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0660u);

  UniqueFd c = connect();
  write_all(c.get(), "{\"cmd\":\"status\"}\n{\"cmd\":");
  pump(s, [&] { return lines_.size() == 1; });
  write_all(c.get(), "\"hello\"}\n");
  pump(s, [&] { return lines_.size() == 2; });
  EXPECT_EQ(lines_, (std::vector<std::string>{"{\"cmd\":\"status\"}", "{\"cmd\":\"hello\"}"}));
  std::string got;
  while (std::count(got.begin(), got.end(), '\n') < 2) got += read_some(c.get());
  EXPECT_EQ(got,
            "{\"ok\":true,\"echo\":\"{\\\"cmd\\\":\\\"status\\\"}\"}\n"
            "{\"ok\":true,\"echo\":\"{\\\"cmd\\\":\\\"hello\\\"}\"}\n");
  ASSERT_FALSE(log_.empty());
  EXPECT_NE(log_.back().find("connected: uid " + std::to_string(::getuid()) + " pid " +
                             std::to_string(::getpid())),
            std::string::npos)
      << log_.back();
}

TEST_F(ControlServerTest, TheSeventeenthClientIsRefusedWithAReason) {
  ControlServer s = listen();
  std::vector<UniqueFd> clients;
  for (int i = 0; i < 16; ++i) {  // one at a time: a full backlog would block connect()
    clients.push_back(connect());
    pump(s, [&] { return s.client_count() == std::size_t(i + 1); });
  }
  ASSERT_EQ(s.client_count(), 16u);
  UniqueFd extra = connect();
  pump(s, [&] { return s.refused() == 1; });
  EXPECT_EQ(read_some(extra.get()),
            "{\"ok\":false,\"error\":\"too many clients: 16 are connected; try again when one "
            "has left\"}\n");
  EXPECT_EQ(read_some(extra.get()), "");  // closed by the server
  clients.pop_back();                     // one leaves: room again
  pump(s, [&] { return gone_.size() == 1; });
  UniqueFd again = connect();
  pump(s, [&] { return s.client_count() == 16; });
  EXPECT_EQ(s.client_count(), 16u);
  EXPECT_EQ(s.refused(), 1u);
}

TEST_F(ControlServerTest, AnOverlongLineIsAnsweredAndTheConnectionStays) {
  ServerOptions o;
  o.limits.max_line_bytes = 1000;
  ControlServer s = listen(o);
  UniqueFd c = connect();
  write_all(c.get(), std::string(5000, 'x'));
  write_all(c.get(), "tail of it\n{\"cmd\":\"status\"}\n");
  pump(s, [&] { return lines_.size() == 1; });
  EXPECT_EQ(lines_, (std::vector<std::string>{"{\"cmd\":\"status\"}"}));
  std::string got;
  while (std::count(got.begin(), got.end(), '\n') < 2) got += read_some(c.get());
  EXPECT_EQ(got.substr(0, got.find('\n') + 1),
            "{\"ok\":false,\"error\":\"line over the limit of 1000 bytes; the rest of it was "
            "skipped\"}\n");
}

TEST_F(ControlServerTest, AClientThatReadsNothingIsDroppedAtTheUnreadLimit) {
  ServerOptions o;
  o.max_unread = 64 * 1024;
  ControlServer s = listen(o);
  UniqueFd reader = connect(), sleeper = connect();
  pump(s, [&] { return s.client_count() == 2; });
  const std::string event = event_line("word", {{"word", std::string(1000, 'w')}});
  // The kernel's socket buffers take some; past them the server holds at most max_unread.
  for (int i = 0; i < 2000 && s.dropped() == 0; ++i) {
    s.broadcast(event);
    (void)read_some(reader.get());  // this one keeps up
  }
  EXPECT_EQ(s.dropped(), 1u);
  pump(s, [&] { return gone_.size() == 1; });
  EXPECT_EQ(s.client_count(), 1u);
  EXPECT_NE(log_.back().find("dropped: "), std::string::npos) << log_.back();
  EXPECT_NE(log_.back().find("bytes of replies and events unread"), std::string::npos);
}

TEST_F(ControlServerTest, AStaleSocketIsReplacedAndALiveOneRefused) {
  {
    UniqueFd stale(::socket(AF_UNIX, SOCK_STREAM, 0));
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    ASSERT_EQ(::bind(stale.get(), reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  }  // closed without unlink: what a killed kiosk leaves
  ControlServer s = listen();
  ServerOptions o;
  o.path = path_;
  auto second = ControlServer::listen(o, [](const std::string&) {});
  ASSERT_FALSE(second);
  EXPECT_EQ(second.error().message,
            "control socket " + path_ + ": another process is listening on it");
  std::FILE* f = std::fopen((dir_ + "/plain").c_str(), "w");
  std::fclose(f);
  o.path = dir_ + "/plain";
  auto plain = ControlServer::listen(o, [](const std::string&) {});
  ASSERT_FALSE(plain);
  EXPECT_EQ(plain.error().message, "control socket " + o.path + ": exists and is not a socket");
  o.path = dir_ + "/" + std::string(120, 'p');
  auto longer = ControlServer::listen(o, [](const std::string&) {});
  ASSERT_FALSE(longer);
  EXPECT_NE(longer.error().message.find("path longer than 107 bytes"), std::string::npos);
}

TEST_F(ControlServerTest, NoDescriptorLeftAfterClientsComeAndGoAndTheServerCloses) {
  const std::size_t before = open_fds();
  {
    ControlServer s = listen();
    for (int round = 0; round < 5; ++round) {
      std::vector<UniqueFd> cs;
      for (int i = 0; i < 20; ++i) {  // 4 over the limit each round, refused
        cs.push_back(connect());
        pump(s, [&] { return s.client_count() + s.refused() == std::size_t(i + 1 + 4 * round); });
      }
      for (auto& c : cs) (void)::send(c.get(), "{\"cmd\":\"status\"}\n", 17, MSG_NOSIGNAL);
      cs.clear();
      pump(s, [&] { return s.client_count() == 0; });
    }
    EXPECT_EQ(s.refused(), 20u);
    EXPECT_EQ(gone_.size(), 80u);
  }
  EXPECT_FALSE(fs::exists(path_));  // removed on the way out
  EXPECT_EQ(open_fds(), before);
}

}  // namespace
}  // namespace talkface::platform::control
