// The head rig on the default face (core/warp/head_rig.hpp): the head moves as one piece, the
// image border never moves, nothing folds at the transform's extremes in any transition, the
// motion generator stays within its bounds on the mesh nodes, and motion 0 draws exactly the
// frames drawn without the head transform.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "default_render_face.hpp"
#include "head_extremes.hpp"
#include "talkface/core/text/head_motion.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/warp/cpu_renderer.hpp"
#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/head_rig.hpp"

namespace talkface {
namespace {

constexpr float kDeg = float(M_PI / 180.0);

const platform::render::RenderFace& face() { return test::default_render_face(); }

core::Track track_of(const std::string& text) {
  return core::Track(core::time_utterance(
      core::phonemize(core::normalize_text(text), test::build_lexicon(), nullptr), {}));
}

std::vector<core::Vec2> moved_nodes(const core::FaceMesh& m, std::span<const core::Vec2> rest,
                                    const core::HeadTransform& t) {
  std::vector<core::Vec2> out(rest.size());
  for (std::size_t n = 0; n < rest.size(); ++n)
    out[n] = core::head_move(t, m.head_weights[n], rest[n]);
  return out;
}

TEST(HeadRig, TheDefaultFaceHasARigAndRingNodes) {
  const core::FaceMesh& m = face().mesh;
  ASSERT_TRUE(m.has_head_rig());
  EXPECT_GT(m.node_count() - m.head_node_begin, 20);
  EXPECT_GT(m.head_height, 250.0f);
  // Every feature point's node moves with the head; every border node stays.
  for (const int n : m.feature_nodes) {
    ASSERT_GE(n, 0);
    EXPECT_EQ(m.head_weights[std::size_t(n)], 1.0f);
  }
  for (int n = 0; n < m.node_count(); ++n)
    if (m.locks[std::size_t(n)] != core::kLockNone) {
      EXPECT_EQ(m.head_weights[std::size_t(n)], 0.0f);
    }
  std::printf("default face: %d nodes (%d in the head rings), %d triangles\n", m.node_count(),
              m.node_count() - m.head_node_begin, m.triangle_count());
}

// The head's pixels under a 2° tilt against a true rotation about the same pivot: every pixel
// centre inside the outline polygon, moved through the mesh (the piecewise-linear map of the
// node moves), lands where the rigid rotation puts it.
TEST(HeadRig, TheHeadTiltsAsOnePiece) {
  const auto& f = face();
  const core::FaceMesh& m = f.mesh;
  const auto head = core::head_region(f.face);
  ASSERT_TRUE(head);
  for (const float roll : {2 * kDeg, -2 * kDeg}) {
    const core::HeadTransform t = core::head_transform({roll, 0, 0, 0}, m.head_pivot);
    const auto moved = moved_nodes(m, m.nodes, t);
    std::vector<core::Vec2> d(moved.size());
    for (std::size_t n = 0; n < d.size(); ++n)
      d[n] = {moved[n].x - m.nodes[n].x, moved[n].y - m.nodes[n].y};
    float worst = 0, largest_move = 0;
    int samples = 0;
    for (int y = 0; y < m.height; y += 3)
      for (int x = 0; x < m.width; x += 3) {
        const core::Vec2 p{float(x) + 0.5f, float(y) + 0.5f};
        if (core::head_weight(*head, p) < 1.0f) continue;
        // inside the outline proper (not the margin or the neck): what the face is
        bool inside = false;
        const auto& poly = head->outline;
        for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
          if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
              p.x <
                  (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
            inside = !inside;
        if (!inside) continue;
        const core::Vec2 through = core::interpolate(m, core::locate(m, p), d);
        const core::Vec2 rigid = t.apply(p);
        worst = std::max(worst, std::hypot(p.x + through.x - rigid.x, p.y + through.y - rigid.y));
        largest_move = std::max(largest_move, std::hypot(rigid.x - p.x, rigid.y - p.y));
        ++samples;
      }
    EXPECT_GT(samples, 5000);
    EXPECT_LE(worst, 0.05f) << "roll " << roll / kDeg;
    std::printf(
        "2 deg tilt (%+.0f): %d head pixels move up to %.2f px, off a true rotation by at most "
        "%.4f px\n",
        double(roll / kDeg), samples, double(largest_move), double(worst));
  }
}

// Every ordered pair of keys, both passes, with the head transform at each of its extremes
// (roll -2°, 0, 2°; scale -1 %, 0, 1 %; shift 0 or 1.5 % of the face height in 8 directions):
// no triangle inverts for any c (the node moves stay linear in c, so the exact check holds).
TEST(HeadRig, NothingFoldsAtTheExtremesInAnyTransition) {
  const auto& f = face();
  const core::FaceMesh& m = f.mesh;
  const int k = int(f.face.keys.size()), n = m.node_count();
  const std::vector<test::HeadExtreme> extremes = test::head_extremes(m);
  int folds = 0, checks = 0;
  float min_ratio = 1;
  std::vector<core::Vec2> d(static_cast<std::size_t>(n)), rest2(d.size()), d2(d.size());
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      if (a == b) continue;
      const auto q = f.bank.pair(a, b);
      const auto rest = m.rest(a);
      for (int i = 0; i < n; ++i)
        d[std::size_t(i)] = {core::from_q4(q[std::size_t(2 * i)]),
                             core::from_q4(q[std::size_t(2 * i + 1)])};
      for (const test::HeadExtreme& e : extremes) {
        const core::HeadTransform& t = e.transform;
        for (std::size_t i = 0; i < std::size_t(n); ++i) {
          const float w = m.head_weights[i];
          rest2[i] = core::head_move(t, w, rest[i]);
          const core::Vec2 end = core::head_move(t, w, {rest[i].x + d[i].x, rest[i].y + d[i].y});
          d2[i] = {end.x - rest2[i].x, end.y - rest2[i].y};
        }
        const int fo = core::count_inverted_triangles(m, rest2, d2);
        folds += fo;
        if (fo && std::getenv("HEAD_FOLDS"))
          for (const auto& tr : m.triangles)
            if (core::min_area_ratio(rest2[tr[0]], rest2[tr[1]], rest2[tr[2]], d2[tr[0]], d2[tr[1]],
                                     d2[tr[2]]) < 0)
              std::printf(
                  "fold %d->%d at (%.0f,%.0f) (%.1f,%.1f) (%.1f,%.1f) w %.2f %.2f %.2f "
                  "ratio-before %.3f\n",
                  a, b, double(rest[tr[0]].x), double(rest[tr[0]].y), double(rest[tr[1]].x),
                  double(rest[tr[1]].y), double(rest[tr[2]].x), double(rest[tr[2]].y),
                  double(m.head_weights[tr[0]]), double(m.head_weights[tr[1]]),
                  double(m.head_weights[tr[2]]),
                  double(core::min_area_ratio(rest[tr[0]], rest[tr[1]], rest[tr[2]], d[tr[0]],
                                              d[tr[1]], d[tr[2]])));
        for (const auto& tr : m.triangles)
          min_ratio =
              std::min(min_ratio, core::min_area_ratio(rest2[tr[0]], rest2[tr[1]], rest2[tr[2]],
                                                       d2[tr[0]], d2[tr[1]], d2[tr[2]]));
        ++checks;
      }
    }
  EXPECT_EQ(folds, 0);
  std::printf("%d transitions x %zu head extremes: %d fold-overs, smallest area ratio %.3f\n",
              k * (k - 1), extremes.size(), folds, double(min_ratio));
  EXPECT_EQ(checks, k * (k - 1) * int(extremes.size()));
}

// motion = 1 over a minute of idling and a spoken paragraph: every node moves by no more than
// the bounds allow for where it is (2° about the pivot, 1.5 % of the face height, 1 % scale),
// the border nodes not at all, and the pose itself stays within its bounds.
TEST(HeadRig, MotionOneStaysWithinItsBoundsOnTheMeshNodes) {
  const core::FaceMesh& m = face().mesh;
  core::HeadMotion motion({1.0f, 7, m.head_height});
  const core::Track track =
      track_of("Hello there! Welcome to the station. The next train to Boston leaves at ten.");
  float worst_excess = -1e9f, largest = 0, largest_roll = 0;
  for (int i = 0; i < 60 * 60; ++i) {
    const double t = i / 60.0;
    if (i == 20 * 60) motion.speak(track, t);
    const core::HeadPose p = motion.pose(t);
    ASSERT_LE(std::abs(p.roll), 2 * kDeg + 1e-6f);
    ASSERT_LE(std::hypot(p.dx, p.dy), core::kHeadMaxShiftFraction * m.head_height + 1e-3f);
    ASSERT_LE(std::abs(p.scale), core::kHeadMaxScale + 1e-6f);
    largest_roll = std::max(largest_roll, std::abs(p.roll));
    const core::HeadTransform t_ = core::head_transform(p, m.head_pivot);
    for (int n = 0; n < m.node_count(); ++n) {
      const core::Vec2 q = m.nodes[std::size_t(n)];
      const core::Vec2 r = core::head_move(t_, m.head_weights[std::size_t(n)], q);
      const float move = std::hypot(r.x - q.x, r.y - q.y);
      const float arm = std::hypot(q.x - m.head_pivot.x, q.y - m.head_pivot.y);
      const float bound = m.head_weights[std::size_t(n)] *
                          (arm * (2 * std::sin(kDeg) + core::kHeadMaxScale * 1.02f) +
                           core::kHeadMaxShiftFraction * m.head_height);
      worst_excess = std::max(worst_excess, move - bound);
      largest = std::max(largest, move);
      if (m.locks[std::size_t(n)] != core::kLockNone) {
        ASSERT_EQ(move, 0.0f);
      }
    }
  }
  EXPECT_LE(worst_excess, 1e-3f);
  EXPECT_GT(largest, 2.0f);  // lively: it does move
  std::printf("motion 1, 60 s: nodes move up to %.2f px, roll up to %.2f deg\n", double(largest),
              double(largest_roll / kDeg));
}

// With motion 0 the pose is exactly still, the transform the identity, and the CPU frames are
// byte for byte those drawn without the head transform; a c = 0 frame is its key. (Both
// renderers, against the face with its head rig taken off: motion_zero_gl_test.)
TEST(HeadRig, MotionZeroDrawsTheFramesWithoutTheHead) {
  const auto& f = face();
  core::HeadMotion still({0.0f, 3, f.mesh.head_height});
  still.speak(track_of("Bob made a map."), 0.0);
  core::FrameSampler sampler(f.bank);
  core::CpuRenderer cpu(f.face.width(), f.face.height());
  core::ImageRgba8 with(f.face.width(), f.face.height()), without(f.face.width(), f.face.height());
  core::FrameGeometry g(f.mesh.node_count());
  for (const double t : {0.0, 0.4, 0.9}) {
    const core::HeadPose p = still.pose(t);
    EXPECT_TRUE(p.still());
    core::FrameDescription d;
    ASSERT_TRUE(sampler.sample(core::FrameState{0, 5, std::uint16_t(t * 30000)}, d, g));
    ASSERT_TRUE(cpu.render(f.face, f.mesh, f.bank.rest(), d, g, without));
    d.head = core::head_transform(p, f.mesh.head_pivot);
    EXPECT_TRUE(d.head.identity());
    ASSERT_TRUE(cpu.render(f.face, f.mesh, f.bank.rest(), d, g, with));
    EXPECT_EQ(with.pixels, without.pixels);
  }
  core::FrameDescription d;
  ASSERT_TRUE(sampler.sample(core::FrameState{3, 9, 0}, d, g));
  ASSERT_TRUE(cpu.render(f.face, f.mesh, f.bank.rest(), d, g, with));
  EXPECT_GE(core::psnr(with, f.face.keys[3].image), 45.0);
  // A moving head does change the frame, and mostly on the head.
  d.head = core::head_transform({1.0f * kDeg, 2.0f, -1.0f, 0.005f}, f.mesh.head_pivot);
  ASSERT_TRUE(cpu.render(f.face, f.mesh, f.bank.rest(), d, g, with));
  EXPECT_LT(core::psnr(with, f.face.keys[3].image), 40.0);
  EXPECT_EQ(std::memcmp(with.at(0, 0), f.face.keys[3].image.at(0, 0), 4), 0);
}

}  // namespace
}  // namespace talkface
