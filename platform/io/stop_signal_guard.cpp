/// \file stop_signal_guard.cpp
/// StopSignalGuard: SIGINT/SIGTERM set one lock-free flag.

#include "io/stop_signal_guard.hpp"

#include <atomic>

namespace talkface::platform {

namespace {

// Lock-free, so setting it from a signal handler is async-signal-safe.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int /*sig*/) { g_stop.store(true, std::memory_order_relaxed); }

}  // namespace

StopSignalGuard::StopSignalGuard() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll() returns EINTR and the loop looks at the flag
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

StopSignalGuard::~StopSignalGuard() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

void StopSignalGuard::request_stop() { g_stop.store(true, std::memory_order_relaxed); }
bool StopSignalGuard::stop_requested() { return g_stop.load(std::memory_order_relaxed); }
void StopSignalGuard::clear_stop() { g_stop.store(false, std::memory_order_relaxed); }

}  // namespace talkface::platform
