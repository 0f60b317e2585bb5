// Faults of an unattended kiosk, through the `talkface` binary (docs/reliability.md): bad or
// missing data exits 3 with a message naming what is wrong; missing devices are warnings and
// the kiosk runs on; a keyboard pulled out keeps the text; SIGTERM mid-speech exits 0 with the
// video closed; a flood of key events neither crashes nor stalls it. "No display exits 4" is in
// run_cli_gl_test.cpp.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <thread>

#include "cli_support.hpp"
#include "fake_service_manager.hpp"
#include "video/y4m_writer.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = talkface::test::scratch_dir("faults") / name;
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

using talkface::test::slurp;

std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = haystack.find(needle); p != std::string::npos; p = haystack.find(needle, p + 1)) ++n;
  return n;
}

int run(const std::string& args, const fs::path& err) {
  const std::string cmd = std::string("'") + TALKFACE_BIN + "' " + args + " > /dev/null 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts `sh -c cmd` and returns at once: the child's pid, or -1.
pid_t spawn(const std::string& cmd) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Appended piece by piece: GCC 12's -Wrestrict misfires on "'" + s + "'" here.
std::string q(const fs::path& p) {
  std::string s = "'";
  s += p.string();
  s += '\'';
  return s;
}

// A headless scripted run with the build's data, no config file, 160x120 at 15 fps.
std::string headless(const fs::path& dir, const std::string& script_text, const std::string& extra = "") {
  write(dir / "s.script", script_text);
  write(dir / "empty.conf", "");
  return "run --display headless --config " + q(dir / "empty.conf") + " --data-dir '" + TALKFACE_BUILD_ASSETS_DIR +
         "' --script " + q(dir / "s.script") + " --out " + q(dir / "out.y4m") + " --size 160x120 --fps 15 " + extra;
}

// Bad data: each case is a face folder made to be wrong, the exit code and what stderr must say.
struct FaceCase {
  const char* name;
  void (*make)(const fs::path& face);
  const char* message;  // a regex
};

void copy_default_face(const fs::path& face) {
  fs::copy(fs::path(TALKFACE_BUILD_ASSETS_DIR) / "faces" / "default", face, fs::copy_options::recursive);
}

const FaceCase kFaceCases[] = {
    {"missing folder", [](const fs::path& face) { fs::remove_all(face); },
     "cannot read the manifest"},
    {"manifest is a folder", [](const fs::path& face) { fs::create_directories(face / "face.json"); },
     "cannot read the manifest"},
    {"manifest not JSON", [](const fs::path& face) { write(face / "face.json", "{\"schema_version\": 1, \"keys\": "); },
     "face\\.json"},
    {"manifest truncated to nothing", [](const fs::path& face) { write(face / "face.json", ""); }, "face\\.json"},
    {"key image truncated",
     [](const fs::path& face) {
       copy_default_face(face);
       const std::string png = slurp(face / "AA.png");
       write(face / "AA.png", png.substr(0, png.size() / 3));
     },
     "AA\\.png"},
    {"key image missing",
     [](const fs::path& face) {
       copy_default_face(face);
       fs::remove(face / "P.png");
     },
     "P\\.png.*cannot read the image"},
    {"key image not an image",
     [](const fs::path& face) {
       copy_default_face(face);
       write(face / "OW.png", "GIF89a not a png");
     },
     "OW\\.png"},
};

TEST(FaultsTest, FaceFolderMissingOrCorruptExits3WithTheFileNamed) {
  for (const FaceCase& c : kFaceCases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = scratch(std::string("face_") + std::to_string(&c - kFaceCases));
    const fs::path face = dir / "face";
    fs::create_directories(face);
    c.make(face);
    const fs::path err = dir / "err";
    EXPECT_EQ(run(headless(dir, "0.1 key enter\n", "--face " + q(face)), err), 3) << slurp(err);
    EXPECT_TRUE(std::regex_search(slurp(err), std::regex(c.message))) << slurp(err);
  }
}

TEST(FaultsTest, LexiconMissingExits3WithThePathNamed) {
  const fs::path dir = scratch("lexicon");
  const fs::path data = dir / "data";
  fs::create_directories(data);
  fs::copy_file(fs::path(TALKFACE_BUILD_ASSETS_DIR) / "lts.bin", data / "lts.bin");
  write(dir / "s.script", "0.1 key enter\n");
  const fs::path err = dir / "err";
  EXPECT_EQ(run("run --display headless --data-dir " + q(data) + " --script " + q(dir / "s.script") + " --out " +
                    q(dir / "o.y4m"),
                err),
            3);
  EXPECT_NE(slurp(err).find("lexicon.bin: cannot open"), std::string::npos) << slurp(err);
  // A lexicon that is there but corrupt is the same exit code, with the reason.
  write(data / "lexicon.bin", "TFLX\x01");
  EXPECT_EQ(run("run --display headless --data-dir " + q(data) + " --script " + q(dir / "s.script") + " --out " +
                    q(dir / "o.y4m"),
                err),
            3);
  EXPECT_NE(slurp(err).find("corrupt lexicon"), std::string::npos) << slurp(err);
}

TEST(FaultsTest, NoKeyboardAtStartRunsAndWatchesForOne) {
  if (std::system("ls /dev/hidraw* > /dev/null 2>&1") == 0)
    GTEST_SKIP() << "this machine has /dev/hidraw*; the case needs none";
  const fs::path dir = scratch("nokeyboard");
  const fs::path err = dir / "err";
  EXPECT_EQ(run(headless(dir, "0.2 type hi\n0.5 key enter\n2 end\n", "--input hid"), err), 0) << slurp(err);
  const std::string log = slurp(err);
  EXPECT_EQ(count(log, "hid: no keyboard found; watching for one"), 1u) << log;
  EXPECT_NE(log.find("1 utterances said"), std::string::npos) << log;
}

TEST(FaultsTest, NoGpioRunsWithOneWarning) {
  const fs::path dir = scratch("nogpio");
  const fs::path err = dir / "err";
  EXPECT_EQ(run(headless(dir, "0.2 type hi\n0.5 key enter\n2 end\n", "--input gpio --gpio-chip gpiochip97 --gpio-line 3"),
                err),
            0)
      << slurp(err);
  const std::string log = slurp(err);
  EXPECT_EQ(count(log, "gpio:"), 1u) << log;
  EXPECT_EQ(count(log, "running without the button"), 1u) << log;
  EXPECT_NE(log.find("1 utterances said"), std::string::npos) << log;
}

TEST(FaultsTest, KeyboardPulledOutMidTypingKeepsTheText) {
  const fs::path dir = scratch("unplug");
  const fs::path err = dir / "err";
  // "hel" typed, the keyboard pulled out and put back, "lo" typed, Enter: "hello" is said. Had
  // the text been lost, Enter would find nothing typed and nothing said before (0 said).
  EXPECT_EQ(run(headless(dir, "0.1 type hel\n0.6 unplug\n1.0 plug\n1.2 type lo\n1.5 key enter\n4 end\n"), err), 0)
      << slurp(err);
  EXPECT_NE(slurp(err).find("1 utterances said, 0 dropped"), std::string::npos) << slurp(err);
  // The keyboard pulled out for good mid-word: the text still waits for Enter (or the button).
  EXPECT_EQ(run(headless(dir, "0.1 type hel\n0.6 unplug\n1.0 button short\n3 end\n"), err), 0) << slurp(err);
  EXPECT_NE(slurp(err).find("1 utterances said, 0 dropped"), std::string::npos) << slurp(err);
}

TEST(FaultsTest, SigtermMidSpeechExits0WithTheVideoClosed) {
  const fs::path dir = scratch("sigterm");
  const fs::path err = dir / "err";
  talkface::testing::FakeServiceManager manager("sigterm");  // as systemd would stop it
  const std::string cmd = "NOTIFY_SOCKET=" + q(manager.path()) + " exec '" + TALKFACE_BIN + "' " +
                          headless(dir,
                                   "pace 0.001\n0.1 type the quick brown fox jumps over the lazy dog and keeps on "
                                   "running through the whole long afternoon without a pause\n0.3 key enter\n100 end\n",
                                   "--stats 0.5") +
                          " > /dev/null 2> " + q(err);
  const pid_t pid = spawn(cmd);
  ASSERT_GT(pid, 0);
  // Wait for a stats line past 1.5 s of the run's clock: the sentence (about 8 s) is being said.
  const std::regex past(R"(stats: frame \d+ t (1\.[5-9]|[2-9]\.))");
  bool speaking = false;
  for (int i = 0; i < 1200 && !speaking; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    speaking = std::regex_search(slurp(err), past);
  }
  ASSERT_TRUE(speaking) << slurp(err);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const std::string log = slurp(err);
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 0) << log;
  EXPECT_NE(log.find("run: stopped by a signal"), std::string::npos) << log;
  const auto told = manager.received();
  ASSERT_FALSE(told.empty()) << log;
  EXPECT_EQ(told.back(), "STOPPING=1") << log;
  auto v = talkface::platform::video::read_y4m((dir / "out.y4m").string());
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v.value().width, 160);
  EXPECT_GE(v.value().frames.size(), std::size_t(1.5 * 15));
  EXPECT_LT(v.value().frames.size(), std::size_t(100 * 15));
}

// A hang anywhere in the frame loop is systemd's to end (packaging/talkface.service: Type=notify,
// WatchdogSec): the kiosk says READY=1 after its first frame and feeds the watchdog from the
// loop, so the pings stop when the loop does. Here under a fake manager, with a 150 ms watchdog
// (a ping at most every 50 ms), and a stopped process sends none.
TEST(FaultsTest, UnderSystemdTheFrameLoopSaysReadyAndFeedsTheWatchdog) {
  const fs::path dir = scratch("watchdog");
  const fs::path err = dir / "err";
  talkface::testing::FakeServiceManager manager("watchdog");
  const std::string env = "NOTIFY_SOCKET=" + q(manager.path()) + " WATCHDOG_USEC=150000 ";
  const std::string cmd = env + "exec '" + TALKFACE_BIN + "' " +
                          headless(dir, "pace 0.05\n0.1 type hello\n0.6 key enter\n4 end\n", "--stats 0.5") +
                          " > /dev/null 2> " + q(err);
  const pid_t pid = spawn(cmd);
  ASSERT_GT(pid, 0);
  // Once it is drawing, stop it for 0.5 s (SIGSTOP: a hang as systemd sees one): no ping meanwhile.
  std::vector<std::string> before_stop;
  for (int i = 0; i < 12000 && slurp(err).find("stats: frame") == std::string::npos; ++i) {
    for (auto& m : manager.received()) before_stop.push_back(m);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(::kill(pid, SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  for (auto& m : manager.received()) before_stop.push_back(m);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(manager.received().empty()) << "a stopped kiosk fed the watchdog";
  ASSERT_EQ(::kill(pid, SIGCONT), 0);
  // Read as systemd does, all along: a full queue would only drop messages (service_notifier_test).
  std::vector<std::string> told = before_stop;
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 60000 && done == 0; ++i) {
    done = ::waitpid(pid, &status, WNOHANG);
    for (auto& m : manager.received()) told.push_back(m);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (auto& m : manager.received()) told.push_back(m);
  const std::string log = slurp(err);
  ASSERT_EQ(done, pid) << log;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
  EXPECT_EQ(count(log, "cannot notify"), 0u) << log;

  ASSERT_FALSE(told.empty()) << log;
  std::size_t ready = 0, pings = 0, speaking = 0;
  for (const auto& m : told) {
    ready += m.rfind("READY=1\nSTATUS=rendering headless into ", 0) == 0;
    pings += m == "WATCHDOG=1";
    speaking += m.rfind("STATUS=speaking", 0) == 0;
  }
  EXPECT_EQ(ready, 1u) << log;
  EXPECT_EQ(speaking, 1u) << log;  // a status line when the mode changes, not every frame
  EXPECT_GE(pings, 2u) << log;
}

TEST(FaultsTest, TenThousandKeyEventsInOneSecondNeitherCrashNorStall) {
  const fs::path dir = scratch("flood");
  const fs::path err = dir / "err";
  std::string flood;
  for (int i = 0; i < 10000; ++i) flood += char('a' + i % 26);
  // 10,000 characters 0.1 ms apart, then Enter: the text stops at max_chars (1000), the kiosk
  // starts saying it (a minute of speech, not finished by the end), and the run ends on time at
  // `end` (150 frames at 15 fps): the flood did not stall the frame loop.
  EXPECT_EQ(run(headless(dir, "pace 0.0001\n0.5 type " + flood + "\n2 key enter\n10 end\n"), err), 0) << slurp(err);
  const std::string log = slurp(err);
  EXPECT_TRUE(std::regex_search(log, std::regex("run: 150 frames, [01] utterances said, 0 dropped"))) << log;
  // A script waits for room in the hub's queue rather than losing events (ScriptSource), so the
  // hub's "queue full" line (said once, input_hub_test) must not appear here at all.
  EXPECT_EQ(count(log, "input: event queue full"), 0u) << log;
}

TEST(FaultsTest, TenThousandKeyEventsFromADeviceInOneSecondAreBoundedDroppedCountedAndSaidOnce) {
  const fs::path dir = scratch("burst");
  const fs::path err = dir / "err";
  // 100 bursts of 100 characters, 10 ms apart: a keyboard whose reads return far more reports
  // than the hub's queue (64 events) holds between two frames (15 fps). A burst is delivered as
  // a device delivers it, without waiting for room, so the queue must drop what does not fit.
  std::string script = "pace 0.01\n";
  for (int b = 0; b < 100; ++b) {
    script += std::to_string(0.5 + 0.01 * b) + " burst ";
    for (int i = 0; i < 100; ++i) script += char('a' + (b + i) % 26);
    script += "\n";
  }
  script += "2 key enter\n4 end\n";
  EXPECT_EQ(run(headless(dir, script), err), 0) << slurp(err);
  const std::string log = slurp(err);
  EXPECT_EQ(count(log, "input: event queue full"), 1u) << log;  // said once, not per drop
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("run: 60 frames, [01] utterances said, 0 dropped, (\\d+) input events dropped")))
      << log;
  const long dropped = std::stol(m[1].str());
  // At most one queue's worth gets through each frame in the one second of the flood (16 frames,
  // one more for rounding); at least the first queue's worth does.
  EXPECT_GE(dropped, 10000 - 64 * 17) << log;
  EXPECT_LE(dropped, 10000 - 64) << log;
}

}  // namespace
