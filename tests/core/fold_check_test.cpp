#include "talkface/core/warp/fold_check.hpp"

#include <gtest/gtest.h>

#include "warp_fixture.hpp"

namespace talkface::core {
namespace {

using test::basic_face;

// A triangle whose area is positive at c = 0 and c = 1 but negative in between: the exact
// quadratic test must see it, sampling the ends would not.
struct TriCase {
  const char* name;
  std::array<Vec2, 3> p, d;
  bool folds;
};

TEST(FoldCheckTest, DecidesEveryCInZeroOne) {
  const std::vector<TriCase> cases{
      {"rigid", {{{0, 0}, {10, 0}, {0, 10}}}, {{{5, 5}, {5, 5}, {5, 5}}}, false},
      {"inverts at c=1", {{{0, 0}, {10, 0}, {0, 10}}}, {{{0, 0}, {0, 0}, {0, -20}}}, true},
      {"collapses exactly at c=1", {{{0, 0}, {10, 0}, {0, 10}}}, {{{0, 0}, {0, 0}, {0, -10}}}, true},
      // A(c) = (10 - 20c)^2 - 1: 99 at both ends, -1 at c = 0.5.
      {"inverts only mid-way", {{{0, 0}, {10, 1}, {1, 10}}}, {{{0, 0}, {-20, 0}, {0, -20}}}, true},
      {"collapses only mid-way", {{{0, 0}, {10, 0}, {0, 10}}}, {{{0, 0}, {-20, 0}, {0, -20}}}, true},
      {"stretch", {{{0, 0}, {10, 0}, {0, 10}}}, {{{0, 0}, {30, 0}, {0, 30}}}, false},
      {"shear", {{{0, 0}, {10, 0}, {0, 10}}}, {{{0, 0}, {0, 0}, {9, 0}}}, false},
  };
  for (const TriCase& c : cases) {
    FaceMesh m;
    m.nodes = {c.p[0], c.p[1], c.p[2]};
    m.locks = {0, 0, 0};
    m.triangles = {{0, 1, 2}};
    m.regions = {MeshRegion::Face};
    const std::vector<Vec2> d{c.d[0], c.d[1], c.d[2]};
    EXPECT_EQ(count_inverted_triangles(m, d), c.folds ? 1 : 0) << c.name;
  }
  // The ends of the mid-way case are fine: only the exact test sees it.
  const Vec2 p0{0, 0}, p1{10, 1}, p2{1, 10};
  EXPECT_GT(signed_area2(p0, p1, p2), 0.0f);
  EXPECT_GT(signed_area2(p0, {p1.x - 20, p1.y}, {p2.x, p2.y - 20}), 0.0f);
  EXPECT_NEAR(min_area_ratio(p0, p1, p2, {0, 0}, {-20, 0}, {0, -20}), -1.0f / 99.0f, 1e-5f);
}

TEST(FoldCheckTest, DefaultKernelNeverFoldsTheTestFace) {
  auto summary = check_fold_overs(basic_face(), WarpSettings{});
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary.value().pairs_checked, 12);
  EXPECT_EQ(summary.value().triangles_folded, 0) << summary.value().message(basic_face());
  for (const auto& [a, b] : test::ordered_pairs()) {
    auto n = count_fold_overs(basic_face(), a, b, WarpSettings{});
    ASSERT_TRUE(n.ok());
    EXPECT_EQ(n.value(), 0) << a << "->" << b;
  }
  // The bank's quantised maps do not fold either.
  EXPECT_EQ(test::basic_bank().folds(), 0);
}

// The check can fail: the paper's kernel in pixels folds on this face (docs/warp.md), and the
// summary names the pairs.
TEST(FoldCheckTest, PaperKernelInPixelsFoldsAndIsNamed) {
  auto summary = check_fold_overs(basic_face(), WarpSettings::paper());
  ASSERT_TRUE(summary.ok());
  EXPECT_GT(summary.value().triangles_folded, 0);
  const std::string msg = summary.value().message(basic_face());
  EXPECT_NE(msg.find("->"), std::string::npos) << msg;
  EXPECT_NE(msg.find("AA"), std::string::npos) << msg;
}

TEST(FoldCheckTest, RepairRemovesFoldsOfThePaperKernel) {
  const FaceMesh& mesh = test::basic_mesh();
  WarpSettings s = WarpSettings::paper();
  int before = 0, after = 0;
  for (const auto& [a, b] : test::ordered_pairs()) {
    auto d = pair_displacements(basic_face(), mesh, a, b, s);
    ASSERT_TRUE(d.ok());
    before += count_inverted_triangles(mesh, mesh.rest(a), d.value());
    const int left = repair_folds(mesh, mesh.rest(a), d.value(), 400);
    EXPECT_EQ(left, count_inverted_triangles(mesh, mesh.rest(a), d.value()));
    after += left;
  }
  EXPECT_GT(before, 0);
  EXPECT_EQ(after, 0);
}

}  // namespace
}  // namespace talkface::core
