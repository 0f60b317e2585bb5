// One pass per frame (docs/rendering.md) on the generated default face: the frames whose
// weighted spread (core::PassSpread::weighted_px; for 3-4 keys their passes' deviation,
// core::pass_deviation_px) is within the bound are drawn in one pass and
// stay >= 40 dB of the CPU reference (the paper's per-key equation): pairs at the heaviest blend
// the bound takes, on both vertex paths, and the 3- and 4-key frames of co-articulated speech;
// the choice is made per frame by that spread; --passes exact draws every frame with one pass
// per key.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "default_render_face.hpp"
#include "face/face_loader.hpp"
#include "gl/headless_context.hpp"
#include "gl/offscreen_target.hpp"
#include "image_compare.hpp"
#include "render/frame_source.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace {

namespace core = talkface::core;
namespace gl = talkface::platform::gl;
namespace render = talkface::platform::render;
using core::ImageRgba8;

const render::RenderFace& default_face() { return talkface::test::default_render_face(); }

// 2 w_a w_b spread(a, b) from the description's own weights: the weighted spread of a pair,
// written out as docs/rendering.md defines it.
double pair_weighted_px(const core::PassSpread& s, const core::FrameDescription& d) {
  const double wa = d.passes[0].blend_q15 / 32768.0, wb = d.passes[1].blend_q15 / 32768.0;
  return 2.0 * wa * wb * double(s.px(d.passes[0].key, d.passes[1].key));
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
    const int k = r.value().key_count();
    double worst = std::numeric_limits<double>::infinity();
    std::string worst_at;
    int drawn = 0, pair = 0, every_c = 0;
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b, ++pair) {
        // Each pair at the heaviest blend of these that the bound takes, the hardest for one
        // pass (c = 0.5 when the pair's spread is within twice the bound); every third pair
        // also mirrored, where the other key is the faint one.
        float c = 0;
        for (const float t : {0.5f, 0.25f, 0.1f, 0.05f})
          if (r.value().draws_in_one_pass(two(a, b, t))) {
            c = t;
            break;
          }
        ASSERT_GT(c, 0.0f) << a << ">" << b << ": not in one pass even at c = 0.05";
        every_c += c == 0.5f;
        std::vector<float> cs = {c};
        if (pair % 3 == 0 && c < 0.5f) cs.push_back(1.0f - c);
        for (float t : cs) {
          const core::FrameDescription d = two(a, b, t);
          ASSERT_TRUE(r.value().draws_in_one_pass(d)) << a << ">" << b << " c=" << t;
          const double p = talkface::test::psnr(draw(r.value(), d), reference(d));
          ++drawn;
          if (p < worst) {
            worst = p;
            worst_at = default_face().face.keys[std::size_t(a)].name + ">" +
                       default_face().face.keys[std::size_t(b)].name + " c=" + std::to_string(t);
          }
        }
      }
    EXPECT_EQ(r.value().one_pass_frames(), std::uint32_t(drawn));
    EXPECT_EQ(r.value().per_key_frames(), 0u);
    EXPECT_GE(worst, 40.0) << worst_at;
    std::printf(
        "[ figures  ] %s: %d one-pass frames of %d pairs (%d of them in one pass at c = 0.5), "
        "worst PSNR vs CPU %.2f dB at %s\n",
        path == gl::VertexPath::Static ? "static" : "streamed", drawn, pair, every_c, worst,
        worst_at.c_str());
  }
}

// The 3- and 4-key frames of co-articulated speech that the bound takes (by their passes'
// deviation, core::pass_deviation_px), drawn in one pass, with the programs of 3 and of 4 keys.
TEST_F(OnePassTest, CoarticulatedFramesOfThreeAndFourKeysMeet40DbAgainstTheReference) {
  auto r = make();
  ASSERT_TRUE(r.ok()) << r.error().message;
  const core::FrameSampler sampler(default_face().bank);
  const double fps = std::getenv("TALKFACE_TEST_REDUCED") != nullptr ? 5 : 15;
  int frames[5] = {}, drawn[5] = {};
  double worst[5] = {0, 0, 0, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity()};
  for (const char* text : {"The quick brown fox jumps over the lazy dog, and then it rests.",
                           "Please stay a moment: the stew is ready, the room is warm."}) {
    const core::Track track(core::time_utterance(
        core::phonemize(core::normalize_text(text), talkface::test::build_lexicon(), nullptr), {}));
    for (int i = 0; i <= int(track.duration() * fps); ++i) {
      core::FrameDescription d;
      ASSERT_TRUE(sampler.describe(
          talkface::test::blend_state(default_face().face,
                                      track.sample(i / fps, core::Coarticulation::On)),
          d));
      const int n = d.pass_count;
      if (n < 3) continue;
      ++frames[n];
      // Chosen by the passes' own deviation from their mean, not by the pairs' table.
      const bool within = core::pass_deviation_px(default_face().bank, d) <= gl::kOnePassBoundPx;
      EXPECT_EQ(r.value().draws_in_one_pass(d), within) << text << " at " << i / fps << " s";
      if (!within) continue;
      ++drawn[n];
      worst[n] = std::min(worst[n], talkface::test::psnr(draw(r.value(), d), reference(d)));
    }
  }
  for (int n : {3, 4}) {
    EXPECT_GT(drawn[n], 0) << "no frame of " << n << " keys within the bound";
    EXPECT_GE(worst[n], 40.0) << n << " keys";
    std::printf("[ figures  ] frames of %d keys: %d of %d in one pass, worst PSNR vs CPU %.2f dB\n",
                n, drawn[n], frames[n], worst[n]);
  }
  EXPECT_EQ(r.value().one_pass_frames(), std::uint32_t(drawn[3] + drawn[4]));
  // Most of them: the bound is for the faint keys' misplacement, not for the pairs' worst.
  EXPECT_GT(2 * drawn[4], frames[4]);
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
      if (!s.within(two(a, b, 0.5f), gl::kOnePassBoundPx)) continue;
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

TEST_F(OnePassTest, TheChoiceIsMadePerFrameByItsWeightedSpread) {
  auto r = make();
  ASSERT_TRUE(r.ok()) << r.error().message;
  const core::PassSpread& s = r.value().pass_spread();
  const int k = r.value().key_count();
  int within = 0, beyond = 0;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      if (a == b) continue;
      for (const float c : {0.02f, 0.3f, 0.5f, 0.85f}) {
        const core::FrameDescription d = two(a, b, c);
        const bool one = pair_weighted_px(s, d) <= double(gl::kOnePassBoundPx) + 1e-4;
        EXPECT_EQ(r.value().draws_in_one_pass(d), one) << a << ">" << b << " c=" << c;
        EXPECT_NEAR(s.weighted_px(d), pair_weighted_px(s, d), 1e-4) << a << ">" << b;
        if (c == 0.5f) (one ? within : beyond)++;
      }
      // A frame of one key (c = 0 or 1) is one pass either way: the per-key path draws it.
      EXPECT_FALSE(r.value().draws_in_one_pass(two(a, b, 0.0f)));
      EXPECT_FALSE(r.value().draws_in_one_pass(two(a, b, 1.0f)));
    }
  // At c = 0.5 the weighted spread is half the pair's: within the bound at every c.
  EXPECT_EQ(within, s.pairs_within(2.0f * gl::kOnePassBoundPx));
  ASSERT_GT(beyond, 0) << "the default face needs both paths for the test to mean something";
  // Near a key even the pair of the largest spread takes one pass: its faint key is faint.
  int fa = 0, fb = 1;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      if (a != b && s.px(a, b) > s.px(fa, fb)) fa = a, fb = b;
  EXPECT_EQ(s.px(fa, fb), s.max_px());
  EXPECT_FALSE(r.value().draws_in_one_pass(two(fa, fb, 0.5f)));
  EXPECT_TRUE(r.value().draws_in_one_pass(two(fa, fb, 0.02f)));
  // The counters follow what draw() did: one frame of each kind.
  int a_in = -1, b_in = -1, a_out = -1, b_out = -1;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      if (a != b && s.px(a, b) <= 2.0f * gl::kOnePassBoundPx) {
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
