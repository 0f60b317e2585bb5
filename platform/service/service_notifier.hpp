#pragma once
/// \file service_notifier.hpp
/// ServiceNotifier: what the service manager is told about the kiosk, in systemd's sd_notify
/// protocol (a datagram a message to NOTIFY_SOCKET; libsystemd reads the watchdog's settings).
/// The unit (packaging/talkface.service) is Type=notify with WatchdogSec: systemd counts the kiosk
/// started when it says READY=1 (its first frame is on the screen), and kills and restarts it when
/// the frame loop stops sending WATCHDOG=1 for a whole watchdog interval, whatever it hangs in.
/// STOPPING=1 on the way out.
///
/// Started by anything else (no NOTIFY_SOCKET in the environment) every call does nothing.
/// Sends never block (sd_notify's would while the manager's queue is full): a message that
/// cannot go is dropped and counted. A failed send is logged once ("service: NOTIFY_SOCKET=...:
/// cannot notify: REASON") and the kiosk runs on: its display matters more than its supervisor.
/// No libsystemd type leaves service_notifier.cpp.

#include <sys/socket.h>
#include <sys/un.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>

#include "io/unique_fd.hpp"

namespace talkface::platform::service {

class ServiceNotifier {
 public:
  using LogFn = std::function<void(const std::string&)>;

  /// Reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID (the watchdog is this process's only
  /// when WATCHDOG_PID is unset or names it, as sd_watchdog_enabled says). A value that does
  /// not parse is logged and means no watchdog.
  static ServiceNotifier from_environment(LogFn log);

  /// True when a service manager listens (NOTIFY_SOCKET is set).
  bool active() const { return !socket_.empty(); }
  /// The watchdog interval in seconds, 0 when there is none.
  double watchdog_interval() const { return watchdog_s_; }

  /// READY=1 with a STATUS line (what `systemctl status` shows). Once; later calls only
  /// update the status.
  void ready(std::string_view status);
  /// A frame was made at `now` (seconds, any monotonic clock): sends WATCHDOG=1 when a third
  /// of the interval has passed since the last one, so a late frame or two never trips it.
  void alive(double now);
  /// STATUS=... alone.
  void status(std::string_view status);
  /// STOPPING=1: the kiosk leaves on purpose (a signal); systemd then waits for the exit.
  void stopping();

  /// WATCHDOG=1 messages tried so far (figures and tests).
  std::uint64_t pings() const { return pings_; }
  /// Sends that failed (or found the manager's queue full) so far.
  std::uint64_t failures() const { return failures_; }

 private:
  ServiceNotifier(LogFn log, std::string socket, double watchdog_s);
  void send(const std::string& message);

  LogFn log_;
  std::string socket_;          // NOTIFY_SOCKET as it was at start
  sockaddr_un address_{};       // ... as an address
  socklen_t address_size_ = 0;  // 0: a form this sender does not speak (vsock:...)
  bool readied_ = false;
  double watchdog_s_ = 0;
  double last_ping_ = -std::numeric_limits<double>::infinity();
  std::uint64_t pings_ = 0;
  std::uint64_t failures_ = 0;
  UniqueFd fd_;  // the sending socket, made at the first message
};

}  // namespace talkface::platform::service
