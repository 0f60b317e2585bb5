/// \file offscreen_target.cpp
/// FBO with an RGBA8 texture, and read-back in ImageRgba8's row order.

#include "gl/offscreen_target.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

namespace talkface::platform::gl {

core::Result<OffscreenTarget> OffscreenTarget::create(int width, int height) {
  const std::string what = "talkface::platform::gl::OffscreenTarget::create(" +
                           std::to_string(width) + "x" + std::to_string(height) + ")";
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size)
    return core::Error{what + ": size outside 1.." + std::to_string(max_size)};
  OffscreenTarget t;
  t.width_ = width;
  t.height_ = height;
  t.color_ = make_texture();
  glBindTexture(GL_TEXTURE_2D, t.color_.get());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindTexture(GL_TEXTURE_2D, 0);
  t.fbo_ = make_framebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo_.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.color_.get(), 0);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return core::Error{what + ": framebuffer incomplete (status 0x" + [&] {
      char b[16];
      std::snprintf(b, sizeof b, "%04x", status);
      return std::string(b);
    }() + ")"};
  }
  const std::string err = take_gl_errors();
  if (!err.empty()) return core::Error{what + ": " + err};
  glViewport(0, 0, width, height);
  return t;
}

void OffscreenTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.get());
  glViewport(0, 0, width_, height_);
}

void OffscreenTarget::read_rgba(core::ImageRgba8& out) const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.get());
  read_bound_framebuffer(width_, height_, out);
}

void read_bound_framebuffer(int width, int height, core::ImageRgba8& out) {
  if (out.width != width || out.height != height) out = core::ImageRgba8(width, height);
  // Rows are tightly packed (4 bytes a pixel): a pack alignment of 4 is right.
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, out.pixels.data());
  const std::size_t row = std::size_t(width) * 4;
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = out.pixels.data() + std::size_t(y) * row;
    std::uint8_t* b = out.pixels.data() + std::size_t(height - 1 - y) * row;
    std::swap_ranges(a, a + row, b);
  }
}

}  // namespace talkface::platform::gl
