// Motion 0 (docs/motion.md) draws exactly the frames drawn without the head transform, on both
// renderers: the CPU reference and the GLES2 renderer on headless EGL (llvmpipe), both vertex
// paths, one-pass and per-key frames, through FrameSource as `render --renderer cpu|gles2`
// draws; and a c = 0 frame at motion 0 is its key (>= 45 dB).
//
// "Without the head transform" is the same face, mesh and bank with the mesh's head rig taken
// off (FaceMesh::head_weights emptied, has_head_rig() false): the CPU reference then never
// calls apply_head, and the GLES2 renderer uploads a head weight of 0 for every node, so its
// vertex shaders add 0 * (T(p) - p) and every vertex stays where the displacements put it,
// whatever T is (checked below: such a renderer draws a moving pose as the still one, while the
// rigged one does not). The frames of a build before the head transform are not the
// comparison: that build had no ring nodes around the head, another triangulation (244 nodes,
// not 292), so its frames differ by more than the transform. Motion 0 comes through the chain
// render and run use: HeadMotion at motion 0, speaking, its pose, head_transform, the frame
// description's head.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "default_render_face.hpp"
#include "gl/pass_mode.hpp"
#include "image_compare.hpp"
#include "render/frame_source.hpp"
#include "talkface/core/text/head_motion.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/track.hpp"
#include "talkface/core/warp/head_rig.hpp"
#include "talkface/core/warp/pass_spread.hpp"

namespace talkface {
namespace {

namespace gl = platform::gl;
namespace render = platform::render;

const render::RenderFace& face() { return test::default_render_face(); }

// The default face with its head rig taken off: nothing of the head transform can reach a
// frame drawn with it.
const render::RenderFace& face_without_head() {
  static const render::RenderFace f = [] {
    render::RenderFace r = face();
    r.mesh.head_weights.clear();
    return r;
  }();
  return f;
}

core::Track track_of(const std::string& text) {
  return core::Track(core::time_utterance(
      core::phonemize(core::normalize_text(text), test::build_lexicon(), nullptr), {}));
}

struct SourceCase {
  const char* name;
  bool gl;
  gl::VertexPath path;
  gl::PassMode passes;
};
const SourceCase kSources[] = {
    {"cpu", false, gl::VertexPath::Static, gl::PassMode::Auto},
    {"gles2 static", true, gl::VertexPath::Static, gl::PassMode::Auto},
    {"gles2 static, passes exact", true, gl::VertexPath::Static, gl::PassMode::Exact},
    {"gles2 streamed", true, gl::VertexPath::Streamed, gl::PassMode::Auto},
};

std::unique_ptr<render::FrameSource> source(const SourceCase& c, const render::RenderFace& f) {
  render::SourceOptions o;  // the face's own size
  o.path = c.path;
  o.passes = c.passes;
  auto s = c.gl ? render::make_gl_source(f, o) : render::make_cpu_source(f, o);
  if (!s) {
    ADD_FAILURE() << c.name << ": " << s.error().message;
    return nullptr;
  }
  return std::move(s).value();
}

// `frames` drawn by a source of `c` on `f`, made for them and gone after: one GL source at a
// time, since a source draws in whatever EGL context is current (FrameSource::render does not
// make its own current), and two alive at once would both draw with the last one made.
std::vector<core::ImageRgba8> draw_all(const SourceCase& c, const render::RenderFace& f,
                                       const std::vector<core::FrameDescription>& frames) {
  std::vector<core::ImageRgba8> out(frames.size());
  auto src = source(c, f);
  if (!src) return {};
  for (std::size_t i = 0; i < frames.size(); ++i)
    EXPECT_TRUE(src->render(frames[i], out[i]).ok()) << c.name << " frame " << i;
  return out;
}

// The frames of the test: a co-articulated sentence (blends of 1-4 keys) at 10 fps (2.5 under
// TALKFACE_TEST_REDUCED, for qemu), and two-key frames of pairs within the one-pass bound (the
// sentence may have none), each with the head of motion 0 at its time.
struct Frame {
  double t = 0;
  core::FrameDescription d;
};

std::vector<Frame> motion_zero_frames() {
  const core::Track track = track_of("Bob made a map of Boston.");
  core::HeadMotion still({0.0f, 5, face().mesh.head_height});
  still.speak(track, 0.0);
  const core::FrameSampler sampler(face().bank);
  const double fps = std::getenv("TALKFACE_TEST_REDUCED") != nullptr ? 2.5 : 10;
  std::vector<Frame> out;
  for (int i = 0; i <= int(track.duration() * fps); ++i) {
    Frame f{i / fps, {}};
    const core::BlendState s =
        test::blend_state(face().face, track.sample(f.t, core::Coarticulation::On));
    EXPECT_TRUE(sampler.describe(s, f.d)) << f.t;
    out.push_back(f);
  }
  const core::PassSpread spread = core::PassSpread::measure(face().bank);
  int within = 0;
  for (int a = 0; a < spread.key_count() && within < 3; ++a)
    for (int b = a + 1; b < spread.key_count() && within < 3; ++b)
      if (spread.px(a, b) <= 2.0f * gl::kOnePassBoundPx) {  // one pass at c = 0.5
        Frame f{0.25 * within, {}};
        EXPECT_TRUE(
            sampler.describe(core::FrameState{std::uint16_t(a), std::uint16_t(b), 16384}, f.d));
        out.push_back(f);
        ++within;
      }
  EXPECT_EQ(within, 3) << "pairs of the default face within the one-pass bound";
  for (Frame& f : out) {
    const core::HeadPose p = still.pose(f.t);
    EXPECT_TRUE(p.still()) << f.t;
    f.d.head = core::head_transform(p, face().mesh.head_pivot);
  }
  return out;
}

TEST(MotionZero, FramesAreThoseDrawnWithoutTheHeadTransform) {
  ASSERT_TRUE(face().mesh.has_head_rig());
  ASSERT_FALSE(face_without_head().mesh.has_head_rig());
  const std::vector<Frame> frames = motion_zero_frames();
  const core::PassSpread spread = core::PassSpread::measure(face().bank);
  int one_pass = 0, multi_key = 0;
  for (const Frame& f : frames) {
    one_pass += f.d.pass_count >= 2 && spread.within(f.d, gl::kOnePassBoundPx);
    multi_key += f.d.pass_count >= 3;
  }
  EXPECT_GE(one_pass, 3);   // the one-pass painter's frames are among them
  EXPECT_GT(multi_key, 0);  // and co-articulated frames of 3-4 keys
  std::vector<core::FrameDescription> ds;
  for (const Frame& f : frames) ds.push_back(f.d);
  for (const SourceCase& c : kSources) {
    const auto with = draw_all(c, face(), ds), without = draw_all(c, face_without_head(), ds);
    ASSERT_EQ(with.size(), frames.size());
    ASSERT_EQ(without.size(), frames.size());
    int equal = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      ASSERT_FALSE(with[i].pixels.empty());
      const bool same = with[i].pixels == without[i].pixels;
      EXPECT_TRUE(same) << c.name << ": frame at " << f.t << " s (" << int(f.d.pass_count)
                        << " keys), PSNR " << test::psnr(with[i], without[i]) << " dB";
      equal += same;
    }
    std::printf(
        "[ figures  ] %s: %d of %zu motion-0 frames byte-identical to the frames without "
        "the head transform (%d one-pass, %d of 3-4 keys)\n",
        c.name, equal, frames.size(), one_pass, multi_key);
  }
}

// The comparison can fail: with the head moving, the rigged face's frame differs from the one
// without the head, and the face without the head draws the moving pose as the still one.
TEST(MotionZero, TheComparisonSeesAMovingHead) {
  const core::Track track = track_of("Bob made a map of Boston.");
  core::HeadMotion lively({1.0f, 5, face().mesh.head_height});
  lively.speak(track, 0.0);
  const double t = 1.0;
  const core::HeadPose pose = lively.pose(t);
  ASSERT_FALSE(pose.still());
  core::FrameDescription still;
  ASSERT_TRUE(
      core::FrameSampler(face().bank)
          .describe(test::blend_state(face().face, track.sample(t, core::Coarticulation::On)),
                    still));
  core::FrameDescription moving = still;
  moving.head = core::head_transform(pose, face().mesh.head_pivot);
  for (const SourceCase& c : kSources) {
    const auto with = draw_all(c, face(), {moving});
    const auto without = draw_all(c, face_without_head(), {still, moving});
    ASSERT_EQ(with.size(), 1u);
    ASSERT_EQ(without.size(), 2u);
    const double p = test::psnr(with[0], without[0]);
    EXPECT_LT(p, 40.0) << c.name;
    EXPECT_EQ(without[1].pixels, without[0].pixels) << c.name;
    std::printf(
        "[ figures  ] %s: motion 1 at %.1f s (roll %+.2f deg) vs without the head: "
        "PSNR %.2f dB\n",
        c.name, t, double(pose.roll) * 180 / M_PI, p);
  }
}

// At motion 0 a c = 0 frame is its key: bit for bit on the CPU, >= 45 dB on the GPU.
TEST(MotionZero, ACZeroFrameIsItsKey) {
  core::HeadMotion still({0.0f, 5, face().mesh.head_height});
  still.speak(track_of("Bob made a map."), 0.0);
  for (const SourceCase& c : kSources) {
    auto src = source(c, face());
    ASSERT_TRUE(src);
    double worst = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : {std::pair{3, 9}, std::pair{0, 14}, std::pair{21, 1}}) {
      core::FrameDescription d;
      ASSERT_TRUE(core::FrameSampler(face().bank)
                      .describe(core::FrameState{std::uint16_t(a), std::uint16_t(b), 0}, d));
      d.head = core::head_transform(still.pose(0.3 * a), face().mesh.head_pivot);
      ASSERT_TRUE(d.head.identity());
      core::ImageRgba8 img;
      ASSERT_TRUE(src->render(d, img).ok());
      const double p = test::psnr(img, face().face.keys[std::size_t(a)].image);
      EXPECT_GE(p, 45.0) << c.name << " key " << a;
      if (!c.gl) {
        EXPECT_EQ(img.pixels, face().face.keys[std::size_t(a)].image.pixels) << a;
      }
      worst = std::min(worst, p);
    }
    std::printf("[ figures  ] %s: c = 0 at motion 0 vs the key, worst %.2f dB%s\n", c.name, worst,
                std::isinf(worst) ? " (identical)" : "");
  }
}

// The head path itself is exact at the identity: apply_head (the CPU's half of the vertex
// shader's term) leaves every position of every pass as it was, so motion 0's byte-identity
// does not rest on the renderers skipping the identity alone.
TEST(MotionZero, TheHeadTermAtTheIdentityLeavesEveryPositionAsItWas) {
  const core::FrameSampler sampler(face().bank);
  core::FrameGeometry g(face().mesh.node_count());
  std::vector<std::int16_t> moved;
  int passes = 0;
  for (const Frame& f : motion_zero_frames()) {
    ASSERT_TRUE(f.d.head.identity());
    sampler.positions(f.d, g);
    for (int p = 0; p < f.d.pass_count; ++p) {
      const auto& pos = g.positions[std::size_t(p)];
      moved.assign(pos.size(), 0);
      core::apply_head(f.d.head, face().mesh.head_weights, pos, moved);
      EXPECT_EQ(moved, pos) << f.t;
      ++passes;
    }
  }
  EXPECT_GT(passes, 20);
}

}  // namespace
}  // namespace talkface
