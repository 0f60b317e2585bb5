// `talkface run --display headless --script` end to end on headless EGL: a script types
// "hello", presses Enter, types during speech and presses the button; the frames show the
// caption while typing, the mouth moving while speaking, and the face back at rest at the end.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "video/y4m_writer.hpp"

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch() { return talkface::test::scratch_dir("run_test"); }

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

using talkface::test::slurp;

int run(const std::string& args, const fs::path& err) {
  return talkface::test::run_binary(TALKFACE_BIN, args, "/dev/null", err.string());
}

// Mean absolute luma difference of two frames inside [x0, x1) x [y0, y1).
double luma_diff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int x0, int y0, int x1,
                 int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += std::abs(int(a[std::size_t(y * w + x)]) - int(b[std::size_t(y * w + x)]));
  return sum / double((x1 - x0) * (y1 - y0));
}

constexpr int kW = 320, kH = 240, kFps = 15;

TEST(RunCliGlTest, ScriptedKioskShowsCaptionMouthAndEndsAtRest) {
  const fs::path dir = scratch();
  write(dir / "kiosk.conf", "[caption]\nsize_px = 14\n[idle]\nblink = false\n");
  write(dir / "hello.script",
        "0.2 type hello\n"
        "0.8 key enter\n"
        "1.0 type bye\n"          // typed while "hello" is said: queued by the Enter below
        "1.4 key enter\n"
        "4.0 button short\n"      // nothing typed: repeats the last utterance
        "7.0 end\n");
  const fs::path out = dir / "run.y4m", err = dir / "run.err";
  const std::string args = "run --display headless --config '" + (dir / "kiosk.conf").string() + "' --data-dir '" +
                           TALKFACE_BUILD_ASSETS_DIR + "' --script '" + (dir / "hello.script").string() + "' --out '" +
                           out.string() + "' --size 320x240 --fps 15 --motion 0";  // rest frames compared: a still head
  ASSERT_EQ(run(args, err), 0) << slurp(err);
  const std::string log = slurp(err);
  EXPECT_NE(log.find("3 utterances said, 0 dropped"), std::string::npos) << log;

  auto v = talkface::platform::video::read_y4m(out.string());
  ASSERT_TRUE(v.ok()) << v.error().message;
  ASSERT_EQ(v.value().width, kW);
  ASSERT_EQ(v.value().height, kH);
  const auto& frames = v.value().frames;
  ASSERT_EQ(frames.size(), std::size_t(7.0 * kFps));
  auto at = [&](double t) -> const std::vector<std::uint8_t>& { return frames[std::size_t(t * kFps)]; };

  // The 512x512 face fits 240 px high, 40 px from the left: its mouth (x 166..349,
  // y 309..429 in the face) lands at about x 118..204, y 145..201. The caption band is the
  // bottom rows, below the chin.
  const auto& rest = frames.front();
  auto mouth = [&](const std::vector<std::uint8_t>& f) { return luma_diff(f, rest, kW, 118, 145, 204, 195); };
  auto band = [&](const std::vector<std::uint8_t>& f) { return luma_diff(f, rest, kW, 0, kH - 22, kW, kH); };

  EXPECT_LT(band(at(0.1)), 0.5) << "idle: no caption";
  EXPECT_GT(band(at(0.7)), 2.0) << "typing 'hello': the caption shows";
  double moved = 0;
  for (double t = 0.9; t < 1.6; t += 1.0 / kFps) moved = std::max(moved, mouth(at(t)));
  EXPECT_GT(moved, 4.0) << "speaking 'hello': the mouth moves";
  EXPECT_GT(band(at(1.2)), 2.0) << "speaking and typing: the caption shows both";
  double repeat_moved = 0;
  for (double t = 4.1; t < 4.6; t += 1.0 / kFps) repeat_moved = std::max(repeat_moved, mouth(at(t)));
  EXPECT_GT(repeat_moved, 4.0) << "the button repeats the last utterance";
  EXPECT_LT(mouth(frames.back()), 0.5) << "the face ends at rest";
  EXPECT_LT(band(frames.back()), 0.5) << "and the caption is gone";
}

TEST(RunCliGlTest, BadScriptAndConfigGiveNamedErrors) {
  const fs::path dir = scratch();
  write(dir / "bad.script", "0.5 type hi\n0.2 key enter\n");
  write(dir / "bad.conf", "[speech]\nwpm = fast\n");
  write(dir / "ok.script", "0.1 key enter\n");
  const std::string base = "run --display headless --data-dir '" + std::string(TALKFACE_BUILD_ASSETS_DIR) + "' --out '" +
                           (dir / "x.y4m").string() + "' ";
  const fs::path err = dir / "err";
  EXPECT_EQ(run(base + "--script '" + (dir / "bad.script").string() + "'", err), 3);
  EXPECT_NE(slurp(err).find("bad.script line 2: time 0.2 goes backwards"), std::string::npos) << slurp(err);
  EXPECT_EQ(run(base + "--config '" + (dir / "bad.conf").string() + "' --script '" + (dir / "ok.script").string() + "'", err), 2);
  EXPECT_NE(slurp(err).find("bad.conf: [speech] wpm = 'fast'"), std::string::npos) << slurp(err);
  EXPECT_EQ(run(base + "--script '" + (dir / "missing.script").string() + "'", err), 3);
  EXPECT_NE(slurp(err).find("missing.script: cannot open"), std::string::npos) << slurp(err);
}

// --size goes through render's parser (firmware_app/frame_size): the same forms, the same words.
TEST(RunCliGlTest, SizeTakesWhatRenderTakes) {
  const fs::path dir = scratch();
  write(dir / "end.script", "0.1 end\n");
  const fs::path out = dir / "size.y4m", err = dir / "size.err";
  const std::string base = "run --display headless --data-dir '" + std::string(TALKFACE_BUILD_ASSETS_DIR) +
                           "' --script '" + (dir / "end.script").string() + "' --out '" + out.string() + "' --fps 5 ";
  ASSERT_EQ(run(base + "--size 64X48", err), 0) << slurp(err);
  auto v = talkface::platform::video::read_y4m(out.string());
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v.value().width, 64);
  EXPECT_EQ(v.value().height, 48);
  EXPECT_EQ(run(base + "--size 1280x", err), 2);
  EXPECT_NE(slurp(err).find(
                "talkface run: --size 1280x: height must be a whole number from 1 to 8192 (expected WxH, e.g. 1280x720)\n"),
            std::string::npos)
      << slurp(err);
}

TEST(RunCliGlTest, BadKmsApiNamesTheKeyAndTheChoices) {
  const fs::path dir = scratch();
  write(dir / "api.conf", "[display]\nkms_api = fast\n");
  const std::string base = "run --display headless --data-dir '" + std::string(TALKFACE_BUILD_ASSETS_DIR) + "' --out '" +
                           (dir / "x.y4m").string() + "' ";
  const fs::path err = dir / "err";
  EXPECT_EQ(run(base + "--kms-api atomc", err), 2);
  EXPECT_NE(slurp(err).find("talkface run: --kms-api atomc: must be auto, atomic or legacy"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(run(base + "--config '" + (dir / "api.conf").string() + "'", err), 2);
  EXPECT_NE(slurp(err).find("api.conf: [display] kms_api = 'fast': must be auto, atomic or legacy"), std::string::npos)
      << slurp(err);
}

TEST(RunCliGlTest, NoDisplayIsAClearErrorWithExitCode4) {
  if (fs::exists("/dev/dri")) GTEST_SKIP() << "this machine has /dev/dri; the no-display case needs one without";
  const fs::path dir = scratch();
  const fs::path err = dir / "kms.err";
  EXPECT_EQ(run("run --display kms --input stdin --data-dir '" + std::string(TALKFACE_BUILD_ASSETS_DIR) + "' < /dev/null", err), 4);
  EXPECT_NE(slurp(err).find("kms:"), std::string::npos) << slurp(err);
}

}  // namespace
