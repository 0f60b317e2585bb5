// ServiceNotifier against a real datagram socket standing in for systemd's: the messages
// sd_notify sends, the watchdog's pacing, the environment it obeys, and a socket that is gone.
#include "service/service_notifier.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "fake_service_manager.hpp"

namespace {

using talkface::platform::service::ServiceNotifier;

// The fake manager, NOTIFY_SOCKET pointing at it while the test runs.
class FakeManager : public talkface::testing::FakeServiceManager {
 public:
  FakeManager() : FakeServiceManager("unit") { ::setenv("NOTIFY_SOCKET", path().c_str(), 1); }
  ~FakeManager() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
  }
};

std::vector<std::string> log_lines;
void log_line(const std::string& s) { log_lines.push_back(s); }

TEST(ServiceNotifier, WithoutNotifySocketDoesNothing) {
  ::unsetenv("NOTIFY_SOCKET");
  ::setenv("WATCHDOG_USEC", "3000000", 1);
  log_lines.clear();
  auto n = ServiceNotifier::from_environment(log_line);
  EXPECT_FALSE(n.active());
  n.ready("x");
  n.alive(0);
  n.alive(10);
  n.stopping();
  EXPECT_EQ(n.pings(), 0u);
  EXPECT_EQ(n.failures(), 0u);
  EXPECT_TRUE(log_lines.empty());
  ::unsetenv("WATCHDOG_USEC");
}

TEST(ServiceNotifier, ReadyStatusWatchdogAndStoppingReachTheManager) {
  FakeManager m;
  ::setenv("WATCHDOG_USEC", "3000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  auto n = ServiceNotifier::from_environment(log_line);
  ASSERT_TRUE(n.active());
  EXPECT_DOUBLE_EQ(n.watchdog_interval(), 3.0);

  n.ready("showing the face on /dev/dri/card0");
  n.ready("idle");  // READY=1 only once
  EXPECT_EQ(m.received(), (std::vector<std::string>{"READY=1\nSTATUS=showing the face on /dev/dri/card0",
                                                    "STATUS=idle"}));

  // 60 frames a second for 5 s: a ping at 0 and then one each second (a third of 3 s).
  for (int i = 0; i <= 300; ++i) n.alive(100.0 + i / 60.0);
  const auto pings = m.received();
  EXPECT_EQ(pings.size(), 6u);
  for (const auto& p : pings) EXPECT_EQ(p, "WATCHDOG=1");
  EXPECT_EQ(n.pings(), 6u);

  n.status("speaking");
  n.stopping();
  EXPECT_EQ(m.received(), (std::vector<std::string>{"STATUS=speaking", "STOPPING=1"}));
  EXPECT_EQ(n.failures(), 0u);
}

TEST(ServiceNotifier, AWatchdogMeantForAnotherProcessIsNotKept) {
  FakeManager m;
  ::setenv("WATCHDOG_USEC", "3000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  auto n = ServiceNotifier::from_environment(log_line);
  EXPECT_TRUE(n.active());
  EXPECT_EQ(n.watchdog_interval(), 0.0);
  n.alive(0);
  n.alive(10);
  EXPECT_TRUE(m.received().empty());
}

TEST(ServiceNotifier, NoWatchdogWithoutWatchdogUsec) {
  FakeManager m;
  ::unsetenv("WATCHDOG_USEC");
  auto n = ServiceNotifier::from_environment(log_line);
  EXPECT_EQ(n.watchdog_interval(), 0.0);
  n.alive(0);
  n.ready("up");
  EXPECT_EQ(m.received(), std::vector<std::string>{"READY=1\nSTATUS=up"});
}

TEST(ServiceNotifier, AWatchdogUsecThatDoesNotParseIsLoggedAndIgnored) {
  FakeManager m;
  ::setenv("WATCHDOG_USEC", "soon", 1);
  log_lines.clear();
  auto n = ServiceNotifier::from_environment(log_line);
  EXPECT_EQ(n.watchdog_interval(), 0.0);
  ASSERT_EQ(log_lines.size(), 1u);
  EXPECT_NE(log_lines[0].find("WATCHDOG_USEC"), std::string::npos) << log_lines[0];
}

// A manager that does not read (PID 1 busy or stuck): its queue fills (10 datagrams by
// default) and then each send would block; the kiosk's frame loop must not. Messages that find
// the queue full are dropped, counted and said once.
TEST(ServiceNotifier, AManagerThatDoesNotReadNeverBlocksTheFrameLoop) {
  FakeManager m;
  ::setenv("WATCHDOG_USEC", "3000", 1);  // a ping due every 1 ms: each call below pings
  log_lines.clear();
  auto n = ServiceNotifier::from_environment(log_line);
  for (int i = 0; i < 2000; ++i) n.alive(i * 2e-3);
  EXPECT_EQ(n.pings(), 2000u);
  EXPECT_GT(n.failures(), 0u);
  ASSERT_EQ(log_lines.size(), 1u);
  EXPECT_NE(log_lines[0].find("cannot notify"), std::string::npos) << log_lines[0];
  const auto got = m.received();  // what fitted arrived whole
  EXPECT_EQ(got.size() + n.failures(), 2000u);
  for (const auto& g : got) EXPECT_EQ(g, "WATCHDOG=1");
}

TEST(ServiceNotifier, AnAbstractSocketNameIsSpokenTo) {
  talkface::testing::FakeServiceManager m("abstract", /*abstract=*/true);
  ::setenv("NOTIFY_SOCKET", m.path().c_str(), 1);
  auto n = ServiceNotifier::from_environment(log_line);
  n.ready("up");
  EXPECT_EQ(m.received(), std::vector<std::string>{"READY=1\nSTATUS=up"});
  EXPECT_EQ(n.failures(), 0u);
  ::unsetenv("NOTIFY_SOCKET");
}

TEST(ServiceNotifier, ASocketItCannotSpeakToIsSaidOnce) {
  ::setenv("NOTIFY_SOCKET", "vsock:2:1234", 1);
  log_lines.clear();
  auto n = ServiceNotifier::from_environment(log_line);
  EXPECT_TRUE(n.active());
  n.ready("up");
  n.stopping();
  EXPECT_EQ(n.failures(), 2u);
  ASSERT_EQ(log_lines.size(), 1u);
  EXPECT_NE(log_lines[0].find("NOTIFY_SOCKET=vsock:2:1234: cannot notify"), std::string::npos) << log_lines[0];
  ::unsetenv("NOTIFY_SOCKET");
}

TEST(ServiceNotifier, AManagerThatIsGoneIsSaidOnceAndTheCallsGoOn) {
  std::string path;
  ServiceNotifier n = [&] {
    FakeManager m;
    path = m.path();
    ::setenv("WATCHDOG_USEC", "1000000", 1);
    return ServiceNotifier::from_environment(log_line);
  }();
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);  // the manager's socket is gone, the variable stays
  log_lines.clear();
  n.ready("up");
  for (int i = 0; i < 10; ++i) n.alive(i);
  n.stopping();
  EXPECT_EQ(n.failures(), 12u);
  ASSERT_EQ(log_lines.size(), 1u);
  EXPECT_NE(log_lines[0].find("NOTIFY_SOCKET=" + path), std::string::npos) << log_lines[0];
  EXPECT_NE(log_lines[0].find("cannot notify"), std::string::npos) << log_lines[0];
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
}

}  // namespace
