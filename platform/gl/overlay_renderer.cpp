#include "gl/overlay_renderer.hpp"

namespace talkface::platform::gl {
namespace {

// The quad is the unit square; u_rect places it in clip space (x0, y0, x1, y1).
constexpr const char* kVertex = R"(
attribute vec2 a_uv;
uniform vec4 u_rect;
varying mediump vec2 v_uv;
void main() {
  v_uv = a_uv;
  gl_Position = vec4(mix(u_rect.xy, u_rect.zw, a_uv), 0.0, 1.0);
}
)";

constexpr const char* kFragment = R"(
precision mediump float;
uniform sampler2D u_tex;
varying mediump vec2 v_uv;
void main() { gl_FragColor = texture2D(u_tex, v_uv); }
)";

}  // namespace

core::Result<OverlayRenderer> OverlayRenderer::create() {
  auto prog = link_program("overlay", kVertex, kFragment, {"a_uv"});
  if (!prog) return prog.error();
  OverlayRenderer o;
  o.program_ = std::move(prog.value());
  o.u_rect_ = glGetUniformLocation(o.program_.get(), "u_rect");
  o.u_tex_ = glGetUniformLocation(o.program_.get(), "u_tex");
  o.texture_ = make_texture();
  glBindTexture(GL_TEXTURE_2D, o.texture_.get());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  o.quad_ = make_buffer();
  const GLfloat quad[] = {0, 0, 1, 0, 0, 1, 1, 1};  // a triangle strip over the unit square
  glBindBuffer(GL_ARRAY_BUFFER, o.quad_.get());
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (const std::string err = take_gl_errors(); !err.empty())
    return core::Error{"overlay: setup: " + err};
  return o;
}

void OverlayRenderer::upload(const core::ImageRgba8& image) {
  glBindTexture(GL_TEXTURE_2D, texture_.get());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (image.width == width_ && image.height == height_)
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                    image.pixels.data());
  else
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 image.pixels.data());
  glBindTexture(GL_TEXTURE_2D, 0);
  width_ = image.width;
  height_ = image.height;
}

void OverlayRenderer::draw(int x, int y_top, int fb_width, int fb_height) const {
  if (width_ == 0 || fb_width <= 0 || fb_height <= 0) return;
  // Pixels (y down) to clip space (y up). Texture row 0 is the image's top row, drawn at the
  // top of the rectangle, so v runs 0 at the top edge: the quad's uv.y = 0 maps to y0 = top.
  const float x0 = 2.f * float(x) / float(fb_width) - 1.f;
  const float x1 = 2.f * float(x + width_) / float(fb_width) - 1.f;
  const float y0 = 1.f - 2.f * float(y_top) / float(fb_height);
  const float y1 = 1.f - 2.f * float(y_top + height_) / float(fb_height);
  glViewport(0, 0, fb_width, fb_height);
  glUseProgram(program_.get());
  glUniform4f(u_rect_, x0, y0, x1, y1);
  glUniform1i(u_tex_, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_.get());
  glBindBuffer(GL_ARRAY_BUFFER, quad_.get());
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnable(GL_BLEND);
  // Straight alpha "over"; the destination's alpha keeps its own.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glDisable(GL_BLEND);
  glDisableVertexAttribArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glUseProgram(0);
}

}  // namespace talkface::platform::gl
