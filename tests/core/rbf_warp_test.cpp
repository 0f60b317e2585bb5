#include "talkface/core/warp/rbf_warp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/warp_metrics.hpp"
#include "warp_fixture.hpp"

namespace talkface::core {
namespace {

using test::basic_face;
using test::basic_mesh;

// Every candidate of the kernel table: each must keep identity and corners exact.
std::vector<WarpSettings> all_candidates() {
  std::vector<WarpSettings> out{WarpSettings{}, WarpSettings::paper()};
  for (RbfKernel k : {RbfKernel::GaussianPaper, RbfKernel::GaussianNearest, RbfKernel::ThinPlate})
    for (RbfUnits u : {RbfUnits::Pixels, RbfUnits::Normalized})
      for (bool affine : {false, true}) {
        WarpSettings s;
        s.kernel = k;
        s.units = u;
        s.affine = affine;
        s.repair_folds = false;
        out.push_back(s);
      }
  return out;
}

TEST(RbfWarpTest, IdentityTransitionMovesNothing) {
  const FaceModel& face = basic_face();
  for (const WarpSettings& s : all_candidates())
    for (int a = 0; a < static_cast<int>(face.keys.size()); ++a) {
      auto warp = RbfWarp::solve(face, a, a, s);
      ASSERT_TRUE(warp.ok()) << warp.error().message;
      for (int y = 0; y <= 512; y += 32)
        for (int x = 0; x <= 512; x += 32) {
          const Vec2 d = warp.value().displacement({float(x), float(y)});
          EXPECT_EQ(d.x, 0.0f) << describe(s);
          EXPECT_EQ(d.y, 0.0f) << describe(s);
        }
      auto nodes = pair_displacements(face, basic_mesh(), a, a, s);
      ASSERT_TRUE(nodes.ok());
      for (const Vec2& d : nodes.value()) EXPECT_EQ(d.x == 0 && d.y == 0, true);
    }
}

TEST(RbfWarpTest, CornersNeverMove) {
  const FaceModel& face = basic_face();
  const FaceMesh& mesh = basic_mesh();
  const Vec2 corners[4] = {{0, 0}, {512, 0}, {0, 512}, {512, 512}};
  for (const WarpSettings& s : all_candidates())
    for (const auto& [a, b] : test::ordered_pairs()) {
      auto d = pair_displacements(face, mesh, a, b, s);
      ASSERT_TRUE(d.ok()) << d.error().message;
      for (int n = 0; n < mesh.node_count(); ++n)
        for (const Vec2& c : corners)
          if (mesh.nodes[n].x == c.x && mesh.nodes[n].y == c.y) {
            EXPECT_EQ(d.value()[n].x, 0.0f);
            EXPECT_EQ(d.value()[n].y, 0.0f);
          }
    }
  // And the bank stores exact zeros there.
  const DisplacementBank& bank = test::basic_bank();
  for (const auto& [a, b] : test::ordered_pairs())
    for (int n = 0; n < mesh.node_count(); ++n)
      if ((mesh.locks[n] & kLockX) && (mesh.locks[n] & kLockY)) {
        EXPECT_EQ(bank.pair(a, b)[2 * n], 0);
        EXPECT_EQ(bank.pair(a, b)[2 * n + 1], 0);
      }
}

// The default kernel reaches the feature points (c = 1) and the two passes agree mid-way
// (c = 0.5), on the RBF, for every transition.
struct Bound {
  const char* what;
  float limit;
  std::function<float(const WarpMetrics&)> get;
};

TEST(RbfWarpTest, DefaultKernelMeetsTheTableBounds) {
  const std::vector<Bound> bounds{
      {"feature-point error at c=1", 1.0f, [](const WarpMetrics& m) { return m.rbf_error; }},
      {"misalignment at c=0.5", 1.5f, [](const WarpMetrics& m) { return m.rbf_misalign; }},
      {"fold-overs", 0.0f, [](const WarpMetrics& m) { return float(m.folds); }},
      // What a viewer sees is the mesh: where A's and B's warped meshes put the same point.
      {"lip error at c=1 through the mesh", 1.0f, [](const WarpMetrics& m) { return m.mesh_error_lips; }},
      {"lip misalignment at c=0.5 through the mesh", 1.5f, [](const WarpMetrics& m) { return m.mesh_misalign_lips; }},
      {"chin/jaw misalignment at c=0.5 through the mesh", 1.5f, [](const WarpMetrics& m) { return m.mesh_misalign_jaw; }},
      // All 17 points, the forehead, temples, cheeks and nose (head shifts) included.
      {"every point's error at c=1 through the mesh", 1.0f, [](const WarpMetrics& m) { return m.mesh_error_all; }},
      {"every point's misalignment at c=0.5 through the mesh", 1.5f, [](const WarpMetrics& m) { return m.mesh_misalign_all; }},
  };
  const FaceModel& face = basic_face();
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      auto m = measure_transition(face, basic_mesh(), a, b, WarpSettings{});
      ASSERT_TRUE(m.ok()) << m.error().message;
      for (const Bound& bd : bounds)
        EXPECT_LE(bd.get(m.value()), bd.limit)
            << bd.what << " " << face.keys[a].name << "<->" << face.keys[b].name;
    }
}

// Bad input: a clear error naming the key and the point, never a map with NaN in it.
struct BadCase {
  const char* name;
  std::function<void(FaceModel&, WarpSettings&)> spoil;
  std::vector<std::string> message_has;
};

TEST(RbfWarpTest, BadInputIsRefusedWithItsKeyAndPointNamed) {
  const float nan = std::nanf("");
  const std::vector<BadCase> cases{
      {"coincident points",
       [](FaceModel& f, WarpSettings&) {
         f.keys[1].points[int(FeaturePoint::LowerLipTop)] = f.keys[1].points[int(FeaturePoint::UpperLipBottom)];
       },
       {"'AA'", "upper_lip_bottom", "lower_lip_top", "coincide"}},
      {"point outside the image",
       [](FaceModel& f, WarpSettings&) { f.keys[2].points[int(FeaturePoint::Chin)].y = 600; },
       {"'OW'", "chin", "outside"}},
      {"negative coordinate",
       [](FaceModel& f, WarpSettings&) { f.keys[3].points[int(FeaturePoint::CheekLeft)].x = -1; },
       {"'IY'", "cheek_left", "outside"}},
      {"NaN point",
       [nan](FaceModel& f, WarpSettings&) { f.keys[0].points[int(FeaturePoint::NoseTip)].x = nan; },
       {"'CM'", "nose_tip"}},
      {"keys of different sizes",
       [](FaceModel& f, WarpSettings&) { f.keys[2].image = ImageRgba8(256, 512); },
       {"'OW'", "256x512", "'CM'", "512x512"}},
      {"point on a corner",
       [](FaceModel& f, WarpSettings&) { f.keys[1].points[int(FeaturePoint::Forehead)] = {0, 0}; },
       {"'AA'", "forehead", "corner_top_left", "coincide"}},
      {"singular H (very wide kernels, no regulariser)",
       [](FaceModel&, WarpSettings& s) {
         s = WarpSettings::paper();
         s.units = RbfUnits::Normalized;
         s.lambda = 0;
       },
       {"'CM'", "singular", "point "}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    FaceModel face = basic_face();
    WarpSettings s;
    c.spoil(face, s);
    auto bank = DisplacementBank::build(face, basic_mesh(), s);
    ASSERT_FALSE(bank.ok());
    for (const std::string& part : c.message_has)
      EXPECT_NE(bank.error().message.find(part), std::string::npos) << bank.error().message;
    auto folds = count_fold_overs(face, 0, 1, s);
    EXPECT_FALSE(folds.ok());
  }
}

TEST(RbfWarpTest, GoodFaceValidates) {
  EXPECT_TRUE(validate_face(basic_face()).ok());
  FaceModel empty;
  EXPECT_FALSE(validate_face(empty).ok());
}

}  // namespace
}  // namespace talkface::core
