#include "talkface/core/warp/fold_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "talkface/core/warp/displacement_bank.hpp"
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

// A sliver that the float map keeps (area ratio 0.06) but rounding to 1/16 px collapses: node 2
// sits 0.5 px above the base edge and moves 0.47 px towards it, rounded to 0.5 px. The grid
// repair moves one corner by whole steps so that nothing inverts, without folding the
// neighbour below the shared edge, and keeps every value on the grid.
struct RoundingFold {
  FaceMesh mesh;
  std::vector<Vec2> d;
  RoundingFold() {
    mesh.nodes = {{0, 0}, {10, 0}, {5, 0.5f}, {5, -10}};
    mesh.locks = {0, 0, 0, 0};
    mesh.triangles = {{0, 1, 2}, {0, 3, 1}};
    mesh.regions = {MeshRegion::Face, MeshRegion::Face};
    d = {{0, 0}, {0, 0}, {0, -0.47f}, {0, 0}};
  }
  std::vector<Vec2> rounded() const {
    std::vector<Vec2> q;
    for (const Vec2 v : d) {
      std::int16_t x = 0, y = 0;
      EXPECT_TRUE(to_q4(v.x, x) && to_q4(v.y, y));
      q.push_back({from_q4(x), from_q4(y)});
    }
    return q;
  }
};

bool on_grid(float v) { return v * kQ4One == std::round(v * kQ4One); }

TEST(FoldCheckTest, GridRepairUnfoldsWhatRoundingFolded) {
  RoundingFold c;
  ASSERT_EQ(count_inverted_triangles(c.mesh, c.d), 0) << "the float map does not fold";
  std::vector<Vec2> q = c.rounded();
  ASSERT_EQ(count_inverted_triangles(c.mesh, q), 1) << "rounding collapses the sliver";
  const std::vector<Vec2> before = q;
  EXPECT_EQ(unfold_on_grid(c.mesh, c.mesh.nodes, q), 0);
  EXPECT_EQ(count_inverted_triangles(c.mesh, q), 0);
  int moved = 0;
  for (std::size_t n = 0; n < q.size(); ++n) {
    EXPECT_TRUE(on_grid(q[n].x) && on_grid(q[n].y)) << n;
    const float step = std::max(std::abs(q[n].x - before[n].x), std::abs(q[n].y - before[n].y));
    EXPECT_LE(step, float(kGridRepairSteps) / kQ4One) << n;
    moved += step > 0;
  }
  EXPECT_EQ(moved, 1) << "one corner, one step";
  EXPECT_FLOAT_EQ(q[2].y, -7.0f / kQ4One) << "the sliver's apex goes back up by 1/16 px";
}

TEST(FoldCheckTest, GridRepairMovesAFeatureNodeOnlyWhenNothingElseCan) {
  RoundingFold c;
  c.mesh.feature_nodes[0] = 2;  // the apex carries a feature point: it keeps its displacement
  std::vector<Vec2> q = c.rounded();
  EXPECT_EQ(unfold_on_grid(c.mesh, c.mesh.nodes, q), 0);
  EXPECT_EQ(count_inverted_triangles(c.mesh, q), 0);
  EXPECT_FLOAT_EQ(q[2].y, -0.5f);
  // With the base's nodes locked in y (on the image border) only the apex can give way.
  RoundingFold locked;
  locked.mesh.feature_nodes[0] = 2;
  locked.mesh.locks = {kLockY, kLockY, 0, 0};
  q = locked.rounded();
  EXPECT_EQ(unfold_on_grid(locked.mesh, locked.mesh.nodes, q), 0);
  EXPECT_FLOAT_EQ(q[2].y, -7.0f / kQ4One);
}

TEST(FoldCheckTest, GridRepairReportsWhatItCannotUnfold) {
  // The apex crosses the base by 2 px: more than kGridRepairSteps steps of any one corner.
  RoundingFold c;
  c.d[2] = {0, -2.5f};
  std::vector<Vec2> q = c.rounded();
  ASSERT_EQ(count_inverted_triangles(c.mesh, q), 1);
  EXPECT_EQ(unfold_on_grid(c.mesh, c.mesh.nodes, q), 1);
  EXPECT_EQ(unfold_on_grid(c.mesh, c.mesh.nodes, q, 48), 0) << "48 steps = 3 px reach over it";
  EXPECT_EQ(count_inverted_triangles(c.mesh, q), 0);
}

TEST(FoldCheckTest, FoldOverCountIsWordedForOneAndMany) {
  EXPECT_EQ(fold_over_count(0), "0 fold-overs");
  EXPECT_EQ(fold_over_count(1), "1 fold-over");
  EXPECT_EQ(fold_over_count(3), "3 fold-overs");
}

}  // namespace
}  // namespace talkface::core
