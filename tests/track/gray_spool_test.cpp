// GraySpool: make-face's frames before the labelled one, kept in an unnamed file and read back
// in reverse; each error names the frame or the folder and the reason.
#include "track/gray_spool.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

using talkface::platform::track::GrayFrame;
using talkface::platform::track::GraySpool;
namespace fs = std::filesystem;

namespace {

GrayFrame frame(int w, int h, int seed) {
  GrayFrame f{w, h, std::vector<std::uint8_t>(std::size_t(w) * std::size_t(h))};
  for (std::size_t i = 0; i < f.pixels.size(); ++i)
    f.pixels[i] = std::uint8_t((i * 7 + std::size_t(seed) * 31) & 0xff);
  return f;
}

// A folder of its own for each case, removed after it.
struct Folder {
  fs::path path = fs::temp_directory_path() / ("talkface_spool_" + std::to_string(getpid()));
  Folder() { fs::create_directories(path); }
  ~Folder() { fs::remove_all(path); }
};

}  // namespace

TEST(GraySpool, FramesComeBackAsPushedInAnyOrderAndLeaveNoFile) {
  Folder dir;
  auto spool = GraySpool::create(dir.path.string());
  ASSERT_TRUE(spool.ok()) << spool.error().message;
  EXPECT_TRUE(fs::is_empty(dir.path)) << "the spool's file has a name";
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(spool.value().push(frame(64, 36, k)).ok());
  EXPECT_EQ(spool.value().size(), 6u);
  GrayFrame out;
  for (std::size_t k = 6; k-- > 0;) {
    ASSERT_TRUE(spool.value().read(k, out).ok());
    EXPECT_EQ(out.width, 64);
    EXPECT_EQ(out.height, 36);
    EXPECT_EQ(out.pixels, frame(64, 36, int(k)).pixels) << "frame " << k;
  }
  const auto past = spool.value().read(6, out);
  ASSERT_FALSE(past.ok());
  EXPECT_NE(past.error().message.find("frame 6 is past the 6 kept"), std::string::npos)
      << past.error().message;
}

TEST(GraySpool, AFrameOfAnotherSizeIsRefused) {
  Folder dir;
  auto spool = GraySpool::create(dir.path.string());
  ASSERT_TRUE(spool.ok());
  ASSERT_TRUE(spool.value().push(frame(64, 36, 0)).ok());
  const auto other = spool.value().push(frame(32, 36, 1));
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.error().message.find("frame 1 is 32x36, the first 64x36"), std::string::npos)
      << other.error().message;
  GrayFrame short_pixels = frame(64, 36, 2);
  short_pixels.pixels.resize(10);
  const auto bad = spool.value().push(short_pixels);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("10 bytes, not 64x36"), std::string::npos)
      << bad.error().message;
  EXPECT_EQ(spool.value().size(), 1u);
}

TEST(GraySpool, AMissingFolderIsNamed) {
  auto spool = GraySpool::create("/nonexistent/talkface");
  ASSERT_FALSE(spool.ok());
  EXPECT_NE(spool.error().message.find("cannot keep frames in /nonexistent/talkface: "),
            std::string::npos)
      << spool.error().message;
}

// A full disk, as the process's file size limit: the frame that does not fit is an error
// naming the folder and the reason, and the frames before it are still there.
TEST(GraySpool, AFullDiskIsAnErrorAndKeepsWhatWasKept) {
  Folder dir;
  auto spool = GraySpool::create(dir.path.string());
  ASSERT_TRUE(spool.ok());
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  std::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of ending the process
  rlimit small = before;
  small.rlim_cur = 64 * 36 * 2 + 100;  // two frames and a bit of a third
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const bool first = spool.value().push(frame(64, 36, 0)).ok();
  const bool second = spool.value().push(frame(64, 36, 1)).ok();
  const auto third = spool.value().push(frame(64, 36, 2));
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &before), 0);
  std::signal(SIGXFSZ, SIG_DFL);
  EXPECT_TRUE(first);
  EXPECT_TRUE(second);
  ASSERT_FALSE(third.ok());
  EXPECT_NE(third.error().message.find("cannot keep frame 2 in " + dir.path.string() + ": "),
            std::string::npos)
      << third.error().message;
  EXPECT_EQ(spool.value().size(), 2u);
  GrayFrame out;
  ASSERT_TRUE(spool.value().read(1, out).ok());
  EXPECT_EQ(out.pixels, frame(64, 36, 1).pixels);
}
