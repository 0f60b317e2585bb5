// FramePoints (platform/render/frame_points.hpp) on the default face: a frame of one key puts
// its labelled points exactly where face.json has them, placed into the output as the frame is
// (sizes, fit and fill); the head transform moves them as it moves the head; an in-between
// starts at one key's points, ends at the other's and passes near the straight line; the TSV
// has its header and columns; a point outside the mesh is refused with the key and the label.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "default_render_face.hpp"
#include "render/frame_points.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace talkface {
namespace {

using platform::render::FitMode;
using platform::render::FramePoints;
using platform::render::SourceOptions;

const platform::render::RenderFace& face() { return test::default_render_face(); }

struct Output {
  int width, height;
  FitMode fit;
};

void PrintTo(const Output& o, std::ostream* os) {
  *os << o.width << "x" << o.height << (o.fit == FitMode::Fit ? " fit" : " fill");
}

SourceOptions options(const Output& o) {
  SourceOptions so;
  so.width = o.width;
  so.height = o.height;
  so.fit = o.fit;
  return so;
}

// Face pixels to output pixels, as the renderers place a frame.
core::Vec2 placed(const Output& o, core::Vec2 p) {
  const auto pl =
      platform::gl::place(o.fit, face().face.width(), face().face.height(), o.width, o.height);
  return {p.x * pl.scale + pl.offset_x, p.y * pl.scale + pl.offset_y};
}

core::FrameDescription describe(std::initializer_list<core::KeyWeight> keys) {
  core::BlendState b;
  for (const core::KeyWeight& k : keys) b.keys[b.count++] = k;
  core::FrameDescription d;
  EXPECT_TRUE(core::FrameSampler(face().bank).describe(b, d));
  return d;
}

core::FeaturePoints compute(FramePoints& fp, const core::FrameDescription& d) {
  core::FeaturePoints p{};
  EXPECT_TRUE(fp.compute(d, p));
  return p;
}

std::uint16_t key(const char* name) {
  const int k = face().face.find_key(name);
  EXPECT_GE(k, 0) << name;
  return std::uint16_t(k);
}

std::string label(int i) { return std::string(core::feature_point_label(core::FeaturePoint(i))); }

class FramePointsOutput : public ::testing::TestWithParam<Output> {};

TEST_P(FramePointsOutput, OneKeyGivesItsLabelledPoints) {
  const Output o = GetParam();
  auto fp = FramePoints::create(face(), options(o));
  ASSERT_TRUE(fp.ok()) << fp.error().message;
  float worst = 0;
  for (std::size_t k = 0; k < face().face.keys.size(); ++k) {
    const core::FeaturePoints p =
        compute(fp.value(), describe({{std::uint16_t(k), core::kQ15One}}));
    for (int i = 0; i < core::kFeaturePointCount; ++i) {
      const core::Vec2 want = placed(o, face().face.keys[k].points[std::size_t(i)]);
      EXPECT_NEAR(p[std::size_t(i)].x, want.x, 0.01f)
          << face().face.keys[k].name << " " << label(i);
      EXPECT_NEAR(p[std::size_t(i)].y, want.y, 0.01f)
          << face().face.keys[k].name << " " << label(i);
      worst = std::max(
          {worst, std::abs(p[std::size_t(i)].x - want.x), std::abs(p[std::size_t(i)].y - want.y)});
    }
  }
  std::printf("%dx%d: every key's 17 points within %.5f px of its labels\n", o.width, o.height,
              double(worst));
}

// The head transform T moves every point as it moves the head (the feature points' triangles
// all have head weight 1): the points with T are T of the points without it, in face pixels.
TEST_P(FramePointsOutput, HeadTransformMovesThePointsAsTheHead) {
  const Output o = GetParam();
  auto fp = FramePoints::create(face(), options(o));
  ASSERT_TRUE(fp.ok()) << fp.error().message;
  const auto pl =
      platform::gl::place(o.fit, face().face.width(), face().face.height(), o.width, o.height);
  const core::HeadPose poses[] = {
      {0.035f, 0, 0, 0}, {-0.035f, 4.0f, -5.0f, 0.01f}, {0, -6.0f, 3.0f, -0.01f}};
  const std::uint16_t half = core::kQ15One / 2;
  const core::FrameDescription frames[] = {
      describe({{key("CM"), core::kQ15One}}), describe({{key("P"), half}, {key("AA"), half}}),
      describe({{key("AA"), 20000}, {key("IY"), 8000}, {key("TH"), 4768}})};
  float worst = 0, moved = 0;
  for (const core::HeadPose& pose : poses)
    for (core::FrameDescription d : frames) {
      const core::FeaturePoints still = compute(fp.value(), d);
      d.head = core::head_transform(pose, face().mesh.head_pivot);
      const core::FeaturePoints with_head = compute(fp.value(), d);
      for (int i = 0; i < core::kFeaturePointCount; ++i) {
        const core::Vec2 s = still[std::size_t(i)];
        const core::Vec2 in_face{(s.x - pl.offset_x) / pl.scale, (s.y - pl.offset_y) / pl.scale};
        const core::Vec2 want = placed(o, d.head.apply(in_face));
        const core::Vec2 got = with_head[std::size_t(i)];
        EXPECT_NEAR(got.x, want.x, 0.01f) << label(i);
        EXPECT_NEAR(got.y, want.y, 0.01f) << label(i);
        worst = std::max({worst, std::abs(got.x - want.x), std::abs(got.y - want.y)});
        moved = std::max(moved, std::hypot(got.x - s.x, got.y - s.y));
      }
    }
  EXPECT_GT(moved, 3.0f * pl.scale) << "the poses should move the points";
  std::printf("%dx%d: points moved up to %.2f px, within %.5f px of the head transform\n", o.width,
              o.height, double(moved), double(worst));
}

INSTANTIATE_TEST_SUITE_P(Sizes, FramePointsOutput,
                         ::testing::Values(Output{912, 512, FitMode::Fit},
                                           Output{1280, 720, FitMode::Fit},
                                           Output{640, 480, FitMode::Fit},
                                           Output{400, 400, FitMode::Fill},
                                           Output{321, 181, FitMode::Fill}));

// A transition A -> B: at c = 0 the points are A's, at c = 1 B's, and in between they stay near the
// straight line from A's to B's (the RBF meets its targets up to its regularisation, so not on it
// exactly).
TEST(FramePoints, InBetweenRunsFromOneKeyToTheOther) {
  auto fp = FramePoints::create(face(), SourceOptions{});
  ASSERT_TRUE(fp.ok()) << fp.error().message;
  const char* pairs[][2] = {{"CM", "AA"}, {"P", "AA"}, {"AA", "IY"}, {"F", "OW"}};
  float off_line = 0;
  for (const auto& pr : pairs) {
    const std::uint16_t a = key(pr[0]), b = key(pr[1]);
    const core::FeaturePoints& pa = face().face.keys[a].points;
    const core::FeaturePoints& pb = face().face.keys[b].points;
    for (int step = 0; step <= 8; ++step) {
      const auto cq = std::uint16_t(step * core::kQ15One / 8);
      const core::FeaturePoints p =
          compute(fp.value(), describe({{a, std::uint16_t(core::kQ15One - cq)}, {b, cq}}));
      const float c = float(cq) / float(core::kQ15One);
      for (int i = 0; i < core::kFeaturePointCount; ++i) {
        const std::size_t j = std::size_t(i);
        const float lx = pa[j].x + c * (pb[j].x - pa[j].x), ly = pa[j].y + c * (pb[j].y - pa[j].y);
        const float off = std::hypot(p[j].x - lx, p[j].y - ly);
        if (step == 0 || step == 8)
          EXPECT_LT(off, 0.01f) << face().face.keys[a].name << ">" << face().face.keys[b].name
                                << " " << label(i);
        else
          EXPECT_LT(off, 1.0f) << face().face.keys[a].name << ">" << face().face.keys[b].name
                               << " c " << c << " " << label(i);
        off_line = std::max(off_line, off);
      }
    }
  }
  std::printf("in-betweens: at most %.3f px off the straight line between the keys' points\n",
              double(off_line));
}

TEST(FramePoints, RefusesAPassOfAnotherFace) {
  auto fp = FramePoints::create(face(), SourceOptions{});
  ASSERT_TRUE(fp.ok()) << fp.error().message;
  core::FrameDescription d = describe({{0, core::kQ15One}});
  d.passes[0].key = std::uint16_t(face().face.keys.size());
  core::FeaturePoints p{};
  p[0] = {-7, -7};
  EXPECT_FALSE(fp.value().compute(d, p));
  EXPECT_EQ(p[0].x, -7.0f) << "untouched";
}

TEST(FramePoints, PointOutsideTheMeshIsRefusedByKeyAndLabel) {
  platform::render::RenderFace broken = face();
  const int aa = broken.face.find_key("AA");
  ASSERT_GE(aa, 0);
  broken.face.keys[std::size_t(aa)].points[std::size_t(core::FeaturePoint::Chin)] = {400.0f,
                                                                                     530.0f};
  auto fp = FramePoints::create(broken, SourceOptions{});
  ASSERT_FALSE(fp.ok());
  EXPECT_EQ(fp.error().message, "points: key AA: chin (400.00, 530.00) lies outside the mesh");
}

TEST(FramePointsTsv, HeaderNamesEveryLabelAndRowsHaveItsColumns) {
  const std::string header = platform::render::points_tsv_header();
  std::vector<std::string> cols;
  std::stringstream hs(header.substr(0, header.size() - 1));
  for (std::string c; std::getline(hs, c, '\t');) cols.push_back(c);
  ASSERT_EQ(cols.size(), 2u + 2u * core::kFeaturePointCount);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(cols[0], "frame");
  EXPECT_EQ(cols[1], "time_s");
  EXPECT_EQ(cols[2], "mouth_left_x");
  EXPECT_EQ(cols[3], "mouth_left_y");
  EXPECT_EQ(cols.back(), "nose_tip_y");
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    EXPECT_EQ(cols[std::size_t(2 + 2 * i)], label(i) + "_x");
    EXPECT_EQ(cols[std::size_t(3 + 2 * i)], label(i) + "_y");
  }
  core::FeaturePoints p{};
  for (int i = 0; i < core::kFeaturePointCount; ++i)
    p[std::size_t(i)] = {float(i) + 0.25f, 100.0f - float(i) / 8};
  std::string row;
  platform::render::append_points_tsv_row(row, 12, 0.4, p);
  const std::string start = "12\t0.400000\t0.250\t100.000\t1.250\t99.875\t";
  EXPECT_EQ(row.substr(0, start.size()), start);
  EXPECT_EQ(row.back(), '\n');
  EXPECT_EQ(std::count(row.begin(), row.end(), '\t'), long(cols.size() - 1));
}

}  // namespace
}  // namespace talkface
