// `talkface render` end to end on headless EGL: a whole sentence to Y4M, parsed back. The frame
// count is ceil(duration * fps) of the track, the header and every frame parse, the mouth
// moves between frames while speaking and is still at the end, the output is byte-identical
// when rendered twice (both renderers) and at --motion 0 whatever the seed, and bad arguments
// give their exit codes.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "face/face_loader.hpp"
#include "gl/gles2_renderer.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "video/png_writer.hpp"
#include "video/y4m_writer.hpp"

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace video = talkface::platform::video;

const char* kSentence = "Hello there, how are you today?";

std::string bin() {
  const char* env = std::getenv("TALKFACE_TEST_BIN");
  return env && *env ? env : TALKFACE_BIN;
}
std::string assets() { return TALKFACE_BUILD_ASSETS_DIR; }
std::string face_dir() { return assets() + "/faces/default"; }

fs::path scratch() { return talkface::test::scratch_dir("render_test"); }

// Runs the binary with `args` (already quoted), stdout to `out_file`, stderr to
// `out_file`.err (or nowhere); returns the exit code.
int run(const std::string& args, const std::string& out_file = "/dev/null",
        const std::string& binary = bin()) {
  return talkface::test::run_binary(binary, args, out_file,
                                    out_file == "/dev/null" ? out_file : out_file + ".err");
}

std::string common(const std::string& extra) {
  return "--data-dir '" + assets() + "' --face '" + face_dir() + "' --text \"" + kSentence + "\" " + extra;
}

using talkface::test::slurp;

// The track's duration as `talkface track` prints it (rounded to the millisecond).
double track_duration() {
  const fs::path out = scratch() / "track.json";
  EXPECT_EQ(run("track --data-dir '" + assets() + "' \"" + kSentence + "\"", out.string(), TALKFACE_BIN), 0);
  return nlohmann::json::parse(slurp(out))["metadata"]["duration"].get<double>();
}

// Mean absolute difference of the luma plane of two frames inside a rectangle.
double luma_diff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int x0, int y0,
                 int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) s += std::abs(int(a[std::size_t(y * w + x)]) - int(b[std::size_t(y * w + x)]));
  return s / double((x1 - x0) * (y1 - y0));
}

struct SizeCase {
  int w, h, fps;
};

void PrintTo(const SizeCase& c, std::ostream* os) { *os << c.w << "x" << c.h << "@" << c.fps; }

class RenderSentence : public ::testing::TestWithParam<SizeCase> {};

TEST_P(RenderSentence, FramesParseMouthMovesThenRests) {
  const SizeCase c = GetParam();
  const fs::path out = scratch() / ("s_" + std::to_string(c.w) + ".y4m");
  const fs::path sheet = scratch() / ("s_" + std::to_string(c.w) + ".png");
  ASSERT_EQ(run("render " + common("--out '" + out.string() + "' --size " + std::to_string(c.w) + "x" +
                                   std::to_string(c.h) + " --fps " + std::to_string(c.fps) + " --motion 0 --contact-sheet '" +
                                   sheet.string() + "'")),
            0);
  auto v = video::read_y4m(out.string());
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v.value().width, c.w);
  EXPECT_EQ(v.value().height, c.h);
  EXPECT_EQ(v.value().fps_num, c.fps);
  EXPECT_EQ(v.value().fps_den, 1);
  EXPECT_EQ(v.value().colorspace, "420jpeg");
  // ceil(duration * fps); the printed duration is rounded to 1 ms, so either neighbour of it.
  const double d = track_duration();
  const int frames = int(v.value().frames.size());
  const int fewest = int(std::ceil((d - 0.0005) * c.fps - 1e-9)), most = int(std::ceil((d + 0.0005) * c.fps - 1e-9));
  EXPECT_TRUE(frames == fewest || frames == most) << frames << " frames for " << d << " s at " << c.fps << " fps";

  // The mouth region of the default face, placed into the output as the renderer fits it.
  talkface::platform::face::FaceLoadOptions lo;
  lo.check_fold_overs = false;
  auto face = talkface::platform::face::load_face(face_dir(), lo);
  ASSERT_TRUE(face.ok()) << face.error().message;
  auto mesh = talkface::core::build_face_mesh(face.value());
  ASSERT_TRUE(mesh.ok());
  const auto pl = talkface::platform::gl::place(talkface::platform::gl::FitMode::Fit, face.value().width(),
                                                face.value().height(), c.w, c.h);
  const auto& m = mesh.value().mouth;
  const int rx0 = int(m.x0 * pl.scale + pl.offset_x), rx1 = int(m.x1 * pl.scale + pl.offset_x);
  const int ry0 = int(m.y0 * pl.scale + pl.offset_y), ry1 = int(m.y1 * pl.scale + pl.offset_y);
  ASSERT_LT(rx0, rx1);
  ASSERT_LT(ry0, ry1);
  // While speaking (the middle 60 % of the frames) the mouth moves between most frames.
  int moving = 0, total = 0;
  for (int i = frames / 5; i < frames * 4 / 5; ++i, ++total)
    moving += luma_diff(v.value().frames[std::size_t(i)], v.value().frames[std::size_t(i + 1)], c.w, rx0, ry0, rx1, ry1) > 0.5 ? 1 : 0;
  EXPECT_GT(moving, total * 2 / 3) << moving << " of " << total << " frame pairs moved";
  // At the end the face is at rest: the last two frames are equal in the mouth region (the head
  // still too: --motion 0).
  EXPECT_EQ(luma_diff(v.value().frames[std::size_t(frames - 2)], v.value().frames[std::size_t(frames - 1)], c.w, rx0,
                      ry0, rx1, ry1),
            0.0);
  // The contact sheet exists and is a PNG of tiles.
  auto s = video::read_png_rgba(sheet.string());
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_GT(s.value().width, 400);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RenderSentence,
                         ::testing::Values(SizeCase{320, 240, 25}, SizeCase{640, 360, 30}, SizeCase{256, 256, 60}));

struct RendererCase {
  const char* renderer;
};

class RenderDeterminism : public ::testing::TestWithParam<RendererCase> {};

TEST_P(RenderDeterminism, SameInputGivesIdenticalBytes) {
  const std::string r = GetParam().renderer;
  const fs::path a = scratch() / ("det_a_" + r + ".y4m"), b = scratch() / ("det_b_" + r + ".y4m");
  const fs::path pa = scratch() / ("png_a_" + r), pb = scratch() / ("png_b_" + r);
  const std::string opts = " --size 320x180 --fps 24 --renderer " + r;
  ASSERT_EQ(run("render " + common("--out '" + a.string() + "' --png-dir '" + pa.string() + "'" + opts)), 0);
  ASSERT_EQ(run("render " + common("--out '" + b.string() + "' --png-dir '" + pb.string() + "'" + opts)), 0);
  const std::string ya = slurp(a), yb = slurp(b);
  ASSERT_GT(ya.size(), 1000u);
  EXPECT_TRUE(ya == yb) << "Y4M differs between two runs";
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(pa)) {
    ++pngs;
    EXPECT_TRUE(slurp(e.path()) == slurp(pb / e.path().filename())) << e.path();
  }
  auto v = video::read_y4m(a.string());
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(pngs, int(v.value().frames.size()));
}

INSTANTIATE_TEST_SUITE_P(Renderers, RenderDeterminism, ::testing::Values(RendererCase{"gles2"}, RendererCase{"cpu"}),
                         [](const auto& p) { return std::string(p.param.renderer); });

// --motion 0 through the CLI: the seed, which makes every idle drift and gesture of the head,
// does not reach the frames (there is no switch that turns the head transform off: motion 0 is
// it; motion_zero_gl_test compares its frames with a face that has no head rig). With motion
// the seed does change them (checked on one renderer), so the comparison can fail.
class RenderMotionZero : public ::testing::TestWithParam<RendererCase> {};

TEST_P(RenderMotionZero, TheSeedDoesNotReachTheFrames) {
  const std::string r = GetParam().renderer;
  auto render = [&](const std::string& motion, int seed) {
    const fs::path out = scratch() / ("m" + motion + "_s" + std::to_string(seed) + "_" + r + ".y4m");
    EXPECT_EQ(run("render --data-dir '" + assets() + "' --face '" + face_dir() +
                  "' --text \"Hello there.\" --speech none --size 160x90 --fps 12 --renderer " + r +
                  " --motion " + motion + " --seed " + std::to_string(seed) + " --out '" + out.string() + "'"),
              0)
        << motion << " " << seed;
    return slurp(out);
  };
  const std::string still_1 = render("0", 1), still_99 = render("0", 99);
  ASSERT_GT(still_1.size(), 1000u);
  EXPECT_TRUE(still_1 == still_99) << "--motion 0 differs between seeds";
  if (r != "cpu") return;  // the seed reaches the head pose before either renderer
  const std::string lively_1 = render("1", 1), lively_99 = render("1", 99);
  ASSERT_EQ(lively_1.size(), still_1.size());
  EXPECT_FALSE(lively_1 == lively_99) << "--motion 1 does not depend on the seed";
  EXPECT_FALSE(lively_1 == still_1);
}

INSTANTIATE_TEST_SUITE_P(Renderers, RenderMotionZero, ::testing::Values(RendererCase{"gles2"}, RendererCase{"cpu"}),
                         [](const auto& p) { return std::string(p.param.renderer); });

struct BadCase {
  const char* name;
  const char* args;
  int exit_code;
};

class RenderBadArguments : public ::testing::TestWithParam<BadCase> {};

TEST_P(RenderBadArguments, GiveTheirExitCode) {
  const BadCase& c = GetParam();
  const fs::path out = scratch() / "bad.y4m";
  std::string args = c.args;
  for (auto [key, value] : {std::pair{std::string("@OUT"), out.string()}, std::pair{std::string("@ASSETS"), assets()},
                            std::pair{std::string("@FACE"), face_dir()}})
    for (std::size_t p; (p = args.find(key)) != std::string::npos;) args.replace(p, key.size(), value);
  EXPECT_EQ(run("render " + args), c.exit_code) << args;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RenderBadArguments,
    ::testing::Values(BadCase{"no_out", "--data-dir @ASSETS --text hi", 2},
                      BadCase{"bad_size", "--data-dir @ASSETS --face @FACE --text hi --out @OUT --size 0x5", 2},
                      BadCase{"bad_renderer", "--data-dir @ASSETS --face @FACE --text hi --out @OUT --renderer vulkan", 2},
                      BadCase{"no_face", "--data-dir @ASSETS --face /nonexistent --text hi --out @OUT", 3},
                      BadCase{"unwritable", "--data-dir @ASSETS --face @FACE --text hi --out /nonexistent/x.y4m", 5},
                      BadCase{"size_upper_case_x", "--data-dir @ASSETS --face /nonexistent --text hi --out @OUT --size 64X48", 3},
                      BadCase{"size_with_space", "--data-dir @ASSETS --face @FACE --text hi --out @OUT --size '64 x48'", 2}),
    [](const auto& p) { return std::string(p.param.name); });

// Outputs are checked before the slow start: a path that cannot be written fails at once, with
// the option, the path and the reason, exit 5, before the speech data, the face or EGL are
// touched. Each case also points --data-dir and --face at nothing (exit 3 if they were read
// first), and stderr must be the one error line: no "render: face" start-up line, no "egl:".
// Nothing is left behind and an existing output is not truncated.
struct EarlyCase {
  const char* name;
  const char* args;   ///< @DIR: a scratch folder holding `file` ("keep me") and `folder/`
  const char* error;  ///< the whole of stderr
};

void PrintTo(const EarlyCase& c, std::ostream* os) { *os << c.name; }

class RenderOutputsFirst : public ::testing::TestWithParam<EarlyCase> {};

TEST_P(RenderOutputsFirst, FailFastNamingThePath) {
  const EarlyCase& c = GetParam();
  const fs::path dir = scratch() / ("early_" + std::string(c.name));
  fs::remove_all(dir);
  fs::create_directories(dir / "folder");
  std::ofstream(dir / "file") << "keep me";
  const auto expand = [&](std::string s) {
    for (std::size_t p; (p = s.find("@DIR")) != std::string::npos;) s.replace(p, 4, dir.string());
    return s;
  };
  const fs::path log = dir.parent_path() / ("early_" + std::string(c.name) + ".log");
  EXPECT_EQ(run("render --data-dir /nonexistent --face /nonexistent --text hi " + expand(c.args), log.string()), 5);
  EXPECT_EQ(slurp(log.string() + ".err"), expand(c.error));
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"file", "folder"})) << "something was made or removed";
  EXPECT_EQ(slurp(dir / "file"), "keep me");
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RenderOutputsFirst,
    ::testing::Values(
        EarlyCase{"out_in_missing_folder", "--out @DIR/no/such/x.y4m",
                  "talkface render: --out @DIR/no/such/x.y4m: cannot create: folder @DIR/no/such does not exist\n"},
        EarlyCase{"out_is_a_folder", "--out @DIR/folder",
                  "talkface render: --out @DIR/folder: cannot write: it is a folder\n"},
        EarlyCase{"out_under_a_file", "--out @DIR/file/x.y4m",
                  "talkface render: --out @DIR/file/x.y4m: cannot create: Not a directory\n"},
        EarlyCase{"sheet_in_missing_folder", "--out @DIR/file --contact-sheet @DIR/no/s.png",
                  "talkface render: --contact-sheet @DIR/no/s.png: cannot create: folder @DIR/no does not exist\n"},
        EarlyCase{"png_dir_under_a_file", "--out @DIR/v.y4m --png-dir @DIR/file/frames",
                  "talkface render: --png-dir @DIR/file/frames: cannot create: Not a directory\n"},
        EarlyCase{"png_dir_is_a_file", "--out @DIR/v.y4m --png-dir @DIR/file",
                  "talkface render: --png-dir @DIR/file: cannot write into: it is not a folder\n"},
        EarlyCase{"points_in_missing_folder", "--out @DIR/v.y4m --points @DIR/no/such/p.tsv",
                  "talkface render: --points @DIR/no/such/p.tsv: cannot create: folder @DIR/no/such does not exist\n"},
        EarlyCase{"points_is_a_folder", "--out @DIR/v.y4m --points @DIR/folder",
                  "talkface render: --points @DIR/folder: cannot write: it is a folder\n"}),
    [](const auto& p) { return std::string(p.param.name); });

// Outputs that can be made pass the check and are not made by it: a face that fails to load
// (exit 3) leaves no empty video, contact sheet or frame folder behind.
TEST(RenderOutputsFirst, LaterFailureLeavesNoEmptyOutputs) {
  const fs::path dir = scratch() / "early_later_failure";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = scratch() / "early_later_failure.log";
  EXPECT_EQ(run("render --data-dir '" + assets() + "' --face /nonexistent --text hi --out '" + (dir / "v.y4m").string() +
                    "' --contact-sheet '" + (dir / "s.png").string() + "' --png-dir '" + (dir / "frames").string() + "'",
                log.string()),
            3);
  EXPECT_NE(slurp(log.string() + ".err").find("face /nonexistent"), std::string::npos) << slurp(log.string() + ".err");
  EXPECT_TRUE(fs::is_empty(dir)) << "an output was left behind";
}

// --size: one parser for render and run (tests/app/frame_size_test.cpp has the forms); render
// says the reason with the option and the text.
TEST(RenderSize, BadSizeSaysWhy) {
  const fs::path log = scratch() / "bad_size.log";
  EXPECT_EQ(run("render --data-dir '" + assets() + "' --text hi --out '" + (scratch() / "bs.y4m").string() + "' --size 1280x",
                log.string()),
            2);
  EXPECT_EQ(slurp(log.string() + ".err"),
            "talkface render: --size 1280x: height must be a whole number from 1 to 8192 (expected WxH, e.g. 1280x720)\n");
}

}  // namespace
