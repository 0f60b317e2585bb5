#include "service/service_notifier.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace talkface::platform::service {
namespace {

// NOTIFY_SOCKET as an address: a path ("/run/systemd/notify") or an abstract name ("@name").
// Returns the address length, 0 for a form this sender does not speak (vsock:...).
socklen_t notify_address(const std::string& socket, sockaddr_un& a) {
  a = sockaddr_un{};
  a.sun_family = AF_UNIX;
  if (socket.empty() || (socket[0] != '/' && socket[0] != '@') || socket.size() >= sizeof a.sun_path) return 0;
  std::memcpy(a.sun_path, socket.data(), socket.size());
  if (socket[0] == '@') a.sun_path[0] = '\0';
  return socklen_t(offsetof(sockaddr_un, sun_path) + socket.size() + (socket[0] == '/' ? 1 : 0));
}

}  // namespace

ServiceNotifier::ServiceNotifier(LogFn log, std::string socket, double watchdog_s)
    : log_(std::move(log)), socket_(std::move(socket)), active_(!socket_.empty()), watchdog_s_(watchdog_s) {}

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

ServiceNotifier::ServiceNotifier(ServiceNotifier&& o) noexcept
    : log_(std::move(o.log_)), socket_(std::move(o.socket_)), active_(o.active_), readied_(o.readied_),
      watchdog_s_(o.watchdog_s_), last_ping_(o.last_ping_), pinged_(o.pinged_), pings_(o.pings_),
      failures_(o.failures_), fd_(std::exchange(o.fd_, -1)) {}

ServiceNotifier ServiceNotifier::from_environment(LogFn log) {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  std::uint64_t usec = 0;
  double watchdog_s = 0;
  // libsystemd reads WATCHDOG_USEC and WATCHDOG_PID (the watchdog may be a parent's).
  const int r = sd_watchdog_enabled(0, &usec);
  if (r > 0 && usec > 0) {
    watchdog_s = double(usec) * 1e-6;
  } else if (r < 0 && log) {
    // WATCHDOG_USEC or WATCHDOG_PID that do not parse: a broken unit, not a reason to stop.
    log(std::string("service: WATCHDOG_USEC/WATCHDOG_PID: cannot read: ") + std::strerror(-r) + "; no watchdog");
  }
  return ServiceNotifier(std::move(log), socket != nullptr ? socket : "", watchdog_s);
}

void ServiceNotifier::send(const std::string& message) {
  if (!active_) return;
  // Sent here rather than with sd_notify(), whose send blocks while the manager's queue is full
  // (a busy or stuck PID 1, 10 datagrams by default): that would stall the frame loop, which
  // matters more than the manager hearing every message. A message that finds the queue full
  // is dropped and counted; the next ping is a third of an interval away.
  sockaddr_un a;
  const socklen_t len = notify_address(socket_, a);
  int err = 0;
  if (len == 0) {
    err = EAFNOSUPPORT;
  } else {
    if (fd_ < 0) fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd_ < 0) {
      err = errno;
    } else if (::sendto(fd_, message.data(), message.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                        reinterpret_cast<const sockaddr*>(&a), len) < 0) {
      err = errno;
    }
  }
  if (err == 0) return;
  ++failures_;
  if (failures_ == 1 && log_) {
    const std::string why = err == EAGAIN ? "the manager's queue is full" : std::strerror(err);
    log_("service: NOTIFY_SOCKET=" + socket_ + ": cannot notify: " + why +
         " (said once; messages that cannot go are dropped and the kiosk runs on)");
  }
}

void ServiceNotifier::ready(std::string_view status) {
  std::string m = readied_ ? "" : "READY=1\n";
  m += "STATUS=";
  m += status;
  readied_ = true;
  send(m);
}

void ServiceNotifier::alive(double now) {
  if (!active_ || watchdog_s_ <= 0) return;
  if (pinged_ && now - last_ping_ < watchdog_s_ / 3) return;
  pinged_ = true;
  last_ping_ = now;
  ++pings_;
  send("WATCHDOG=1");
}

void ServiceNotifier::status(std::string_view status) {
  std::string m = "STATUS=";
  m += status;
  send(m);
}

void ServiceNotifier::stopping() { send("STOPPING=1"); }

}  // namespace talkface::platform::service
