#pragma once
/// \file offscreen_target.hpp
/// OffscreenTarget: a framebuffer object of a given size with an RGBA8 colour texture, the
/// render target of headless rendering. GLES2 core has no RGBA8 renderbuffer format, so the
/// colour buffer is a texture (which also lets a later pass sample it).

#include "gl/gl_handles.hpp"
#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::gl {

/// Owns the FBO and its colour texture; needs the creating context current. Move-only.
class OffscreenTarget {
 public:
  /// A complete FBO of width x height pixels, or an error naming the size and the GL status.
  static core::Result<OffscreenTarget> create(int width, int height);

  /// Binds the FBO and sets the viewport to the whole target.
  void bind() const;

  /// Reads the target into `out` (resized if needed; top row first, as ImageRgba8 wants, so
  /// GL's bottom-up rows are flipped). Waits for rendering to finish. Allocates only when
  /// `out` has the wrong size.
  void read_rgba(core::ImageRgba8& out) const;

  int width() const { return width_; }
  int height() const { return height_; }
  GLuint framebuffer() const { return fbo_.get(); }
  GLuint color_texture() const { return color_.get(); }

 private:
  OffscreenTarget() = default;
  int width_ = 0;
  int height_ = 0;
  Texture color_;
  Framebuffer fbo_;
};

/// Reads the bound framebuffer's width x height pixels into `out` (resized if needed), top row
/// first: GL's bottom-up rows are flipped. The one readback for FBOs and the KMS back buffer.
void read_bound_framebuffer(int width, int height, core::ImageRgba8& out);

}  // namespace talkface::platform::gl
