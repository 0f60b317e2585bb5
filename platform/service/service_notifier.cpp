#include "service/service_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>
#include <cstring>
#include <utility>

namespace talkface::platform::service {

ServiceNotifier::ServiceNotifier(LogFn log, bool active, double watchdog_s)
    : log_(std::move(log)), active_(active), watchdog_s_(watchdog_s) {}

ServiceNotifier ServiceNotifier::from_environment(LogFn log) {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  const bool active = socket != nullptr && socket[0] != '\0';
  std::uint64_t usec = 0;
  double watchdog_s = 0;
  const int r = sd_watchdog_enabled(0, &usec);
  if (r > 0 && usec > 0) {
    watchdog_s = double(usec) * 1e-6;
  } else if (r < 0 && log) {
    // WATCHDOG_USEC or WATCHDOG_PID that do not parse: a broken unit, not a reason to stop.
    log(std::string("service: WATCHDOG_USEC/WATCHDOG_PID: cannot read: ") + std::strerror(-r) + "; no watchdog");
  }
  return ServiceNotifier(std::move(log), active, watchdog_s);
}

void ServiceNotifier::send(const std::string& message) {
  if (!active_) return;
  const int r = sd_notify(0, message.c_str());
  if (r > 0) return;
  ++failures_;
  if (failures_ == 1 && log_) {
    const char* socket = std::getenv("NOTIFY_SOCKET");
    log_(std::string("service: NOTIFY_SOCKET=") + (socket ? socket : "") + ": cannot notify: " +
         (r < 0 ? std::strerror(-r) : "no socket") + " (said once; the kiosk runs on)");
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
