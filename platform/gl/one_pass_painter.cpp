/// \file one_pass_painter.cpp
/// One draw call for a frame of 2-4 keys: the mean geometry of the passes, each key's own
/// texture coordinates, the textures blended in the fragment shader.

#include "gl/one_pass_painter.hpp"

#include <string>

#include "gl/gles2_renderer.hpp"
#include "talkface/core/warp/pass_spread.hpp"

namespace talkface::platform::gl {

namespace {

// KEYS (2-4) and STREAMED are defined in front. Q12.4 GL_SHORT attributes scaled in the shader,
// as in Gles2Renderer's program. p is the frame's node position in image pixels x 16 before the
// placement, where the head transform applies, as in the per-key program: T is affine, so the
// mean of the passes moved by the head is the head-moved mean.
constexpr const char* kVertexShader = R"(
attribute vec2 a_pos;
attribute vec2 a_r0;
attribute vec2 a_r1;
#if KEYS > 2
attribute vec2 a_r2;
#endif
#if KEYS > 3
attribute vec2 a_r3;
#endif
attribute vec2 a_d0;
attribute vec2 a_d1;
attribute float a_head;
uniform vec4 u_xform;
uniform vec4 u_head_m;
uniform vec2 u_head_b;
uniform vec2 u_uv_scale;
uniform vec4 u_geometry;  // the blend weights again, highp: the fragment's are mediump
uniform float u_cross;
varying vec2 v_uv0;
varying vec2 v_uv1;
#if KEYS > 2
varying vec2 v_uv2;
#endif
#if KEYS > 3
varying vec2 v_uv3;
#endif
void main() {
#ifdef STREAMED
  vec2 p = a_pos;  // core::mean_positions, uploaded this frame
#else
  // The mean of the two passes: w0 (r0 + w1 D01) + w1 (r1 + w0 D10).
  vec2 p = u_geometry.x * a_r0 + u_geometry.y * a_r1 + u_cross * (a_d0 + a_d1);
#endif
  // The head transform T(p) = M p + b (b in Q12.4) by the node's head weight (head_rig.hpp).
  p += a_head * (vec2(dot(u_head_m.xy, p), dot(u_head_m.zw, p)) + u_head_b - p);
  v_uv0 = a_r0 * u_uv_scale;
  v_uv1 = a_r1 * u_uv_scale;
#if KEYS > 2
  v_uv2 = a_r2 * u_uv_scale;
#endif
#if KEYS > 3
  v_uv3 = a_r3 * u_uv_scale;
#endif
  gl_Position = vec4(p * u_xform.xy + u_xform.zw, 0.0, 1.0);
}
)";

// mediump only, as in the per-key program; the sum is quantised once, when it is written.
constexpr const char* kFragmentShader = R"(
precision mediump float;
uniform sampler2D u_tex0;
uniform sampler2D u_tex1;
uniform sampler2D u_tex2;
uniform sampler2D u_tex3;
uniform vec4 u_blend;
varying vec2 v_uv0;
varying vec2 v_uv1;
#if KEYS > 2
varying vec2 v_uv2;
#endif
#if KEYS > 3
varying vec2 v_uv3;
#endif
void main() {
  vec4 s = texture2D(u_tex0, v_uv0) * u_blend.x + texture2D(u_tex1, v_uv1) * u_blend.y;
#if KEYS > 2
  s += texture2D(u_tex2, v_uv2) * u_blend.z;
#endif
#if KEYS > 3
  s += texture2D(u_tex3, v_uv3) * u_blend.w;
#endif
  gl_FragColor = s;
}
)";

enum Attribute : GLuint { kPos = 0, kR0 = 1, kD0 = 5, kD1 = 6, kHead = 7, kAttributeEnd = 8 };

}  // namespace

core::Result<OnePassPainter> OnePassPainter::create(const core::DisplacementBank& bank,
                                                    VertexPath path, Borrowed names) {
  OnePassPainter p;
  p.bank_ = &bank;
  p.names_ = std::move(names);
  p.static_pairs_ = path == VertexPath::Static;
  p.mean_.assign(std::size_t(2 * bank.node_count()), 0);
  for (int n = 2; n <= core::kMaxBlendKeys; ++n) {
    const bool streamed = n > 2 || !p.static_pairs_;
    const std::string defines = "#define KEYS " + std::to_string(n) + "\n";
    auto program = link_program(
        "OnePassPainter (" + std::to_string(n) + " keys)",
        defines + (streamed ? "#define STREAMED\n" : "") + kVertexShader, defines + kFragmentShader,
        {"a_pos", "a_r0", "a_r1", "a_r2", "a_r3", "a_d0", "a_d1", "a_head"});
    if (!program) return program.error();
    Keyed& k = p.programs_[std::size_t(n - 2)];
    k.program = std::move(program.value());
    const GLuint id = k.program.get();
    k.u_xform = glGetUniformLocation(id, "u_xform");
    k.u_uv_scale = glGetUniformLocation(id, "u_uv_scale");
    k.u_blend = glGetUniformLocation(id, "u_blend");
    k.u_geometry = glGetUniformLocation(id, "u_geometry");
    k.u_cross = glGetUniformLocation(id, "u_cross");
    k.u_head_m = glGetUniformLocation(id, "u_head_m");
    k.u_head_b = glGetUniformLocation(id, "u_head_b");
    glUseProgram(id);
    for (int t = 0; t < n; ++t)
      glUniform1i(glGetUniformLocation(id, ("u_tex" + std::to_string(t)).c_str()), t);
  }
  glUseProgram(0);
  for (Buffer& b : p.stream_) {
    b = make_buffer();
    glBindBuffer(GL_ARRAY_BUFFER, b.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(p.mean_.size() * 2), nullptr,
                 GL_STREAM_DRAW);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return p;
}

void OnePassPainter::draw(const core::FrameDescription& d, const Placement& placement, int width,
                          int height) {
  const int n = d.pass_count;
  const Keyed& k = programs_[std::size_t(n - 2)];
  glUseProgram(k.program.get());
  const float s = placement.scale;
  // Q12.4 image pixels (y down) -> normalised device coordinates (y up), as Gles2Renderer does.
  glUniform4f(k.u_xform, 2.0f * s / (16.0f * float(width)), -2.0f * s / (16.0f * float(height)),
              2.0f * placement.offset_x / float(width) - 1.0f,
              1.0f - 2.0f * placement.offset_y / float(height));
  glUniform2f(k.u_uv_scale, 1.0f / (16.0f * float(names_.image_width)),
              1.0f / (16.0f * float(names_.image_height)));
  float blend[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) blend[i] = float(d.passes[std::size_t(i)].blend_q15) / 32768.0f;
  glUniform4f(k.u_blend, blend[0], blend[1], blend[2], blend[3]);
  glUniform4f(k.u_geometry, blend[0], blend[1], blend[2], blend[3]);
  glUniform4f(k.u_head_m, d.head.m00, d.head.m01, d.head.m10, d.head.m11);
  glUniform2f(k.u_head_b, d.head.bx * float(core::kQ4One), d.head.by * float(core::kQ4One));
  glBindBuffer(GL_ARRAY_BUFFER, names_.head);
  glVertexAttribPointer(kHead, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(kHead);

  const std::size_t block_bytes = mean_.size() * 2;
  glBindBuffer(GL_ARRAY_BUFFER, names_.rest);
  for (int i = 0; i < n; ++i) {
    const GLuint attr = kR0 + GLuint(i);
    glVertexAttribPointer(
        attr, 2, GL_SHORT, GL_FALSE, 0,
        reinterpret_cast<const void*>(std::size_t(d.passes[std::size_t(i)].key) * block_bytes));
    glEnableVertexAttribArray(attr);
    glActiveTexture(GL_TEXTURE0 + GLenum(i));
    glBindTexture(GL_TEXTURE_2D, names_.textures[d.passes[std::size_t(i)].key]);
  }
  if (n == 2 && static_pairs_) {
    // Each pass's term weight is the other pass's blend weight (FrameSampler::describe).
    glUniform1f(k.u_cross, blend[0] * blend[1]);
    glBindBuffer(GL_ARRAY_BUFFER, names_.maps);
    for (int i = 0; i < 2; ++i) {
      glVertexAttribPointer(kD0 + GLuint(i), 2, GL_SHORT, GL_FALSE, 0,
                            reinterpret_cast<const void*>(
                                std::size_t(d.passes[std::size_t(i)].terms[0].pair) * block_bytes));
      glEnableVertexAttribArray(kD0 + GLuint(i));
    }
  } else {
    core::mean_positions(*bank_, d, mean_);
    glBindBuffer(GL_ARRAY_BUFFER, stream_[std::size_t(next_stream_)].get());
    next_stream_ = (next_stream_ + 1) % int(stream_.size());
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(block_bytes), mean_.data());
    glVertexAttribPointer(kPos, 2, GL_SHORT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(kPos);
  }
  glDisable(GL_BLEND);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, names_.indices);
  glDrawElements(GL_TRIANGLES, names_.index_count, GL_UNSIGNED_SHORT, nullptr);

  for (GLuint a = kPos; a < kAttributeEnd; ++a) glDisableVertexAttribArray(a);
  for (int i = n - 1; i >= 0; --i) {
    glActiveTexture(GL_TEXTURE0 + GLenum(i));
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glUseProgram(0);
}

}  // namespace talkface::platform::gl
