// `talkface render --points FILE.tsv` end to end (CPU renderer, no EGL): the header and the
// columns; with --motion 0 and co-articulation off, every frame that shows exactly one key
// (found by its pixels: the key's image placed as the CPU source places it) has that key's
// labelled points; with head motion on, every frame's points are the still frame's points moved
// by one rotation, scale and shift within the head transform's bounds. A --points path that
// cannot be written is among render_cli_gl_test's RenderOutputsFirst cases.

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
#include <sstream>
#include <string>
#include <vector>

#include "face/face_loader.hpp"
#include "gl/gles2_renderer.hpp"
#include "render/frame_source.hpp"
#include "talkface/core/head_pose.hpp"
#include "talkface/core/warp/head_rig.hpp"
#include "video/png_writer.hpp"

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace core = talkface::core;

const char* kText = "Hello there.";
constexpr int kWidth = 456, kHeight = 256;  // the default face (912x512) at half its size

std::string assets() { return TALKFACE_BUILD_ASSETS_DIR; }
std::string face_dir() { return assets() + "/faces/default"; }

fs::path scratch() { return talkface::test::scratch_dir("points_test"); }

// Runs the binary with `args` (already quoted), stderr to `err`; returns the exit code.
int run(const std::string& args, const std::string& err = "/dev/null") {
  return talkface::test::run_binary(TALKFACE_BIN, args, "/dev/null", err);
}

using talkface::test::slurp;

// Renders kText on the CPU at kWidth x kHeight with `extra` options and --points; the
// points file's path.
fs::path render_points(const std::string& name, const std::string& extra) {
  const fs::path points = scratch() / (name + ".tsv");
  EXPECT_EQ(run("render --data-dir '" + assets() + "' --face '" + face_dir() + "' --text \"" +
                kText + "\" --out /dev/null --renderer cpu --size " + std::to_string(kWidth) + "x" +
                std::to_string(kHeight) + " --points '" + points.string() + "' " + extra),
            0)
      << name;
  return points;
}

struct Row {
  int frame = 0;
  double time = 0;
  core::FeaturePoints points{};
};

// Parses the TSV, checking the header and every row's column count on the way.
std::vector<Row> read_points(const fs::path& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  std::string header = "frame\ttime_s";
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    const std::string l(core::feature_point_label(core::FeaturePoint(i)));
    header += "\t" + l + "_x\t" + l + "_y";
  }
  EXPECT_EQ(line, header);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, '\t');) cols.push_back(c);
    EXPECT_EQ(cols.size(), 2u + 2u * core::kFeaturePointCount) << "row " << rows.size();
    if (cols.size() != 2u + 2u * core::kFeaturePointCount) break;
    Row r;
    r.frame = std::stoi(cols[0]);
    r.time = std::stod(cols[1]);
    for (int i = 0; i < core::kFeaturePointCount; ++i)
      r.points[std::size_t(i)] = {std::stof(cols[std::size_t(2 + 2 * i)]),
                                  std::stof(cols[std::size_t(3 + 2 * i)])};
    rows.push_back(r);
  }
  return rows;
}

core::FaceModel load_default_face() {
  talkface::platform::face::FaceLoadOptions lo;
  lo.check_fold_overs = false;
  auto face = talkface::platform::face::load_face(face_dir(), lo);
  EXPECT_TRUE(face.ok()) << face.error().message;
  return face.ok() ? std::move(face).value() : core::FaceModel{};
}

TEST(RenderPoints, OneKeyFramesHaveThatKeysLabelledPoints) {
  const fs::path frames = scratch() / "one_key_frames";
  fs::remove_all(frames);
  const int fps = 60;
  const auto rows = read_points(render_points(
      "one_key", "--fps " + std::to_string(fps) + " --motion 0 --coarticulation off --png-dir '" +
                     frames.string() + "'"));
  const core::FaceModel face = load_default_face();
  ASSERT_FALSE(face.keys.empty());
  // Each key as the CPU source shows it alone at this size.
  std::vector<core::ImageRgba8> shown;
  for (const core::FaceKey& k : face.keys) {
    core::ImageRgba8 img(kWidth, kHeight);
    talkface::platform::render::place_image(k.image, talkface::platform::gl::FitMode::Fit,
                                            {0, 0, 0}, img);
    shown.push_back(std::move(img));
  }
  const auto pl = talkface::platform::gl::place(talkface::platform::gl::FitMode::Fit, face.width(),
                                                face.height(), kWidth, kHeight);
  int one_key = 0, not_rest = 0;
  float worst = 0;
  for (std::size_t f = 0; f < rows.size(); ++f) {
    EXPECT_EQ(rows[f].frame, int(f));
    EXPECT_NEAR(rows[f].time, double(f) / fps, 1e-6);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", int(f));
    auto png = talkface::platform::video::read_png_rgba((frames / name).string());
    ASSERT_TRUE(png.ok()) << png.error().message;
    for (std::size_t k = 0; k < shown.size(); ++k) {
      if (png.value().pixels != shown[k].pixels) continue;
      ++one_key;
      not_rest += face.keys[k].name != "CM";
      for (int i = 0; i < core::kFeaturePointCount; ++i) {
        const core::Vec2 label = face.keys[k].points[std::size_t(i)];
        const core::Vec2 got = rows[f].points[std::size_t(i)];
        EXPECT_NEAR(got.x, label.x * pl.scale + pl.offset_x, 0.01)
            << "frame " << f << " " << face.keys[k].name;
        EXPECT_NEAR(got.y, label.y * pl.scale + pl.offset_y, 0.01)
            << "frame " << f << " " << face.keys[k].name;
        worst = std::max({worst, std::abs(got.x - (label.x * pl.scale + pl.offset_x)),
                          std::abs(got.y - (label.y * pl.scale + pl.offset_y))});
      }
      break;
    }
  }
  EXPECT_EQ(int(std::distance(fs::directory_iterator(frames), fs::directory_iterator())),
            int(rows.size()));
  // The track starts and ends at rest (CM), so at least the first and the last frame.
  EXPECT_GE(one_key, 2);
  std::printf(
      "%zu frames, %d show one key (%d not CM); their points within %.4f px of the labels\n",
      rows.size(), one_key, not_rest, double(worst));
}

// Least squares fit of q = s R p + t over the 17 points (a = s cos, b = s sin); the largest
// distance of a point from its fitted place.
struct Similarity {
  double a = 1, b = 0, tx = 0, ty = 0, residual = 0;
  core::Vec2 apply(core::Vec2 p) const {
    return {float(a * p.x - b * p.y + tx), float(b * p.x + a * p.y + ty)};
  }
};

Similarity fit(const core::FeaturePoints& from, const core::FeaturePoints& to) {
  double mx = 0, my = 0, nx = 0, ny = 0;
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    mx += from[std::size_t(i)].x, my += from[std::size_t(i)].y;
    nx += to[std::size_t(i)].x, ny += to[std::size_t(i)].y;
  }
  mx /= core::kFeaturePointCount, my /= core::kFeaturePointCount;
  nx /= core::kFeaturePointCount, ny /= core::kFeaturePointCount;
  double sa = 0, sb = 0, ss = 0;
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    const double px = from[std::size_t(i)].x - mx, py = from[std::size_t(i)].y - my;
    const double qx = to[std::size_t(i)].x - nx, qy = to[std::size_t(i)].y - ny;
    sa += px * qx + py * qy;
    sb += px * qy - py * qx;
    ss += px * px + py * py;
  }
  Similarity s;
  s.a = sa / ss;
  s.b = sb / ss;
  s.tx = nx - (s.a * mx - s.b * my);
  s.ty = ny - (s.b * mx + s.a * my);
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    const core::Vec2 q = s.apply(from[std::size_t(i)]);
    s.residual = std::max(s.residual, std::hypot(double(q.x - to[std::size_t(i)].x),
                                                 double(q.y - to[std::size_t(i)].y)));
  }
  return s;
}

TEST(RenderPoints, HeadMotionMovesThemAsOneHeadTransform) {
  const auto still = read_points(render_points("still", "--fps 30 --motion 0"));
  const auto moving = read_points(render_points("moving", "--fps 30 --motion 1"));
  ASSERT_EQ(still.size(), moving.size());
  ASSERT_GT(still.size(), 20u);
  const core::FaceModel face = load_default_face();
  const auto head = core::head_region(face);
  ASSERT_TRUE(head.has_value());
  const auto pl = talkface::platform::gl::place(talkface::platform::gl::FitMode::Fit, face.width(),
                                                face.height(), kWidth, kHeight);
  const core::Vec2 pivot{head->pivot.x * pl.scale + pl.offset_x,
                         head->pivot.y * pl.scale + pl.offset_y};
  const double max_shift = std::sqrt(2.0) * core::kHeadMaxShiftFraction * head->height * pl.scale;
  double worst_residual = 0, most_moved = 0, most_roll = 0;
  for (std::size_t f = 0; f < still.size(); ++f) {
    const Similarity s = fit(still[f].points, moving[f].points);
    // The head transform rotates, scales and shifts every point by one transform: what is
    // left after the fit is the TSV's rounding (0.0005 px) and float error.
    EXPECT_LT(s.residual, 0.01) << "frame " << f;
    const double roll = std::atan2(s.b, s.a), scale = std::hypot(s.a, s.b);
    EXPECT_LE(std::abs(roll), core::kHeadMaxRollDegrees * M_PI / 180.0 + 1e-4) << "frame " << f;
    EXPECT_LE(std::abs(scale - 1.0), core::kHeadMaxScale + 1e-4) << "frame " << f;
    const core::Vec2 moved = s.apply(pivot);
    EXPECT_LE(std::hypot(moved.x - pivot.x, moved.y - pivot.y), max_shift + 0.01) << "frame " << f;
    worst_residual = std::max(worst_residual, s.residual);
    most_roll = std::max(most_roll, std::abs(roll));
    for (int i = 0; i < core::kFeaturePointCount; ++i)
      most_moved = std::max(
          most_moved,
          std::hypot(
              double(moving[f].points[std::size_t(i)].x - still[f].points[std::size_t(i)].x),
              double(moving[f].points[std::size_t(i)].y - still[f].points[std::size_t(i)].y)));
  }
  EXPECT_GT(most_moved, 0.5) << "--motion 1 should move the head";
  std::printf(
      "%zu frames: points moved up to %.2f px (roll up to %.2f deg), at most %.4f px off one "
      "similarity\n",
      still.size(), most_moved, most_roll * 180.0 / M_PI, worst_residual);
}

}  // namespace
