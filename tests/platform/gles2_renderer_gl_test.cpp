// Gles2Renderer on headless EGL (llvmpipe in CI), on the synthetic test face: the frame at
// c = 0 is the key, the mouth opens monotonically from CM to AA, static and streamed vertex
// paths agree, fit and fill place the face, and 1,000 frames leave no GL error and no object.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ostream>
#include <optional>
#include <random>
#include <string>

#include "gl/headless_context.hpp"
#include "gl/offscreen_target.hpp"
#include "image_compare.hpp"
#include "render/frame_source.hpp"
#include "synthetic_face.hpp"

namespace {

using talkface::core::ImageRgba8;
namespace core = talkface::core;
namespace gl = talkface::platform::gl;
namespace render = talkface::platform::render;

class Gles2RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto c = gl::HeadlessContext::create();
    ASSERT_TRUE(c.ok()) << c.error().message;
    ctx_.emplace(std::move(c.value()));
    auto f = render::prepare_face(talkface::test::synthetic_face(256));
    ASSERT_TRUE(f.ok()) << f.error().message;
    face_.emplace(std::move(f.value()));
    ASSERT_EQ(face_->bank.folds(), 0);
  }
  void TearDown() override {
    face_.reset();
    ctx_.reset();
  }
  talkface::core::Result<gl::Gles2Renderer> make(const gl::RendererOptions& o = {}) {
    return gl::Gles2Renderer::create(face_->face, face_->mesh, face_->bank, o);
  }
  // The paper's two-key frame A -> B at c, described by the core's sampler.
  core::FrameDescription two(int a, int b, float c) const {
    core::FrameSampler sampler(face_->bank);
    core::FrameDescription d;
    const auto cq = static_cast<std::uint16_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 32768.0f));
    EXPECT_TRUE(sampler.describe(core::FrameState{std::uint16_t(a), std::uint16_t(b), cq}, d));
    return d;
  }
  ImageRgba8 draw(gl::Gles2Renderer& r, const core::FrameDescription& f, int w, int h) {
    auto t = gl::OffscreenTarget::create(w, h);
    EXPECT_TRUE(t.ok());
    t.value().bind();
    r.draw(f, w, h);
    ImageRgba8 img;
    t.value().read_rgba(img);
    return img;
  }
  int key(const char* name) const { return face_->face.find_key(name); }

  std::optional<gl::HeadlessContext> ctx_;
  std::optional<render::RenderFace> face_;
};

struct KeyCase {
  const char* a;
  const char* b;
  gl::VertexPath path;
};
void PrintTo(const KeyCase& c, std::ostream* os) { *os << c.a << ">" << c.b << (c.path == gl::VertexPath::Static ? " static" : " streamed"); }

class CZeroIsTheKey : public Gles2RendererTest, public ::testing::WithParamInterface<KeyCase> {};

TEST_P(CZeroIsTheKey, FrameEqualsKeyImage) {
  const KeyCase& c = GetParam();
  gl::RendererOptions o;
  o.path = c.path;
  auto r = make(o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ImageRgba8 img = draw(r.value(), two(key(c.a), key(c.b), 0.0f), 256, 256);
  EXPECT_GE(talkface::test::psnr(img, face_->face.keys[std::size_t(key(c.a))].image), 45.0);
  // And c = 1 is key B.
  const ImageRgba8 end = draw(r.value(), two(key(c.a), key(c.b), 1.0f), 256, 256);
  EXPECT_GE(talkface::test::psnr(end, face_->face.keys[std::size_t(key(c.b))].image), 45.0);
}

INSTANTIATE_TEST_SUITE_P(Keys, CZeroIsTheKey,
                         ::testing::Values(KeyCase{"CM", "AA", gl::VertexPath::Static},
                                           KeyCase{"AA", "UW", gl::VertexPath::Static},
                                           KeyCase{"UW", "EH", gl::VertexPath::Static},
                                           KeyCase{"CM", "AA", gl::VertexPath::Streamed},
                                           KeyCase{"EH", "CM", gl::VertexPath::Streamed}));

TEST_F(Gles2RendererTest, MouthOpensMonotonicallyFromCmToAa) {
  auto r = make();
  ASSERT_TRUE(r.ok()) << r.error().message;
  // The mouth region of the mesh, where the dark opening grows.
  const auto& m = face_->mesh.mouth;
  int last = -1, first = 0;
  for (int i = 0; i <= 10; ++i) {
    const float c = float(i) / 10.0f;
    const ImageRgba8 img = draw(r.value(), two(key("CM"), key("AA"), c), 256, 256);
    const int d = talkface::test::dark_area(img, int(m.x0), int(m.y0), int(m.x1), int(m.y1));
    if (i == 0) first = d;
    EXPECT_GE(d, last) << "c = " << c;
    last = d;
  }
  EXPECT_GT(last, first * 3 + 200) << "AA's opening is far larger than CM's line between the lips";
}

TEST_F(Gles2RendererTest, StaticAndStreamedPathsAgree) {
  gl::RendererOptions so, st;
  st.path = gl::VertexPath::Streamed;
  auto a = make(so), b = make(st);
  ASSERT_TRUE(a.ok() && b.ok());
  for (float c : {0.2f, 0.5f, 0.8f}) {
    const auto f = two(key("UW"), key("AA"), c);
    EXPECT_GE(talkface::test::psnr(draw(a.value(), f, 256, 256), draw(b.value(), f, 256, 256)), 45.0) << c;
  }
}

struct FitCase {
  const char* name;
  gl::FitMode fit;
  int w, h;
  int bar_x, bar_y;  // a pixel that must be background (-1: none)
};
void PrintTo(const FitCase& c, std::ostream* os) { *os << c.name; }

class FitModes : public Gles2RendererTest, public ::testing::WithParamInterface<FitCase> {};

TEST_P(FitModes, PlaceTheFaceCentred) {
  const FitCase& c = GetParam();
  gl::RendererOptions o;
  o.fit = c.fit;
  o.background = {0.0f, 1.0f, 0.0f};
  auto r = make(o);
  ASSERT_TRUE(r.ok());
  const ImageRgba8 img = draw(r.value(), two(key("CM"), key("AA"), 0.0f), c.w, c.h);
  const ImageRgba8& k = face_->face.keys[std::size_t(key("CM"))].image;
  const auto is_green = [&](int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    return p[0] == 0 && p[1] == 255 && p[2] == 0;
  };
  if (c.bar_x >= 0) {
    EXPECT_TRUE(is_green(c.bar_x, c.bar_y));
  }
  // The image centre lands on the target centre (the nose column, the head's middle).
  const std::uint8_t* centre = img.at(c.w / 2, c.h / 2);
  const std::uint8_t* kc = k.at(128, 128);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(centre[ch], kc[ch], 6) << ch;
  // Fill leaves no background anywhere.
  if (c.fit == gl::FitMode::Fill) {
    for (auto [x, y] : {std::pair{0, 0}, std::pair{c.w - 1, c.h - 1}, std::pair{0, c.h / 2}}) EXPECT_FALSE(is_green(x, y));
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, FitModes,
                         ::testing::Values(FitCase{"fit_wide", gl::FitMode::Fit, 512, 256, 10, 128},
                                           FitCase{"fit_tall", gl::FitMode::Fit, 200, 400, 100, 5},
                                           FitCase{"fill_wide", gl::FitMode::Fill, 512, 256, -1, -1},
                                           FitCase{"fill_tall", gl::FitMode::Fill, 200, 400, -1, -1}),
                         [](const auto& p) { return std::string(p.param.name); });

TEST_F(Gles2RendererTest, ThousandFramesLeaveNoErrorAndNoObjects) {
  ASSERT_EQ(gl::take_gl_errors(), "");
  const gl::GlObjectCensus before = gl::count_gl_objects();
  for (gl::VertexPath path : {gl::VertexPath::Static, gl::VertexPath::Streamed}) {
    gl::RendererOptions o;
    o.path = path;
    auto r = make(o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    auto t = gl::OffscreenTarget::create(320, 240);
    ASSERT_TRUE(t.ok());
    t.value().bind();
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> k(0, r.value().key_count() - 1);
    std::uniform_real_distribution<float> cd(0.0f, 1.0f);
    r.value().draw(two(0, 1, 0.5f), 320, 240);
    core::FrameSampler sampler(face_->bank);
    const gl::GlObjectCensus during = gl::count_gl_objects();
    int errors = 0;
    // TALKFACE_TEST_REDUCED (set by the arm64/armhf test presets): llvmpipe under qemu-user is
    // some 35 times slower, and 2 x 1000 frames outlast the test timeout there.
    const int frames = std::getenv("TALKFACE_TEST_REDUCED") != nullptr ? 100 : 1000;
    for (int i = 0; i < frames; ++i) {
      // Two-key frames mostly, some with three and four keys (co-articulation).
      core::FrameDescription f = two(k(rng), k(rng), cd(rng));
      if (i % 7 == 0) {
        core::BlendState b;
        b.count = std::uint8_t(3 + i % 2);
        for (int j = 0; j < 4; ++j) b.keys[std::size_t(j)] = {std::uint16_t(k(rng)), std::uint16_t(2000 + 3000 * j)};
        EXPECT_TRUE(sampler.describe(b, f));
      }
      r.value().draw(f, 320, 240);
      errors += glGetError() != GL_NO_ERROR ? 1 : 0;
    }
    glFinish();
    EXPECT_EQ(errors, 0);
    EXPECT_EQ(gl::count_gl_objects(), during) << "frames made GL objects";
  }
  EXPECT_EQ(gl::count_gl_objects(), before) << "renderer or target left GL objects behind";
}

}  // namespace
