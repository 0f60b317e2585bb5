// StopSignalGuard: SIGINT/SIGTERM set the stop flag while a guard lives; the handlers found
// before come back when it goes, also when guards nest (the kiosk's around KmsDisplay's).
#include "io/stop_signal_guard.hpp"

#include <gtest/gtest.h>

#include <csignal>

using talkface::platform::StopSignalGuard;

namespace {

int g_custom_hits = 0;
extern "C" void custom_handler(int) { ++g_custom_hits; }

struct CustomHandlers {
  struct sigaction old_int {}, old_term {};
  CustomHandlers() {
    struct sigaction mine {};
    mine.sa_handler = custom_handler;
    sigemptyset(&mine.sa_mask);
    sigaction(SIGINT, &mine, &old_int);
    sigaction(SIGTERM, &mine, &old_term);
  }
  ~CustomHandlers() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

void (*handler_of(int sig))(int) {
  struct sigaction now {};
  sigaction(sig, nullptr, &now);
  return now.sa_handler;
}

TEST(StopSignalGuard, EitherSignalSetsTheFlagUntilCleared) {
  for (int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    StopSignalGuard::clear_stop();
    StopSignalGuard guard;
    EXPECT_FALSE(StopSignalGuard::stop_requested());
    raise(sig);
    EXPECT_TRUE(StopSignalGuard::stop_requested());
    EXPECT_TRUE(StopSignalGuard::stop_requested()) << "the flag stays set";
    StopSignalGuard::clear_stop();
    EXPECT_FALSE(StopSignalGuard::stop_requested());
  }
}

TEST(StopSignalGuard, NestedGuardsPutTheOriginalHandlersBack) {
  CustomHandlers custom;
  {
    StopSignalGuard outer;
    {
      StopSignalGuard inner;
      EXPECT_NE(handler_of(SIGINT), custom_handler);
    }
    // The inner guard restored the outer's handler: a signal still only sets the flag.
    StopSignalGuard::clear_stop();
    raise(SIGTERM);
    EXPECT_TRUE(StopSignalGuard::stop_requested());
    EXPECT_EQ(g_custom_hits, 0);
  }
  StopSignalGuard::clear_stop();
  EXPECT_EQ(handler_of(SIGINT), custom_handler);
  EXPECT_EQ(handler_of(SIGTERM), custom_handler);
  raise(SIGINT);
  EXPECT_EQ(g_custom_hits, 1);
  EXPECT_FALSE(StopSignalGuard::stop_requested()) << "the guard's handler is gone with it";
}

TEST(StopSignalGuard, RequestStopIsTheSameFlag) {
  StopSignalGuard::clear_stop();
  StopSignalGuard::request_stop();
  EXPECT_TRUE(StopSignalGuard::stop_requested());
  StopSignalGuard::clear_stop();
}

}  // namespace
