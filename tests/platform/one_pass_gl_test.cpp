// One pass per frame (docs/rendering.md) on the generated default face: the frames whose keys
// are all within the bound are drawn in one pass and stay >= 40 dB of the CPU reference (the
// paper's per-key equation), for two keys on both vertex paths and for sets of 3 and 4 keys
// within the bound; the choice is made per frame by the pairs' spread; --passes exact
// draws every frame with one pass per key.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "face/face_loader.hpp"
#include "gl/headless_context.hpp"
#include "gl/offscreen_target.hpp"
#include "image_compare.hpp"
#include "render/frame_source.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace {

namespace core = talkface::core;
namespace gl = talkface::platform::gl;
namespace render = talkface::platform::render;
using core::ImageRgba8;

const render::RenderFace& default_face() {
  static const render::RenderFace face = [] {
    talkface::platform::face::FaceLoadOptions lo;
    lo.check_fold_overs = false;
    auto f = talkface::platform::face::load_face(
        std::string(TALKFACE_BUILD_ASSETS_DIR) + "/faces/default", lo);
    if (!f) {
      ADD_FAILURE() << f.error().message;
      std::abort();
    }
    return std::move(render::prepare_face(std::move(f.value())).value());
  }();
  return face;
}

class OnePassTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto c = gl::HeadlessContext::create();
    ASSERT_TRUE(c.ok()) << c.error().message;
    ctx_.emplace(std::move(c.value()));
    const render::RenderFace& rf = default_face();
    auto t = gl::OffscreenTarget::create(rf.face.width(), rf.face.height());
    ASSERT_TRUE(t.ok()) << t.error().message;
    target_.emplace(std::move(t.value()));
    target_->bind();
  }
  void TearDown() override {
    target_.reset();
    ctx_.reset();
  }
  static core::Result<gl::Gles2Renderer> make(const gl::RendererOptions& o = {}) {
    const render::RenderFace& rf = default_face();
    return gl::Gles2Renderer::create(rf.face, rf.mesh, rf.bank, o);
  }
  static core::FrameDescription two(int a, int b, float c) {
    core::FrameDescription d;
    EXPECT_TRUE(core::FrameSampler(default_face().bank)
                    .describe(core::FrameState{std::uint16_t(a), std::uint16_t(b),
                                               std::uint16_t(std::lround(c * 32768.0f))},
                              d));
    return d;
  }
  ImageRgba8 draw(gl::Gles2Renderer& r, const core::FrameDescription& d) {
    const render::RenderFace& rf = default_face();
    r.draw(d, rf.face.width(), rf.face.height());
    ImageRgba8 img;
    target_->read_rgba(img);
    return img;
  }
  static ImageRgba8 reference(const core::FrameDescription& d) {
    static auto cpu = render::make_cpu_source(default_face(), render::SourceOptions{});
    ImageRgba8 img;
    EXPECT_TRUE(cpu.ok() && cpu.value()->render(d, img).ok());
    return img;
  }

  std::optional<gl::HeadlessContext> ctx_;
  std::optional<gl::OffscreenTarget> target_;
};

TEST_F(OnePassTest, TwoKeyFramesWithinTheBoundMeet40DbAgainstTheReference) {
  for (gl::VertexPath path : {gl::VertexPath::Static, gl::VertexPath::Streamed}) {
    gl::RendererOptions o;
    o.path = path;
    auto r = make(o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const core::PassSpread& s = r.value().pass_spread();
    const int k = r.value().key_count();
    double worst = std::numeric_limits<double>::infinity();
    std::string worst_at;
    int drawn = 0, pair = 0;
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        if (s.px(a, b) > gl::kOnePassBoundPx) continue;
        // Every qualifying pair at c = 0.5; every third also near the ends, where one key is
        // faint and the mean geometry nearly the other key's.
        std::vector<float> cs = {0.5f};
        if (pair++ % 3 == 0) cs = {0.1f, 0.5f, 0.9f};
        for (float c : cs) {
          const core::FrameDescription d = two(a, b, c);
          ASSERT_TRUE(r.value().draws_in_one_pass(d));
          const double p = talkface::test::psnr(draw(r.value(), d), reference(d));
          ++drawn;
          if (p < worst) {
            worst = p;
            worst_at = default_face().face.keys[std::size_t(a)].name + ">" +
                       default_face().face.keys[std::size_t(b)].name + " c=" + std::to_string(c);
          }
        }
      }
    ASSERT_GT(drawn, 0) << "no pair of the default face within the bound";
    EXPECT_EQ(r.value().one_pass_frames(), std::uint32_t(drawn));
    EXPECT_EQ(r.value().per_key_frames(), 0u);
    EXPECT_GE(worst, 40.0) << worst_at;
    std::printf(
        "[ figures  ] %s: %d one-pass frames of %d pairs, worst PSNR vs CPU %.2f dB at %s\n",
        path == gl::VertexPath::Static ? "static" : "streamed", drawn, pair, worst,
        worst_at.c_str());
  }
}

// The default face has 2 sets of 3 keys and none of 4 within the default bound (the 3-4-key
// frames of speech are all beyond it: docs/rendering.md), so the program of 3 and of 4 keys is
// held to 40 dB on the 8 sets of each size whose largest pair spread is least, with the bound
// lifted to just take them in.
TEST_F(OnePassTest, ThreeAndFourKeyFramesInOnePassMeet40DbAgainstTheReference) {
  const core::PassSpread s = core::PassSpread::measure(default_face().bank);
  const int k = s.key_count();
  const std::uint16_t weights[] = {14000, 9000, 6000, 3768};  // heaviest first, as speech gives
  core::FrameSampler sampler(default_face().bank);
  for (int n : {3, 4}) {
    struct Set {
      float spread;
      std::vector<int> keys;
    };
    std::vector<Set> sets;
    std::vector<int> keys(static_cast<std::size_t>(n), 0);
    // Every n-set of keys, as an odometer of increasing indices.
    for (int i = 0; i < n; ++i) keys[std::size_t(i)] = i;
    while (true) {
      float worst = 0;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          worst = std::max(worst, s.px(keys[std::size_t(i)], keys[std::size_t(j)]));
      sets.push_back({worst, keys});
      int i = n - 1;
      while (i >= 0 && keys[std::size_t(i)] == k - n + i) --i;
      if (i < 0) break;
      ++keys[std::size_t(i)];
      for (int j = i + 1; j < n; ++j) keys[std::size_t(j)] = keys[std::size_t(j - 1)] + 1;
    }
    std::sort(sets.begin(), sets.end(),
              [](const Set& x, const Set& y) { return x.spread < y.spread; });
    sets.resize(8);
    gl::RendererOptions o;
    o.one_pass_bound_px = std::max(gl::kOnePassBoundPx, sets.back().spread);
    auto r = make(o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    double worst = std::numeric_limits<double>::infinity();
    for (const Set& set : sets) {
      core::BlendState bs;
      bs.count = std::uint8_t(n);
      for (std::size_t i = 0; i < std::size_t(n); ++i)
        bs.keys[i] = {std::uint16_t(set.keys[i]), weights[i]};
      core::FrameDescription d;
      ASSERT_TRUE(sampler.describe(bs, d));
      ASSERT_EQ(d.pass_count, n);
      ASSERT_TRUE(r.value().draws_in_one_pass(d));
      worst = std::min(worst, talkface::test::psnr(draw(r.value(), d), reference(d)));
    }
    EXPECT_EQ(r.value().one_pass_frames(), sets.size());
    EXPECT_GE(worst, 40.0) << n << " keys";
    std::printf(
        "[ figures  ] %zu sets of %d keys in one pass (spread %.2f to %.2f px), worst PSNR vs CPU "
        "%.2f dB\n",
        sets.size(), n, sets.front().spread, sets.back().spread, worst);
  }
}

// The head transform at its extremes (head_rig.hpp) on the pairs within the bound: drawn in one
// pass, the head term applied to the mean geometry, as close to the reference as without it.
TEST_F(OnePassTest, OnePassFramesCarryTheHeadTransform) {
  const render::RenderFace& rf = default_face();
  ASSERT_TRUE(rf.mesh.has_head_rig());
  auto r = make();
  ASSERT_TRUE(r.ok()) << r.error().message;
  const core::PassSpread& s = r.value().pass_spread();
  const float shift = 0.015f * rf.mesh.head_height;
  double worst = std::numeric_limits<double>::infinity();
  int drawn = 0;
  for (int a = 0; a < s.key_count(); ++a)
    for (int b = a + 1; b < s.key_count(); ++b) {
      if (s.px(a, b) > gl::kOnePassBoundPx) continue;
      for (const core::HeadPose pose : {core::HeadPose{0.0349f, shift, 0, 0.01f},
                                        core::HeadPose{-0.0349f, 0, -shift, -0.01f}}) {
        core::FrameDescription d = two(a, b, 0.5f);
        d.head = core::head_transform(pose, rf.mesh.head_pivot);
        ASSERT_FALSE(d.head.identity());
        ASSERT_TRUE(r.value().draws_in_one_pass(d));
        worst = std::min(worst, talkface::test::psnr(draw(r.value(), d), reference(d)));
        ++drawn;
      }
    }
  ASSERT_GT(drawn, 0);
  EXPECT_EQ(r.value().one_pass_frames(), std::uint32_t(drawn));
  EXPECT_GE(worst, 40.0);
  std::printf(
      "[ figures  ] %d one-pass frames with the head at an extreme, worst PSNR vs CPU %.2f dB\n",
      drawn, worst);
}

TEST_F(OnePassTest, TheChoiceIsMadePerFrameByTheSpreadOfItsPairs) {
  auto r = make();
  ASSERT_TRUE(r.ok()) << r.error().message;
  const core::PassSpread& s = r.value().pass_spread();
  const int k = r.value().key_count();
  int within = 0, beyond = 0;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      if (a == b) continue;
      const bool one = s.px(a, b) <= gl::kOnePassBoundPx;
      EXPECT_EQ(r.value().draws_in_one_pass(two(a, b, 0.3f)), one) << a << ">" << b;
      // A frame of one key (c = 0 or 1) is one pass either way: the per-key path draws it.
      EXPECT_FALSE(r.value().draws_in_one_pass(two(a, b, 0.0f)));
      EXPECT_FALSE(r.value().draws_in_one_pass(two(a, b, 1.0f)));
      (one ? within : beyond)++;
    }
  EXPECT_EQ(within, s.pairs_within(gl::kOnePassBoundPx));
  ASSERT_GT(beyond, 0) << "the default face needs both paths for the test to mean something";
  // The counters follow what draw() did: one frame of each kind.
  int a_in = -1, b_in = -1, a_out = -1, b_out = -1;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      if (a != b && s.px(a, b) <= gl::kOnePassBoundPx) {
        a_in = a;
        b_in = b;
      } else if (a != b) {
        a_out = a;
        b_out = b;
      }
  ASSERT_GE(a_in, 0);
  draw(r.value(), two(a_in, b_in, 0.5f));
  draw(r.value(), two(a_out, b_out, 0.5f));
  draw(r.value(), two(a_in, b_in, 0.0f));
  EXPECT_EQ(r.value().one_pass_frames(), 1u);
  EXPECT_EQ(r.value().per_key_frames(), 2u);
  // A pair index out of range goes the per-key way, which skips and counts that pass.
  core::FrameDescription bad = two(a_in, b_in, 0.5f);
  bad.passes[1].terms[0].pair = std::uint16_t(k * (k - 1));
  EXPECT_FALSE(r.value().draws_in_one_pass(bad));
  draw(r.value(), bad);
  EXPECT_EQ(r.value().skipped_passes(), 1u);
  // Bounds: 0 px takes no pair of the default face, a huge one every frame of 2-4 keys.
  gl::RendererOptions none, all;
  none.one_pass_bound_px = 0.0f;
  all.one_pass_bound_px = 1e9f;
  auto rn = make(none), ra = make(all);
  ASSERT_TRUE(rn.ok() && ra.ok());
  EXPECT_FALSE(rn.value().draws_in_one_pass(two(a_in, b_in, 0.5f)));
  EXPECT_TRUE(ra.value().draws_in_one_pass(two(a_out, b_out, 0.5f)));
}

TEST_F(OnePassTest, ExactModeKeepsThePerKeyPassesForEveryFrame) {
  gl::RendererOptions exact;
  exact.passes = gl::PassMode::Exact;
  exact.one_pass_bound_px = 1e9f;  // no bound makes exact take one pass
  auto e = make(exact);
  gl::RendererOptions none;
  none.one_pass_bound_px = 0.0f;  // auto, but nothing qualifies: the per-key passes
  auto n = make(none);
  ASSERT_TRUE(e.ok() && n.ok());
  const int k = e.value().key_count();
  for (int a = 0; a < k; a += 4)
    for (int b = 1; b < k; b += 5) {
      if (a == b) continue;
      const core::FrameDescription d = two(a, b, 0.4f);
      EXPECT_FALSE(e.value().draws_in_one_pass(d));
      const ImageRgba8 ie = draw(e.value(), d), in = draw(n.value(), d);
      EXPECT_EQ(ie.pixels, in.pixels) << a << ">" << b;
    }
  EXPECT_EQ(e.value().one_pass_frames(), 0u);
  EXPECT_GT(e.value().per_key_frames(), 0u);
}

TEST_F(OnePassTest, ABadBoundIsRefusedByName) {
  for (float bound :
       {-1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    gl::RendererOptions o;
    o.one_pass_bound_px = bound;
    auto r = make(o);
    ASSERT_FALSE(r.ok()) << bound;
    EXPECT_NE(r.error().message.find("one-pass bound"), std::string::npos) << r.error().message;
  }
}

}  // namespace
