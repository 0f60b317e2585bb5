#include "service/service_notifier.hpp"

#include <systemd/sd-daemon.h>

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
  if (socket.empty() || (socket[0] != '/' && socket[0] != '@') ||
      socket.size() >= sizeof a.sun_path)
    return 0;
  std::memcpy(a.sun_path, socket.data(), socket.size());
  if (socket[0] == '@') a.sun_path[0] = '\0';
  return socklen_t(offsetof(sockaddr_un, sun_path) + socket.size() + (socket[0] == '/' ? 1 : 0));
}

}  // namespace

ServiceNotifier::ServiceNotifier(LogFn log, std::string socket, double watchdog_s)
    : log_(std::move(log)), socket_(std::move(socket)), watchdog_s_(watchdog_s) {
  address_size_ = notify_address(socket_, address_);
}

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
    log(std::string("service: WATCHDOG_USEC/WATCHDOG_PID: cannot read: ") + std::strerror(-r) +
        "; no watchdog");
  }
  return ServiceNotifier(std::move(log), socket != nullptr ? socket : "", watchdog_s);
}

void ServiceNotifier::send(const std::string& message) {
  if (!active()) return;
  // Sent here rather than with sd_notify(), whose send blocks while the manager's queue is full
  // (a busy or stuck PID 1, 10 datagrams by default): that would stall the frame loop, which
  // matters more than the manager hearing every message. A message that finds the queue full
  // is dropped and counted; the next ping is a third of an interval away.
  int err = 0;
  if (address_size_ == 0) {
    err = EAFNOSUPPORT;
  } else {
    if (!fd_) fd_ = UniqueFd(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
    if (!fd_) {
      err = errno;
    } else if (::sendto(fd_.get(), message.data(), message.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                        reinterpret_cast<const sockaddr*>(&address_), address_size_) < 0) {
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
  if (!active() || watchdog_s_ <= 0) return;
  if (now - last_ping_ < watchdog_s_ / 3) return;  // the first call always pings (-infinity)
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
