#include "talkface/core/warp/displacement_bank.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "talkface/core/warp/fold_check.hpp"
#include "warp_fixture.hpp"

namespace talkface::core {
namespace {

// The batched, quantised bank agrees with the float reference path (one RBF per pair, evaluated
// node by node) within the format's resolution, 1/16 px, for every pair and several kernels.
TEST(DisplacementBankTest, FixedAgreesWithFloatWithinOneSixteenthPixel) {
  const FaceModel& face = test::basic_face();
  const FaceMesh& mesh = test::basic_mesh();
  WarpSettings tps;
  tps.kernel = RbfKernel::ThinPlate;
  tps.repair_folds = true;
  for (const WarpSettings& s : {WarpSettings{}, WarpSettings::paper(), tps}) {
    auto bank = DisplacementBank::build(face, mesh, s);
    ASSERT_TRUE(bank.ok()) << bank.error().message;
    float worst = 0;
    for (const auto& [a, b] : test::ordered_pairs()) {
      auto ref = pair_displacements(face, mesh, a, b, s);
      ASSERT_TRUE(ref.ok());
      const auto q = bank.value().pair(a, b);
      for (int n = 0; n < mesh.node_count(); ++n) {
        worst = std::max(worst, std::abs(from_q4(q[std::size_t(2 * n)]) - ref.value()[std::size_t(n)].x));
        worst = std::max(worst, std::abs(from_q4(q[std::size_t(2 * n + 1)]) - ref.value()[std::size_t(n)].y));
      }
    }
    EXPECT_LE(worst, 1.0f / 16) << describe(s);
  }
}

TEST(DisplacementBankTest, PairIndexCoversEveryOrderedPairOnce) {
  for (int k : {2, 4, 27}) {
    const auto shapes = test::many_shapes(k);
    const FaceModel face = test::make_test_face(256, shapes, false);
    auto mesh = build_face_mesh(face);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    auto bank = DisplacementBank::build(face, mesh.value(), WarpSettings{});
    ASSERT_TRUE(bank.ok()) << bank.error().message;
    std::set<int> seen;
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b)
        if (a != b) seen.insert(bank.value().pair_index(a, b));
    EXPECT_EQ(int(seen.size()), k * (k - 1));
    EXPECT_EQ(*seen.begin(), 0);
    EXPECT_EQ(*seen.rbegin(), k * (k - 1) - 1);
    EXPECT_EQ(bank.value().bytes(), DisplacementBank::bytes_for(k, mesh.value().node_count()));
  }
}

struct Q4Case {
  float px;
  bool fits;
  std::int16_t q;
};

TEST(DisplacementBankTest, Q4FormatRoundsAndRefusesOverflow) {
  const std::vector<Q4Case> cases{{0, true, 0},          {1, true, 16},         {-1.5f, true, -24},
                                  {0.03f, true, 0},      {0.04f, true, 1},      {2047.9f, true, 32766},
                                  {2048.1f, false, 0},   {-2048, true, -32768}, {std::nanf(""), false, 0}};
  for (const Q4Case& c : cases) {
    std::int16_t q = 0;
    EXPECT_EQ(to_q4(c.px, q), c.fits) << c.px;
    if (c.fits) {
      EXPECT_EQ(q, c.q) << c.px;
    }
  }
}

TEST(DisplacementBankTest, MemoryFor27KeysWithDefaultMeshes) {
  const auto shapes = test::many_shapes(27);
  const FaceModel face = test::make_test_face(512, shapes, false);
  auto mesh = build_face_mesh(face);
  ASSERT_TRUE(mesh.ok());
  auto bank = DisplacementBank::build(face, mesh.value(), WarpSettings{});
  ASSERT_TRUE(bank.ok()) << bank.error().message;
  const std::size_t bytes = bank.value().bytes();
  EXPECT_EQ(bytes, std::size_t(27 * 26) * std::size_t(mesh.value().node_count()) * 4);
  EXPECT_EQ(bank.value().folds(), 0);
  std::printf("27 keys, %d nodes: %zu bytes (%.1f KiB) of Q12.4 displacements\n",
              mesh.value().node_count(), bytes, double(bytes) / 1024);
}

}  // namespace
}  // namespace talkface::core
