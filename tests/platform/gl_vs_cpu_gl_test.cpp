// The GLES2 renderer against the core's CPU reference renderer, frame by frame, over a table of
// transitions and blend positions, on the synthetic test face and on the generated default
// face: PSNR >= 40 dB everywhere (both vertex paths), and >= 45 dB against the key at c = 0.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <ostream>
#include <string>

#include "face/face_loader.hpp"
#include "image_compare.hpp"
#include "render/frame_source.hpp"
#include "synthetic_face.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace {

namespace core = talkface::core;
namespace render = talkface::platform::render;
using core::ImageRgba8;

struct Transition {
  const char* a;
  const char* b;
};

struct FaceCase {
  const char* name;
  bool default_face;
  std::vector<Transition> transitions;
};
void PrintTo(const FaceCase& c, std::ostream* os) { *os << c.name; }

// Blend positions: the ends, the middle, and points near the ends where one pass is faint.
const float kCs[] = {0.0f, 0.05f, 0.25f, 0.5f, 0.75f, 0.95f, 1.0f};

core::Result<render::RenderFace> load(const FaceCase& c) {
  if (!c.default_face) return render::prepare_face(talkface::test::synthetic_face(256));
  talkface::platform::face::FaceLoadOptions lo;
  lo.check_fold_overs = false;
  auto f = talkface::platform::face::load_face(std::string(TALKFACE_BUILD_ASSETS_DIR) + "/faces/default", lo);
  if (!f) return f.error();
  return render::prepare_face(std::move(f.value()));
}

class GlVsCpu : public ::testing::TestWithParam<FaceCase> {};

TEST_P(GlVsCpu, FramesAgreeWithTheReference) {
  const FaceCase& fc = GetParam();
  auto face = load(fc);
  ASSERT_TRUE(face.ok()) << face.error().message;
  const render::RenderFace& rf = face.value();
  render::SourceOptions so;  // the face's own size: no resampling on either side
  auto cpu = render::make_cpu_source(rf, so);
  ASSERT_TRUE(cpu.ok()) << cpu.error().message;
  for (auto path : {talkface::platform::gl::VertexPath::Static, talkface::platform::gl::VertexPath::Streamed}) {
    so.path = path;
    auto gpu = render::make_gl_source(rf, so);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    core::FrameSampler sampler(rf.bank);
    ImageRgba8 g, c;
    double worst = 1e9;
    std::string worst_at;
    for (const Transition& t : fc.transitions) {
      const int a = rf.face.find_key(t.a), b = rf.face.find_key(t.b);
      ASSERT_GE(a, 0) << t.a;
      ASSERT_GE(b, 0) << t.b;
      for (float cv : kCs) {
        core::FrameDescription d;
        ASSERT_TRUE(sampler.describe(
            core::FrameState{std::uint16_t(a), std::uint16_t(b), std::uint16_t(std::lround(cv * 32768.0f))}, d));
        ASSERT_TRUE(gpu.value()->render(d, g).ok());
        ASSERT_TRUE(cpu.value()->render(d, c).ok());
        const double p = talkface::test::psnr(g, c);
        EXPECT_GE(p, 40.0) << t.a << ">" << t.b << " c=" << cv << (path == talkface::platform::gl::VertexPath::Static ? " static" : " streamed");
        if (p < worst) worst = p, worst_at = std::string(t.a) + ">" + t.b + " c=" + std::to_string(cv);
        if (cv == 0.0f) {
          EXPECT_GE(talkface::test::psnr(g, rf.face.keys[std::size_t(a)].image), 45.0) << t.a;
        }
      }
    }
    // Three keys at once (co-articulation): the general form agrees too.
    core::BlendState bs;
    bs.count = 3;
    bs.keys[0] = {std::uint16_t(rf.face.find_key(fc.transitions[0].a)), 16000};
    bs.keys[1] = {std::uint16_t(rf.face.find_key(fc.transitions[0].b)), 10000};
    bs.keys[2] = {std::uint16_t(rf.face.find_key(fc.transitions.back().b)), 6768};
    core::FrameDescription d;
    ASSERT_TRUE(sampler.describe(bs, d));
    ASSERT_TRUE(gpu.value()->render(d, g).ok());
    ASSERT_TRUE(cpu.value()->render(d, c).ok());
    EXPECT_GE(talkface::test::psnr(g, c), 40.0) << "three keys";
    // The head transform at its extremes (head_rig.hpp): the vertex shader's head term and the
    // CPU reference's apply_head agree as the plain frames do.
    if (rf.mesh.has_head_rig()) {
      const float shift = 0.015f * rf.mesh.head_height;
      for (const core::HeadPose pose : {core::HeadPose{0.0349f, shift, 0, 0.01f}, core::HeadPose{-0.0349f, 0, -shift, -0.01f}}) {
        ASSERT_TRUE(sampler.describe(core::FrameState{std::uint16_t(rf.face.find_key(fc.transitions[0].a)),
                                                      std::uint16_t(rf.face.find_key(fc.transitions[0].b)), 16384},
                                     d));
        d.head = core::head_transform(pose, rf.mesh.head_pivot);
        ASSERT_TRUE(gpu.value()->render(d, g).ok());
        ASSERT_TRUE(cpu.value()->render(d, c).ok());
        const double p = talkface::test::psnr(g, c);
        EXPECT_GE(p, 40.0) << "head roll " << pose.roll;
        std::printf("[ figures  ] %s: head at an extreme (roll %+.1f deg), GPU/CPU PSNR %.2f dB\n", fc.name,
                    double(pose.roll) * 180.0 / M_PI, p);
      }
    }
    std::printf("[ figures  ] %s %s: worst GPU/CPU PSNR %.2f dB at %s\n", fc.name,
                path == talkface::platform::gl::VertexPath::Static ? "static" : "streamed", worst, worst_at.c_str());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faces, GlVsCpu,
    ::testing::Values(FaceCase{"synthetic", false, {{"CM", "AA"}, {"AA", "UW"}, {"UW", "EH"}, {"EH", "CM"}}},
                      FaceCase{"default_face",
                               true,
                               {{"CM", "AA"}, {"AA", "P"}, {"P", "UW"}, {"UW", "IY"}, {"IY", "F"}, {"F", "TH"},
                                {"TH", "OW"}, {"OW", "CM"}, {"AY", "W"}, {"CH", "AE"}}}),
    [](const auto& p) { return std::string(p.param.name); });

}  // namespace
