#pragma once
/// \file overlay_renderer.hpp
/// OverlayRenderer: lays an RGBA image with straight alpha (the caption band) over the current
/// framebuffer at a pixel rectangle, blended "over". The image is uploaded only when the caller
/// says it changed, so a steady caption costs one textured quad per frame.

#include "gl/gl_handles.hpp"
#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::gl {

class OverlayRenderer {
 public:
  /// Compiles the overlay program in the current context.
  static core::Result<OverlayRenderer> create();

  /// Uploads `image` as the overlay's texture (after it changed).
  void upload(const core::ImageRgba8& image);

  /// Draws the uploaded image at (x, y_top) in pixels from the framebuffer's top-left, in a
  /// framebuffer of fb_width x fb_height. Nothing is drawn before the first upload. Leaves
  /// blending off and no program bound.
  void draw(int x, int y_top, int fb_width, int fb_height) const;

 private:
  OverlayRenderer() = default;
  Program program_;
  Texture texture_;
  Buffer quad_;
  GLint u_rect_ = -1, u_tex_ = -1;
  int width_ = 0, height_ = 0;
};

}  // namespace talkface::platform::gl
