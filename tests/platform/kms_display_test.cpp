// KmsDisplay::open without a display: the errors name the directory or file and the reason,
// nothing leaks (fds), and the signal handlers in place before are back after a failure.
// The paths with a real display (modeset, page flips, restore) run on vkms in the virtual board.

#include "display/kms_display.hpp"

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace talkface::platform::display {
namespace {

namespace fs = std::filesystem;

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
bool contains(const std::string& s, const std::string& p) { return s.find(p) != std::string::npos; }

int open_fd_count() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (readdir(d) != nullptr) ++n;
    closedir(d);
  }
  return n;
}

// A fresh directory under the test's temp dir, with the named entries: "file" makes a
// regular file, "->TARGET" a symlink to TARGET.
class FakeDri : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/talkface-kms-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  void add(const std::string& name, const std::string& what) {
    const fs::path p = fs::path(dir_) / name;
    if (what.rfind("->", 0) == 0) fs::create_symlink(what.substr(2), p);
    else std::ofstream(p) << "not a device\n";
  }
  KmsOptions options() const {
    KmsOptions o;
    o.dri_dir = dir_;
    o.log = false;
    return o;
  }
  std::string dir_;
};

std::string open_error(const KmsOptions& o) {
  auto d = KmsDisplay::open(o);
  EXPECT_FALSE(d.ok());
  return d.ok() ? std::string() : d.error().message;
}

TEST(KmsDisplayOpen, NoDevDriOnThisMachine) {
  if (fs::exists("/dev/dri")) GTEST_SKIP() << "/dev/dri exists here; the fake-directory tests cover this error";
  KmsOptions o;
  o.log = false;
  const std::string m = open_error(o);
  EXPECT_EQ(m, "kms: no DRM device: /dev/dri does not exist (no display driver loaded)");
}

TEST_F(FakeDri, MissingDirectoryIsNoDevice) {
  KmsOptions o = options();
  o.dri_dir = dir_ + "/nothing-here";
  const std::string m = open_error(o);
  EXPECT_EQ(m, "kms: no DRM device: " + o.dri_dir + " does not exist (no display driver loaded)");
}

TEST_F(FakeDri, DirectoryWithoutCardsIsNoDevice) {
  add("renderD128", "file");  // render nodes and other names are not cards
  add("by-path", "file");
  add("card", "file");
  add("cardX", "file");
  const std::string m = open_error(options());
  EXPECT_EQ(m, "kms: no DRM device: no card* in " + dir_);
}

TEST_F(FakeDri, ACardThatIsNotDrmSaysSo) {
  add("card0", "file");
  const std::string m = open_error(options());
  EXPECT_TRUE(starts_with(m, "kms: " + dir_ + "/card0: not a DRM device (DRM_IOCTL_VERSION: ")) << m;
}

TEST_F(FakeDri, EveryCardsReasonIsListedInNumberOrder) {
  add("card10", "file");
  add("card2", "->/dev/null");
  add("card1", "->" + dir_ + "/gone");  // a dangling link: cannot open
  const std::string m = open_error(options());
  EXPECT_TRUE(starts_with(m, "kms: no usable DRM device in " + dir_ + ": ")) << m;
  const auto p1 = m.find(dir_ + "/card1: cannot open: No such file or directory");
  const auto p2 = m.find(dir_ + "/card2: not a DRM device");
  const auto p10 = m.find(dir_ + "/card10: not a DRM device");
  ASSERT_NE(p1, std::string::npos) << m;
  ASSERT_NE(p2, std::string::npos) << m;
  ASSERT_NE(p10, std::string::npos) << m;
  EXPECT_LT(p1, p2);
  EXPECT_LT(p2, p10);
  EXPECT_FALSE(contains(m.substr(5), "kms: ")) << "one prefix, not one per card: " << m;
}

struct DeviceCase {
  const char* device;
  KmsApi api;
  const char* want_prefix;
};

TEST(KmsDisplayOpen, AConfiguredDeviceThatIsNotDrm) {
  const DeviceCase cases[] = {
      {"/dev/null", KmsApi::Automatic, "kms: /dev/null: not a DRM device (DRM_IOCTL_VERSION: "},
      {"/dev/null", KmsApi::Atomic, "kms: /dev/null: not a DRM device (DRM_IOCTL_VERSION: "},
      {"/dev/null", KmsApi::Legacy, "kms: /dev/null: not a DRM device (DRM_IOCTL_VERSION: "},
      {"/dev/zero", KmsApi::Automatic, "kms: /dev/zero: not a DRM device (DRM_IOCTL_VERSION: "},
      {"/nonexistent/card0", KmsApi::Automatic, "kms: /nonexistent/card0: cannot open: No such file or directory"},
  };
  for (const auto& c : cases) {
    KmsOptions o;
    o.device = c.device;
    o.api = c.api;
    o.log = false;
    const std::string m = open_error(o);
    EXPECT_TRUE(starts_with(m, c.want_prefix)) << c.device << ": " << m;
  }
}

TEST(KmsDisplayOpen, ADirectoryAsDeviceIsRefused) {
  KmsOptions o;
  o.device = "/tmp";
  o.log = false;
  const std::string m = open_error(o);
  EXPECT_TRUE(starts_with(m, "kms: /tmp: cannot open: Is a directory")) << m;
}

TEST(KmsDisplayOpen, FailuresLeakNoDescriptors) {
  KmsOptions o;
  o.log = false;
  o.dri_dir = "/nonexistent-dri";
  const int before = open_fd_count();
  for (const char* dev : {"/dev/null", "/dev/zero", "/nonexistent", ""}) {
    o.device = dev;
    for (int i = 0; i < 20; ++i) (void)KmsDisplay::open(o);
  }
  EXPECT_EQ(open_fd_count(), before);
}

int g_custom_hits = 0;
extern "C" void custom_handler(int) { ++g_custom_hits; }

TEST(KmsDisplayOpen, SignalHandlersInPlaceBeforeAreBackAfterAFailure) {
  struct sigaction mine {}, old_int {}, old_term {};
  mine.sa_handler = custom_handler;
  sigemptyset(&mine.sa_mask);
  ASSERT_EQ(sigaction(SIGINT, &mine, &old_int), 0);
  ASSERT_EQ(sigaction(SIGTERM, &mine, &old_term), 0);
  KmsOptions o;
  o.device = "/dev/null";
  o.log = false;
  (void)KmsDisplay::open(o);
  struct sigaction now_int {}, now_term {};
  sigaction(SIGINT, nullptr, &now_int);
  sigaction(SIGTERM, nullptr, &now_term);
  EXPECT_EQ(now_int.sa_handler, custom_handler);
  EXPECT_EQ(now_term.sa_handler, custom_handler);
  raise(SIGINT);
  EXPECT_EQ(g_custom_hits, 1);
  EXPECT_FALSE(KmsDisplay::stop_requested());  // the display's handler is gone with it
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

TEST(KmsDisplayStop, RequestStaysUntilCleared) {
  KmsDisplay::clear_stop();
  EXPECT_FALSE(KmsDisplay::stop_requested());
  KmsDisplay::request_stop();
  EXPECT_TRUE(KmsDisplay::stop_requested());
  EXPECT_TRUE(KmsDisplay::stop_requested());
  KmsDisplay::clear_stop();
  EXPECT_FALSE(KmsDisplay::stop_requested());
}

}  // namespace
}  // namespace talkface::platform::display
