/// \file frame_source.cpp
/// Face preparation and the GL and CPU frame sources.

#include "render/frame_source.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "gl/headless_context.hpp"
#include "gl/offscreen_target.hpp"
#include "talkface/core/warp/cpu_renderer.hpp"

namespace talkface::platform::render {

core::Result<RenderFace> prepare_face(core::FaceModel face) {
  auto mesh = core::build_face_mesh(face);
  if (!mesh) return mesh.error();
  auto bank = core::DisplacementBank::build(face, mesh.value(), core::WarpSettings{});
  if (!bank) return bank.error();
  return RenderFace{std::move(face), std::move(mesh.value()), std::move(bank.value())};
}

int key_of(const core::FaceModel& face, core::Viseme v) {
  return face.find_key(core::viseme_name(v));
}

namespace {

int or_face(int requested, int face_size) { return requested > 0 ? requested : face_size; }

class GlSource final : public FrameSource {
 public:
  GlSource(gl::HeadlessContext ctx, gl::OffscreenTarget target, gl::Gles2Renderer renderer)
      : ctx_(std::move(ctx)),
        target_(std::move(target)),
        renderer_(std::move(renderer)),
        description_("gles2: " + ctx_.description()) {}
  // Members die in reverse order: renderer and target (GL objects) before the context.

  core::Status render(const core::FrameDescription& d, core::ImageRgba8& out) override {
    target_.bind();
    renderer_.draw(d, target_.width(), target_.height());
    target_.read_rgba(out);
    // glGetError once a frame is cheap next to the read-back; errors are returned, not logged.
    if (auto e = gl::take_gl_errors(); !e.empty()) return core::Error{"gles2: frame: " + e};
    return {};
  }
  const std::string& description() const override { return description_; }
  int width() const override { return target_.width(); }
  int height() const override { return target_.height(); }

 private:
  gl::HeadlessContext ctx_;
  gl::OffscreenTarget target_;
  gl::Gles2Renderer renderer_;
  std::string description_;
};

class CpuSource final : public FrameSource {
 public:
  CpuSource(const RenderFace& face, const SourceOptions& o, int w, int h)
      : face_(face),
        options_(o),
        width_(w),
        height_(h),
        sampler_(face.bank),
        geometry_(face.bank.node_count()),
        renderer_(face.face.width(), face.face.height()),
        native_(face.face.width(), face.face.height()),
        description_("cpu: core reference renderer at " + std::to_string(face.face.width()) + "x" +
                     std::to_string(face.face.height()) +
                     (w == face.face.width() && h == face.face.height() ? "" : ", resampled")) {}

  core::Status render(const core::FrameDescription& d, core::ImageRgba8& out) override {
    sampler_.positions(d, geometry_);
    if (!renderer_.render(face_.face, face_.mesh, face_.bank.rest(), d, geometry_, native_))
      return core::Error{"cpu: frame refused (sizes disagree)"};
    if (out.width != width_ || out.height != height_) out = core::ImageRgba8(width_, height_);
    place_image(native_, options_.fit, options_.background, out);
    return {};
  }
  const std::string& description() const override { return description_; }
  int width() const override { return width_; }
  int height() const override { return height_; }

 private:
  const RenderFace& face_;
  SourceOptions options_;
  int width_, height_;
  core::FrameSampler sampler_;
  core::FrameGeometry geometry_;
  core::CpuRenderer renderer_;
  core::ImageRgba8 native_;
  std::string description_;
};

}  // namespace

void place_image(const core::ImageRgba8& src, FitMode fit, std::array<std::uint8_t, 3> background,
                 core::ImageRgba8& dst) {
  if (src.width == dst.width && src.height == dst.height) {
    dst.pixels = src.pixels;
    return;
  }
  const gl::Placement pl = gl::place(fit, src.width, src.height, dst.width, dst.height);
  const float inv = 1.0f / pl.scale;
  for (int y = 0; y < dst.height; ++y) {
    // Source coordinates of this pixel's centre, in texel units with centres at integers.
    const float sy = (float(y) + 0.5f - pl.offset_y) * inv - 0.5f;
    for (int x = 0; x < dst.width; ++x) {
      const float sx = (float(x) + 0.5f - pl.offset_x) * inv - 0.5f;
      std::uint8_t* o = dst.at(x, y);
      if (sx < -0.5f || sy < -0.5f || sx > float(src.width) - 0.5f ||
          sy > float(src.height) - 0.5f) {
        o[0] = background[0], o[1] = background[1], o[2] = background[2], o[3] = 255;
        continue;
      }
      const int x0 = std::clamp(int(std::floor(sx)), 0, src.width - 1),
                y0 = std::clamp(int(std::floor(sy)), 0, src.height - 1);
      const int x1 = std::min(x0 + 1, src.width - 1), y1 = std::min(y0 + 1, src.height - 1);
      const float fx = std::clamp(sx - float(x0), 0.0f, 1.0f),
                  fy = std::clamp(sy - float(y0), 0.0f, 1.0f);
      const std::uint8_t *a = src.at(x0, y0), *b = src.at(x1, y0), *c = src.at(x0, y1),
                         *e = src.at(x1, y1);
      for (int ch = 0; ch < 4; ++ch) {
        const float top = float(a[ch]) + (float(b[ch]) - float(a[ch])) * fx;
        const float bottom = float(c[ch]) + (float(e[ch]) - float(c[ch])) * fx;
        o[ch] = std::uint8_t(std::lround(top + (bottom - top) * fy));
      }
    }
  }
}

core::Result<std::unique_ptr<FrameSource>> make_cpu_source(const RenderFace& face,
                                                           const SourceOptions& options) {
  if (face.face.keys.empty()) return core::Error{"cpu: face has no keys"};
  const int w = or_face(options.width, face.face.width()),
            h = or_face(options.height, face.face.height());
  return std::unique_ptr<FrameSource>(new CpuSource(face, options, w, h));
}

core::Result<std::unique_ptr<FrameSource>> make_gl_source(const RenderFace& face,
                                                          const SourceOptions& options) {
  auto ctx = gl::HeadlessContext::create();
  if (!ctx) return ctx.error();
  const int w = or_face(options.width, face.face.width()),
            h = or_face(options.height, face.face.height());
  auto target = gl::OffscreenTarget::create(w, h);
  if (!target) return target.error();
  gl::RendererOptions ro;
  ro.fit = options.fit;
  ro.path = options.path;
  ro.passes = options.passes;
  for (int i = 0; i < 3; ++i)
    ro.background[std::size_t(i)] = float(options.background[std::size_t(i)]) / 255.0f;
  auto renderer = gl::Gles2Renderer::create(face.face, face.mesh, face.bank, ro);
  if (!renderer) return renderer.error();
  return std::unique_ptr<FrameSource>(
      new GlSource(std::move(ctx.value()), std::move(target.value()), std::move(renderer.value())));
}

}  // namespace talkface::platform::render
