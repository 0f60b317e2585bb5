#include "talkface/core/warp/face_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <span>

#include "talkface/core/warp/cpu_renderer.hpp"
#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/frame_sampler.hpp"
#include "talkface/core/warp/pass_spread.hpp"
#include "warp_fixture.hpp"

namespace talkface::core {
namespace {

using test::basic_face;

struct GridCase {
  GridSettings grid;
  int size;
};

// Cell counts are configurable; every mesh tiles the image exactly with counter-clockwise
// triangles and holds the mouth grid's (cols+1)(rows+1) nodes.
TEST(FaceMeshTest, TilesTheImageForEveryGrid) {
  const std::vector<GridCase> cases{
      {{3, 4, 14, 13, 0.06f}, 512}, {{3, 4, 14, 13, 0.06f}, 256}, {{1, 1, 4, 4, 0.06f}, 256},
      {{6, 8, 20, 18, 0.03f}, 512}, {{3, 4, 14, 13, 0.25f}, 256}, {{2, 2, 7, 5, 0.0f}, 512}, {{3, 4, 14, 13, 0.06f, false}, 512},
  };
  for (const GridCase& c : cases) {
    const FaceModel face = test::make_test_face(c.size, test::basic_shapes(), false);
    auto mesh = build_face_mesh(face, c.grid);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    const FaceMesh& m = mesh.value();
    double area = 0;
    for (const auto& t : m.triangles) {
      const float a2 = signed_area2(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
      EXPECT_GT(a2, 0.0f);
      area += a2 / 2;
    }
    EXPECT_NEAR(area, double(c.size) * c.size, 1e-2 * c.size);
    EXPECT_EQ(m.mouth_node_end - m.mouth_node_begin, (c.grid.mouth_cols + 1) * (c.grid.mouth_rows + 1));
    // The mouth region holds every lip point of every key.
    for (const FaceKey& k : face.keys)
      for (int i = 0; i < kLipPointCount; ++i) {
        EXPECT_GE(k.points[i].x, m.mouth.x0);
        EXPECT_LE(k.points[i].x, m.mouth.x1);
        EXPECT_GE(k.points[i].y, m.mouth.y0);
        EXPECT_LE(k.points[i].y, m.mouth.y1);
      }
    // Rasterised at rest, every pixel is covered exactly once: the reference layout and every
    // key's own layout, whose triangles are all counter-clockwise too.
    std::vector<std::span<const Vec2>> layouts{m.nodes};
    for (int k = 0; k < static_cast<int>(face.keys.size()); ++k) layouts.push_back(m.rest(k));
    for (const auto& rest : layouts) {
      std::vector<std::int16_t> q(std::size_t(2 * m.node_count()));
      for (int n = 0; n < m.node_count(); ++n) {
        ASSERT_TRUE(to_q4(rest[n].x, q[std::size_t(2 * n)]));
        ASSERT_TRUE(to_q4(rest[n].y, q[std::size_t(2 * n + 1)]));
      }
      for (const auto& t : m.triangles) EXPECT_GT(signed_area2(rest[t[0]], rest[t[1]], rest[t[2]]), 0.0f);
      std::vector<std::uint8_t> counts(std::size_t(c.size) * std::size_t(c.size));
      rasterize_coverage(m, q, c.size, c.size, counts);
      for (std::uint8_t v : counts) ASSERT_EQ(v, 1);
    }
  }
}

// With the paper's cell counts the layout is feature-aware: all 17 feature points are nodes of
// every key's mesh (within the 1/32 px of the Q12.4 snap): the lip, jaw and chin points in the
// mouth grid, the forehead, temples, cheeks and nose tip inserted into the face grid. In each
// key's own layout (GridSettings::warp_layouts off) every other node outside the mouth grid's
// interior (the face grid, the frame, the mouth grid's ring) is the same in every key.
TEST(FaceMeshTest, FeaturePointsAreNodesOfEveryKeysMesh) {
  const FaceModel& face = basic_face();
  const FaceMesh& m = test::basic_mesh();
  ASSERT_TRUE(m.feature_aware());
  std::vector<char> is_feature(std::size_t(m.node_count()), 0);
  for (int k = 0; k < static_cast<int>(face.keys.size()); ++k)
    for (int fi = 0; fi < kFeaturePointCount; ++fi) {
      const auto f = static_cast<FeaturePoint>(fi);
      const int n = m.feature_nodes[std::size_t(f)];
      ASSERT_GE(n, 0) << feature_point_label(f);
      is_feature[std::size_t(n)] = 1;
      const Vec2 p = face.keys[std::size_t(k)].points[std::size_t(f)], q = m.rest(k)[std::size_t(n)];
      EXPECT_LE(std::abs(p.x - q.x), 1.0f / 32) << face.keys[std::size_t(k)].name << " " << feature_point_label(f);
      EXPECT_LE(std::abs(p.y - q.y), 1.0f / 32) << face.keys[std::size_t(k)].name << " " << feature_point_label(f);
    }
  GridSettings own_grid = face.grid;
  own_grid.warp_layouts = false;
  const FaceMesh own = build_face_mesh(face, own_grid).value();
  EXPECT_EQ(own.layout_reference_key, -1);
  const int mc = face.grid.mouth_cols, mr = face.grid.mouth_rows;
  for (int n = 0; n < own.node_count(); ++n) {
    const int i = (n - m.mouth_node_begin) % (mc + 1), j = (n - m.mouth_node_begin) / (mc + 1);
    const bool mouth_inside = n >= m.mouth_node_begin && n < m.mouth_node_end && i > 0 && i < mc && j > 0 && j < mr;
    if (mouth_inside || is_feature[std::size_t(n)]) continue;
    for (int k = 0; k < static_cast<int>(face.keys.size()); ++k) {
      EXPECT_EQ(own.rest(k)[std::size_t(n)].x, own.nodes[std::size_t(n)].x);
      EXPECT_EQ(own.rest(k)[std::size_t(n)].y, own.nodes[std::size_t(n)].y);
    }
  }
  // The inserted nodes come after the two grids' nodes, one per point outside the mouth grid.
  EXPECT_EQ(m.head_node_begin - m.mouth_node_end, 6);
  // A grid too small for the anchors stays regular: one layout for every key.
  GridSettings small = face.grid;
  small.mouth_cols = 7;
  small.mouth_rows = 5;
  auto regular = build_face_mesh(face, small);
  ASSERT_TRUE(regular.ok());
  EXPECT_FALSE(regular.value().feature_aware());
  // Asked not to, the face grid carries no feature point: only the 11 of the mouth grid.
  GridSettings plain = face.grid;
  plain.face_point_nodes = false;
  auto coarse = build_face_mesh(face, plain);
  ASSERT_TRUE(coarse.ok());
  int carried = 0;
  for (const int n : coarse.value().feature_nodes) carried += n >= 0;
  EXPECT_EQ(carried, 11);
  EXPECT_EQ(coarse.value().head_node_begin, coarse.value().mouth_node_end);
}

// A key whose warped layout would fold at rest (AA's chin raised 60 px: the warp from the
// reference key carries the nodes below the mouth over the chin's) makes every key keep its own
// layout, with a note that names the key; the mesh is then the one built with warp_layouts off.
TEST(FaceMeshTest, AWarpedLayoutInvertedAtRestLeavesEveryKeyItsOwn) {
  FaceModel face = basic_face();
  const int aa = face.find_key("AA");
  ASSERT_GE(aa, 0);
  face.keys[std::size_t(aa)].points[std::size_t(FeaturePoint::Chin)].y -= 60;
  const FaceMesh m = build_face_mesh(face, face.grid).value();
  EXPECT_EQ(m.layout_reference_key, -1);
  EXPECT_NE(m.layout_note.find("key 'AA'"), std::string::npos) << m.layout_note;
  EXPECT_NE(m.layout_note.find("inverted at rest; each key keeps its own"), std::string::npos)
      << m.layout_note;
  GridSettings own_grid = face.grid;
  own_grid.warp_layouts = false;
  const FaceMesh own = build_face_mesh(face, own_grid).value();
  ASSERT_EQ(m.node_count(), own.node_count());
  for (int k = 0; k < static_cast<int>(face.keys.size()); ++k) {
    const auto rest = m.rest(k), own_rest = own.rest(k);
    for (int n = 0; n < m.node_count(); ++n) {
      EXPECT_EQ(rest[n].x, own_rest[n].x) << face.keys[std::size_t(k)].name << " node " << n;
      EXPECT_EQ(rest[n].y, own_rest[n].y) << face.keys[std::size_t(k)].name << " node " << n;
    }
  }
  // Each key's own layout is valid at rest: no triangle of it inverted.
  for (int k = 0; k < static_cast<int>(face.keys.size()); ++k) {
    const auto rest = m.rest(k);
    for (const auto& t : m.triangles)
      EXPECT_GT(signed_area2(rest[t[0]], rest[t[1]], rest[t[2]]), 0.f)
          << face.keys[std::size_t(k)].name;
  }
}

// By default the layouts follow the warp (face_mesh.hpp): the reference key CM keeps its own,
// every other key's node is CM's moved by the transition CM -> k as the bank computes it
// (pair_displacements, snapped to 1/16 px), except its own lip block and its feature points,
// which sit on its own points; border nodes stay on the border; the topology is the same.
// Then the two passes of a pair put the nodes nearer one place than with the keys' own layouts
// (core::PassSpread; measured on this face's 12 ordered pairs: largest 33.19 -> 23.38 px, none
// within 3.5 px either way: its keys move far more than the default face's).
TEST(FaceMeshTest, KeyLayoutsFollowTheWarpFromTheReferenceKey) {
  const FaceModel& face = basic_face();
  const FaceMesh& m = test::basic_mesh();
  GridSettings own_grid = face.grid;
  own_grid.warp_layouts = false;
  const FaceMesh own = build_face_mesh(face, own_grid).value();
  const int ref = face.find_key("CM");
  ASSERT_GE(ref, 0);
  EXPECT_EQ(m.layout_reference_key, ref);
  EXPECT_EQ(m.layout_note, "");
  ASSERT_EQ(m.triangles, own.triangles);
  std::vector<char> is_feature(std::size_t(m.node_count()), 0);
  for (const int n : m.feature_nodes)
    if (n >= 0) is_feature[std::size_t(n)] = 1;
  auto snapped = [](float v) { return std::round(v * 16.0f) / 16.0f; };
  for (int k = 0; k < static_cast<int>(face.keys.size()); ++k) {
    const auto rest = m.rest(k), own_rest = own.rest(k), ref_rest = own.rest(ref);
    if (k == ref) {
      for (int n = 0; n < m.node_count(); ++n) EXPECT_EQ(rest[n].x, own_rest[n].x);
      continue;
    }
    const std::vector<Vec2> d = pair_displacements(face, own, ref, k, WarpSettings{}).value();
    int warped = 0, kept = 0;
    for (int n = 0; n < m.node_count(); ++n) {
      if (m.locks[std::size_t(n)] & kLockX) {
        EXPECT_EQ(rest[n].x, m.nodes[std::size_t(n)].x);
      }
      if (m.locks[std::size_t(n)] & kLockY) {
        EXPECT_EQ(rest[n].y, m.nodes[std::size_t(n)].y);
      }
      if (is_feature[std::size_t(n)]) continue;  // on the key's point: the test above
      const bool follows = rest[n].x == snapped(ref_rest[n].x + d[std::size_t(n)].x) &&
                           rest[n].y == snapped(ref_rest[n].y + d[std::size_t(n)].y);
      const bool keeps = rest[n].x == own_rest[n].x && rest[n].y == own_rest[n].y;
      EXPECT_TRUE(follows || keeps) << face.keys[std::size_t(k)].name << " node " << n;
      warped += follows && !keeps;
      kept += keeps && !follows;
    }
    EXPECT_GT(warped, m.node_count() / 2) << face.keys[std::size_t(k)].name;
    EXPECT_LT(kept, m.mouth_node_end - m.mouth_node_begin) << face.keys[std::size_t(k)].name;
  }
  const DisplacementBank own_bank = DisplacementBank::build(face, own, WarpSettings{}).value();
  const PassSpread before = PassSpread::measure(own_bank);
  const PassSpread after = PassSpread::measure(test::basic_bank());
  std::printf("ordered pairs within 3.5 px: own layouts %d, layouts that follow the warp %d (of %d); "
              "largest spread %.2f -> %.2f px\n",
              before.pairs_within(3.5f), after.pairs_within(3.5f),
              int(face.keys.size() * (face.keys.size() - 1)), double(before.max_px()), double(after.max_px()));
  EXPECT_LT(after.max_px(), before.max_px());
  EXPECT_GE(after.pairs_within(3.5f), before.pairs_within(3.5f));
  EXPECT_EQ(test::basic_bank().folds(), 0);
}

TEST(FaceMeshTest, RefusesBadGrids) {
  const std::vector<GridSettings> bad{{0, 4, 14, 13, 0.06f}, {3, 4, 0, 13, 0.06f}, {3, 4, 500, 13, 0.0f}};
  for (const GridSettings& g : bad) EXPECT_FALSE(build_face_mesh(basic_face(), g).ok());
  EXPECT_FALSE(build_face_mesh(FaceModel{}).ok());
}

// The two grids meet without a gap over every transition and c, and the warped mesh still
// covers every pixel exactly once (no crack, no double coverage), with the fixed-point
// positions the renderer uses.
TEST(FaceMeshTest, NoGapNoOverlapAlongTheMouthBorderInEveryTransition) {
  const FaceMesh& mesh = test::basic_mesh();
  const DisplacementBank& bank = test::basic_bank();
  FrameSampler sampler(bank);
  FrameGeometry g(mesh.node_count());
  FrameDescription d;
  std::vector<Vec2> pos(std::size_t(mesh.node_count()));
  std::vector<std::uint8_t> counts(512 * 512);
  float worst = 0;
  for (const auto& [a, b] : test::ordered_pairs())
    for (int c : {0, 8192, 16384, 24576, 32768}) {
      ASSERT_TRUE(sampler.sample({std::uint16_t(a), std::uint16_t(b), std::uint16_t(c)}, d, g));
      for (int p = 0; p < d.pass_count; ++p) {
        for (int n = 0; n < mesh.node_count(); ++n)
          pos[std::size_t(n)] = {from_q4(g.positions[p][std::size_t(2 * n)]),
                                 from_q4(g.positions[p][std::size_t(2 * n + 1)])};
        worst = std::max(worst, max_border_gap(mesh, pos));
        std::fill(counts.begin(), counts.end(), 0);
        rasterize_coverage(mesh, g.positions[p], 512, 512, counts);
        int bad = 0;
        for (std::uint8_t v : counts) bad += v != 1;
        EXPECT_EQ(bad, 0) << "pass " << p << " of " << a << "->" << b << " c=" << c;
      }
    }
  EXPECT_LE(worst, 0.5f);
}

TEST(FaceMeshTest, LocateAndInterpolateReproduceNodeValues) {
  const FaceMesh& mesh = test::basic_mesh();
  std::vector<Vec2> d(std::size_t(mesh.node_count()));
  // An affine field is reproduced exactly by linear interpolation anywhere.
  for (int n = 0; n < mesh.node_count(); ++n)
    d[std::size_t(n)] = {0.1f * mesh.nodes[n].x + 2, -0.05f * mesh.nodes[n].y + 0.02f * mesh.nodes[n].x};
  for (const Vec2 p : {Vec2{10, 10}, Vec2{256, 360}, Vec2{300.5f, 401.25f}, Vec2{511, 3}}) {
    const MeshLocation at = locate(mesh, p);
    ASSERT_GE(at.triangle, 0);
    const Vec2 v = interpolate(mesh, at, d);
    EXPECT_NEAR(v.x, 0.1f * p.x + 2, 1e-3);
    EXPECT_NEAR(v.y, -0.05f * p.y + 0.02f * p.x, 1e-3);
  }
  EXPECT_LT(locate(mesh, {-5, 10}).triangle, 0);
}

}  // namespace
}  // namespace talkface::core
