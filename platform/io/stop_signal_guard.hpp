#pragma once
/// \file stop_signal_guard.hpp
/// StopSignalGuard: the one process-wide stop request. While a guard is alive, SIGINT and SIGTERM
/// set a flag (and nothing else: the handler is async-signal-safe); loops look at it between
/// frames, so teardown (the CRTC restored, the video closed) happens in normal code, never in the
/// handler. The guard puts the handlers it found back when it is destroyed, so guards nest (the
/// kiosk's around KmsDisplay's) and a test's handlers survive a display opened inside it.
///
/// Threading: construct and destroy on one thread; request_stop() and stop_requested() from any
/// thread or signal handler.

#include <csignal>

namespace talkface::platform {

class StopSignalGuard {
 public:
  /// Installs the stop handler for SIGINT and SIGTERM, without SA_RESTART: a blocking poll()
  /// returns EINTR, so the caller's loop sees the flag at once.
  StopSignalGuard();
  /// Restores the handlers that were installed before this guard.
  ~StopSignalGuard();
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;

  /// Sets the stop flag, as the signals do. Async-signal-safe.
  static void request_stop();
  /// Whether a stop was requested since the last clear_stop(). It stays set (so a loop started
  /// again returns at once) until cleared.
  static bool stop_requested();
  static void clear_stop();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace talkface::platform
