#pragma once
// BareBlend: the ceiling a talkface frame is held against, a full-screen quad that mixes two
// key-sized textures (mix(A, B, c)), or four (a weighted sum, as a 4-key frame blends), with
// nothing else: no mesh, no warp. Benchmark-only code.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gl/gl_handles.hpp"
#include "talkface/core/result.hpp"

namespace talkface::bench {

class BareBlend {
 public:
  /// `textures` is 2 or 4.
  static core::Result<BareBlend> create(int texture_size, int textures = 2) {
    BareBlend b;
    b.count_ = textures == 4 ? 4 : 2;
    auto program = platform::gl::link_program("BareBlend", R"(
attribute vec2 a_pos;
varying vec2 v_uv;
void main() { v_uv = a_pos * 0.5 + 0.5; gl_Position = vec4(a_pos, 0.0, 1.0); }
)",
                                              b.count_ == 2 ? R"(
precision mediump float;
uniform sampler2D u_a;
uniform sampler2D u_b;
uniform float u_c;
varying vec2 v_uv;
void main() { gl_FragColor = mix(texture2D(u_a, v_uv), texture2D(u_b, v_uv), u_c); }
)"
                                                            : R"(
precision mediump float;
uniform sampler2D u_a;
uniform sampler2D u_b;
uniform sampler2D u_t2;
uniform sampler2D u_t3;
uniform float u_c;
varying vec2 v_uv;
void main() {
  vec4 w = vec4(0.4 - 0.2 * u_c, 0.3, 0.2, 0.1 + 0.2 * u_c);
  gl_FragColor = texture2D(u_a, v_uv) * w.x + texture2D(u_b, v_uv) * w.y +
                 texture2D(u_t2, v_uv) * w.z + texture2D(u_t3, v_uv) * w.w;
}
)",
                                              {"a_pos"});
    if (!program) return program.error();
    b.program_ = std::move(program.value());
    // Two textures with content (gradients and rings), so that sampling is not of a constant.
    std::vector<std::uint8_t> pixels(std::size_t(texture_size) * std::size_t(texture_size) * 4);
    for (int t = 0; t < b.count_; ++t) {
      for (int y = 0; y < texture_size; ++y)
        for (int x = 0; x < texture_size; ++x) {
          std::uint8_t* p = &pixels[(std::size_t(y) * std::size_t(texture_size) + std::size_t(x)) * 4];
          const double r = std::hypot(x - texture_size / 2, y - texture_size / 2);
          p[0] = std::uint8_t(x * 255 / texture_size);
          p[1] = std::uint8_t(y * 255 / texture_size);
          p[2] = std::uint8_t(127.5 + 127.5 * std::sin(r * (0.07 + 0.04 * t)));
          p[3] = 255;
        }
      b.textures_[t] = platform::gl::make_texture();
      glBindTexture(GL_TEXTURE_2D, b.textures_[t].get());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, texture_size, texture_size, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   pixels.data());
    }
    const float quad[] = {-1, -1, 1, -1, -1, 1, 1, 1};
    b.quad_ = platform::gl::make_buffer();
    glBindBuffer(GL_ARRAY_BUFFER, b.quad_.get());
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    b.u_c_ = glGetUniformLocation(b.program_.get(), "u_c");
    glUseProgram(b.program_.get());
    glUniform1i(glGetUniformLocation(b.program_.get(), "u_a"), 0);
    glUniform1i(glGetUniformLocation(b.program_.get(), "u_b"), 1);
    for (int t = 2; t < b.count_; ++t)
      glUniform1i(glGetUniformLocation(b.program_.get(), ("u_t" + std::to_string(t)).c_str()), t);
    glUseProgram(0);
    return b;
  }

  void draw(int width, int height, float c) {
    glViewport(0, 0, width, height);
    glUseProgram(program_.get());
    glUniform1f(u_c_, c);
    for (int t = count_ - 1; t >= 0; --t) {
      glActiveTexture(GL_TEXTURE0 + GLenum(t));
      glBindTexture(GL_TEXTURE_2D, textures_[t].get());
    }
    glBindBuffer(GL_ARRAY_BUFFER, quad_.get());
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glDisableVertexAttribArray(0);
  }

 private:
  BareBlend() = default;
  platform::gl::Program program_;
  int count_ = 2;
  platform::gl::Texture textures_[4];
  platform::gl::Buffer quad_;
  GLint u_c_ = -1;
};

}  // namespace talkface::bench
