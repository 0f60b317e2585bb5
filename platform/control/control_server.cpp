/// \file control_server.cpp
#include "control/control_server.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace talkface::platform::control {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

core::Result<sockaddr_un> address_of(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty()) return core::Error{"control socket: no path given"};
  if (path.size() >= sizeof(a.sun_path))
    return core::Error{"control socket " + path + ": path longer than " +
                       std::to_string(sizeof(a.sun_path) - 1) + " bytes"};
  std::memcpy(a.sun_path, path.data(), path.size());
  return a;
}

// A socket file already at the path: a kiosk that died leaves one (nobody answers: replaced);
// a live one answers (refused, rather than taking its clients away).
core::Status clear_stale(const std::string& path, const sockaddr_un& a) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return {};
  if (!S_ISSOCK(st.st_mode))
    return core::Error{"control socket " + path + ": exists and is not a socket"};
  UniqueFd probe(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (probe && ::connect(probe.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0)
    return core::Error{"control socket " + path + ": another process is listening on it"};
  if (::unlink(path.c_str()) != 0 && errno != ENOENT)
    return core::Error{"control socket " + path +
                       ": cannot remove the stale socket: " + errno_text(errno)};
  return {};
}

}  // namespace

core::Result<ControlServer> ControlServer::listen(ServerOptions options, LogFn log) {
  auto addr = address_of(options.path);
  if (!addr) return addr.error();
  if (auto st = clear_stale(options.path, addr.value()); !st) return st.error();
  UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd) return core::Error{"control socket " + options.path + ": socket: " + errno_text(errno)};
  const auto* sa = reinterpret_cast<const sockaddr*>(&addr.value());
  if (::bind(fd.get(), sa, sizeof(sockaddr_un)) != 0)
    return core::Error{"control socket " + options.path + ": bind: " + errno_text(errno)};
  // After bind, not by umask: the unit's UMask=0077 would make it 0600, owner only.
  if (::chmod(options.path.c_str(), 0660) != 0 || ::listen(fd.get(), 16) != 0) {
    const int e = errno;
    ::unlink(options.path.c_str());
    return core::Error{"control socket " + options.path + ": " + errno_text(e)};
  }
  return ControlServer(std::move(options), std::move(log), std::move(fd));
}

ControlServer::ControlServer(ServerOptions options, LogFn log, UniqueFd listener)
    : opt_(std::move(options)), log_(std::move(log)), listener_(std::move(listener)) {
  log_("control: listening on " + opt_.path + " (mode 0660, at most " +
       std::to_string(opt_.max_clients) + " clients)");
}

ControlServer::ControlServer(ControlServer&&) noexcept = default;
ControlServer& ControlServer::operator=(ControlServer&&) noexcept = default;

ControlServer::~ControlServer() {
  if (listener_) ::unlink(opt_.path.c_str());  // a moved-from server holds nothing
}

void ControlServer::accept_all() {
  for (;;) {
    UniqueFd fd(::accept4(listener_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
    if (!fd) return;  // EAGAIN: nobody else waiting (or a transient error: next frame)
    if (clients_.size() >= opt_.max_clients) {
      ++refused_;
      const std::string line =
          reply_error(nullptr, "too many clients: " + std::to_string(opt_.max_clients) +
                                   " are connected; try again when one has left");
      (void)::send(fd.get(), line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (refused_ == 1 || refused_ % 100 == 0)
        log_("control: connection refused: " + std::to_string(opt_.max_clients) +
             " clients already (" + std::to_string(refused_) + " refused so far)");
      continue;
    }
    Client c{next_id_++, std::move(fd), LineReader(opt_.limits.max_line_bytes), {}};
    ucred cred{};
    socklen_t len = sizeof cred;
    if (::getsockopt(c.fd.get(), SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
      c.pid = cred.pid;
      c.uid = cred.uid;
    }
    log_("control: client " + std::to_string(c.id) + " connected: uid " + std::to_string(c.uid) +
         " pid " + std::to_string(c.pid));
    clients_.push_back(std::move(c));
  }
}

void ControlServer::drop(Client& c, const std::string& why) {
  if (c.gone) return;
  c.gone = true;
  log_("control: client " + std::to_string(c.id) + " (pid " + std::to_string(c.pid) + ") " + why);
}

void ControlServer::queue(Client& c, std::string_view line) {
  if (c.gone) return;
  if (c.out.size() + line.size() > opt_.max_unread) {
    ++dropped_;
    drop(c, "dropped: " + std::to_string(c.out.size()) + " bytes of replies and events unread");
    return;
  }
  c.out.append(line);
  flush(c);
}

void ControlServer::flush(Client& c) {
  while (!c.out.empty() && !c.gone) {
    const ssize_t n = ::send(c.fd.get(), c.out.data(), c.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      c.out.erase(0, std::size_t(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) drop(c, "left: " + errno_text(errno));
      return;
    }
  }
}

bool ControlServer::read_from(Client& c, const LineFn& on_line,
                              std::chrono::steady_clock::time_point deadline) {
  // 4 KiB at a time (about a hundred short requests), the clock checked between: a flooding
  // client holds the frame loop for the poll's budget and one read at most.
  char buf[4096];
  for (int i = 0; i < 16 && !c.gone; ++i) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    const ssize_t n = ::recv(c.fd.get(), buf, sizeof buf, MSG_DONTWAIT);
    if (n == 0) {
      drop(c, "left");
      return true;
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) drop(c, "left: " + errno_text(errno));
      return true;
    }
    const ClientId id = c.id;
    c.reader.feed(
        std::string_view(buf, std::size_t(n)), [&](std::string_view line) { on_line(id, line); },
        [&] { queue(c, reply_error(nullptr, overlong_line_message(opt_.limits))); });
    if (std::size_t(n) < sizeof buf) return true;  // drained
  }
  return true;
}

void ControlServer::poll(const LineFn& on_line, const GoneFn& on_gone) {
  pfds_.clear();
  pfds_.push_back({listener_.get(), POLLIN, 0});
  for (const Client& c : clients_)
    pfds_.push_back({c.fd.get(), short(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
  const bool ready = ::poll(pfds_.data(), pfds_.size(), 0) > 0;
  // on_line may send() or broadcast(), which touch clients_ in place (no push_back until
  // accept_all below), so the references here stay valid.
  const auto deadline = std::chrono::steady_clock::now() + opt_.read_budget;
  bool in_time = true;
  const std::size_t n = clients_.size();
  for (std::size_t k = 0; ready && k < n; ++k) {
    const std::size_t i = (first_ + k) % n;
    const short re = pfds_[i + 1].revents;
    if (re & POLLOUT) flush(clients_[i]);
    if (in_time && (re & (POLLIN | POLLHUP | POLLERR)))
      in_time = read_from(clients_[i], on_line, deadline);
  }
  if (n > 0) first_ = (first_ + 1) % n;
  // Clients dropped since the last poll (by a send that found them stuck, too) go here.
  for (std::size_t i = 0; i < clients_.size();) {
    if (clients_[i].gone) {
      const ClientId id = clients_[i].id;
      clients_.erase(clients_.begin() + std::ptrdiff_t(i));
      on_gone(id);
    } else {
      ++i;
    }
  }
  if (ready && (pfds_[0].revents & POLLIN)) accept_all();
}

void ControlServer::send(ClientId client, std::string_view line) {
  for (Client& c : clients_)
    if (c.id == client) return queue(c, line);
}

void ControlServer::broadcast(std::string_view line, bool viseme_only) {
  for (Client& c : clients_)
    if (!viseme_only || c.viseme) queue(c, line);
}

void ControlServer::subscribe_visemes(ClientId client, bool on) {
  for (Client& c : clients_)
    if (c.id == client) c.viseme = on;
}

}  // namespace talkface::platform::control
