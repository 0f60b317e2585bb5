// AlsaOutput through ALSA's `file` plugin (its slave is `null`, which takes samples as fast as
// they come), so that the real thread, open, writes, play-out and stop run without a card:
// what reaches the file is exactly what was handed in; a device that cannot be opened says
// so once and the output goes on, dropping sound; the fade ramps to silence and drops the rest.
#include "audio/alsa_output.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <thread>
#include <vector>

#include "audio/fade.hpp"
#include "display/frame_timing.hpp"

namespace talkface::platform::audio {
namespace {

using namespace std::chrono_literals;

struct FileDevice {
  std::string path = std::filesystem::temp_directory_path() /
                     ("talkface-alsa-" + std::to_string(getpid()) + "-" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".raw");
  ~FileDevice() { std::filesystem::remove(path); }
  std::string device() const { return "file:'" + path + "',raw"; }
  std::vector<std::int16_t> samples() const {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    std::vector<std::int16_t> s(bytes.size() / 2);
    std::memcpy(s.data(), bytes.data(), s.size() * 2);
    return s;
  }
};

std::vector<std::int16_t> tone(std::size_t n, int seed) {
  std::vector<std::int16_t> s(n);
  for (std::size_t i = 0; i < n; ++i)
    s[i] = std::int16_t((int(i) * 37 + seed * 1001) % 20000 - 10000);
  return s;
}

bool wait_for(const std::function<bool()>& done) {
  for (int i = 0; i < 500; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return done();
}

struct Log {
  std::mutex m;
  std::vector<std::string> lines;
  std::function<void(const std::string&)> fn() {
    return [this](const std::string& l) {
      std::lock_guard lk(m);
      lines.push_back(l);
    };
  }
};

TEST(AlsaOutputTest, TheFileHoldsExactlyWhatWasHandedIn) {
  FileDevice file;
  Log log;
  std::vector<std::int16_t> expected;
  {
    std::optional<core::Error> err;
    auto out = AlsaOutput::start({file.device(), 16000, 0.060, log.fn()}, &err);
    ASSERT_FALSE(err) << err->message;
    EXPECT_TRUE(out->has_device());
    for (std::uint64_t id = 1; id <= 2; ++id) {
      out->begin(id);
      EXPECT_EQ(out->heard(id, display::monotonic_ns()), 0.0);  // waits for its samples
      for (int piece = 0; piece < 3; ++piece) {                 // pieces as the voice makes them
        const auto s = tone(1000 + 333 * std::size_t(piece), int(id) * 3 + piece);
        out->append(id, s, 16000);
        expected.insert(expected.end(), s.begin(), s.end());
      }
      out->end(id);
      ASSERT_TRUE(wait_for([&] { return out->finished(id); }));
    }
    // Heard to its end: the clock stops at the last sample.
    EXPECT_DOUBLE_EQ(*out->heard(2, display::monotonic_ns()), (1000 + 1333 + 1666) / 16000.0);
    EXPECT_EQ(out->counts().frames, expected.size());
    EXPECT_EQ(out->counts().losses, 0u);
  }
  EXPECT_EQ(file.samples(), expected);
  ASSERT_FALSE(log.lines.empty());
  EXPECT_NE(log.lines[0].find("period"), std::string::npos) << log.lines[0];
  EXPECT_NE(log.lines[0].find("buffer"), std::string::npos) << log.lines[0];
}

TEST(AlsaOutputTest, ADeviceThatCannotOpenIsSaidOnceAndSoundIsDropped) {
  Log log;
  std::optional<core::Error> err;
  auto out = AlsaOutput::start({"talkface_no_such_pcm", 16000, 0.060, log.fn()}, &err);
  ASSERT_TRUE(err);
  EXPECT_NE(err->message.find("talkface_no_such_pcm"), std::string::npos) << err->message;
  EXPECT_FALSE(out->has_device());
  out->begin(1);
  out->append(1, tone(4000, 1), 16000);
  out->end(1);
  EXPECT_FALSE(out->heard(1, display::monotonic_ns()));  // the frame clock's turn
  ASSERT_TRUE(wait_for([&] { return out->finished(1); }));
  std::this_thread::sleep_for(600ms);  // two retries
  std::lock_guard lk(log.m);
  EXPECT_TRUE(log.lines.empty()) << log.lines[0];  // the caller warned; retries are quiet
}

// A device name that appears later (as a USB speaker's would): alsa-lib reads its config files
// again when they change, so a PCM defined in a file named by ALSA_CONFIG_PATH after the start
// is one the output's retries find, and it plays there.
TEST(AlsaOutputTest, ADeviceThatComesLaterIsTaken) {
  FileDevice file;
  const std::string late = file.path + ".conf";
  std::ofstream(late) << "# nothing yet\n";
  setenv("ALSA_CONFIG_PATH", ("/usr/share/alsa/alsa.conf:" + late).c_str(), 1);
  Log log;
  std::optional<core::Error> err;
  auto out = AlsaOutput::start({"talkface_late", 16000, 0.060, log.fn()}, &err);
  ASSERT_TRUE(err);
  EXPECT_FALSE(out->has_device());
  std::this_thread::sleep_for(1100ms);  // alsa-lib sees a change by the file's mtime, in seconds
  std::ofstream(late) << "pcm.talkface_late { type file slave.pcm null file \"" << file.path
                      << "\" format raw }\n";
  ASSERT_TRUE(wait_for([&] { return out->has_device(); }));  // the back-off retries find it
  const auto s = tone(3000, 7);
  out->begin(1);
  out->append(1, s, 16000);
  out->end(1);
  ASSERT_TRUE(wait_for([&] { return out->finished(1); }));
  out.reset();
  unsetenv("ALSA_CONFIG_PATH");
  std::filesystem::remove(late);
  EXPECT_EQ(file.samples(), s);
  std::lock_guard lk(log.m);
  ASSERT_EQ(log.lines.size(), 2u);  // the figures, then that it is back
  EXPECT_NE(log.lines[1].find("talkface_late is back"), std::string::npos) << log.lines[1];
}

TEST(AlsaOutputTest, FadeRampsToSilenceAndDropsTheRest) {
  FileDevice file;
  {
    auto out = AlsaOutput::start({file.device(), 16000, 0.060, {}});
    out->begin(1);
    out->append(1, std::vector<std::int16_t>(2000, 10000), 16000);
    ASSERT_TRUE(wait_for([&] { return out->counts().frames >= 2000; }));
    out->fade_out();
    out->append(1, std::vector<std::int16_t>(4000, 10000), 16000);
    out->end(1);
    out->begin(2);  // waits behind 1: dropped by the barge-in too, or played after it
    ASSERT_TRUE(wait_for([&] { return out->finished(1); }));
  }
  // The file plugin lets the output take back what it held unheard (up to a buffer), so the
  // file has some of the 2,000 samples, then the ramp, and none of the 4,000 after the stop.
  const auto s = file.samples();
  const auto fade_frames = std::size_t(kFadeSeconds * 16000);
  ASSERT_GE(s.size(), 1000u);
  ASSERT_LE(s.size(), 2000u + fade_frames);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_LE(s[i], s[i - 1]) << i;  // never up again
  EXPECT_EQ(s.front(), 10000);
  EXPECT_EQ(s.back(), 0);  // the ramp's end
}

TEST(AlsaOutputTest, WhatIsBegunAfterAStopPlays) {
  FileDevice file;
  const auto next = tone(2000, 3);
  {
    auto out = AlsaOutput::start({file.device(), 16000, 0.060, {}});
    out->begin(1);
    out->append(1, std::vector<std::int16_t>(2000, 10000), 16000);
    ASSERT_TRUE(wait_for([&] { return out->counts().frames >= 2000; }));
    out->fade_out(1);  // stops 1 (and what was begun with it), not what comes after
    out->begin(2);
    out->append(2, next, 16000);
    out->end(2);
    ASSERT_TRUE(wait_for([&] { return out->finished(2); }));
  }
  const auto s = file.samples();
  ASSERT_GE(s.size(), next.size());
  EXPECT_TRUE(std::equal(next.begin(), next.end(), s.end() - std::ptrdiff_t(next.size())));
}

TEST(FadeTest, LinearToSilence) {
  std::vector<std::int16_t> s(5, 1000);
  fade_to_silence(s);
  EXPECT_EQ(s, (std::vector<std::int16_t>{1000, 750, 500, 250, 0}));
  std::vector<std::int16_t> one(1, -3000);
  fade_to_silence(one);
  EXPECT_EQ(one[0], 0);
  fade_to_silence({});
}

}  // namespace
}  // namespace talkface::platform::audio
