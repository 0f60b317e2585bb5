#pragma once
// A stand-in for systemd's notification socket: a bound AF_UNIX datagram socket in a scratch
// folder, and every message sent to it (sd_notify's protocol: one datagram a message).
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace talkface::testing {

class FakeServiceManager {
 public:
  /// A socket file in a scratch folder, or with `abstract` a name in the abstract namespace
  /// (path() is then "@name", as NOTIFY_SOCKET spells it).
  explicit FakeServiceManager(const std::string& tag, bool abstract = false) {
    const std::string name = "talkface_notify_" + tag + "_" + std::to_string(::getpid());
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(dir_);
    path_ = abstract ? "@" + name : (dir_ / "notify").string();
    if (!abstract) std::filesystem::remove(path_);
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    path_.copy(a.sun_path, sizeof a.sun_path - 1);
    socklen_t len = sizeof a;
    if (abstract) {
      a.sun_path[0] = '\0';
      len = socklen_t(offsetof(sockaddr_un, sun_path) + path_.size());
    }
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), len), 0) << path_;
  }
  ~FakeServiceManager() {
    ::close(fd_);
    std::filesystem::remove_all(dir_);
  }
  FakeServiceManager(const FakeServiceManager&) = delete;
  FakeServiceManager& operator=(const FakeServiceManager&) = delete;

  /// The socket's path, for NOTIFY_SOCKET.
  const std::string& path() const { return path_; }

  /// Every message waiting now, oldest first.
  std::vector<std::string> received() {
    std::vector<std::string> out;
    char buf[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n < 0) break;
      out.emplace_back(buf, std::size_t(n));
    }
    return out;
  }

 private:
  std::filesystem::path dir_;
  std::string path_;
  int fd_ = -1;
};

}  // namespace talkface::testing
