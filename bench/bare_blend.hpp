#pragma once
// BareBlend: the ceiling a talkface frame is held against, a full-screen quad that mixes two
// textures (mix(A, B, c)), or four (a weighted sum, as a 4-key frame blends), with nothing
// else: no mesh, no warp, no clear. The textures are of a given size: the face's own (912x512
// for the default face) for the like-for-like ceiling, or 512x512 as the bench had before.
// Benchmark-only code.
//
// The parts of a talkface frame can be added one at a time (BareBlendParts), so that the
// bench measures what each costs on its own: a clear of the target before the draw, the face
// mesh (its triangles, placed as fill places the face) instead of the quad, and one texture
// coordinate per texture (each key's own rest layout) instead of one for all.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gl/gl_handles.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_mesh.hpp"

namespace talkface::bench {

/// What a talkface frame has that the bare blend has not; all off is the bare blend.
struct BareBlendParts {
  bool clear = false;                    ///< glClear of the target before the draw
  const core::FaceMesh* mesh = nullptr;  ///< draw its triangles (fill placement), not a quad
  bool uv_per_texture = false;           ///< with `mesh`: texture t samples at key t's layout
};

class BareBlend {
 public:
  using Parts = BareBlendParts;

  /// `textures` is 2 or 4, each width x height texels. With parts.mesh, the mesh (which must
  /// outlive the BareBlend) is of an image of that size.
  static core::Result<BareBlend> create(int width, int height, int textures = 2, Parts parts = {}) {
    BareBlend b;
    b.count_ = textures == 4 ? 4 : 2;
    b.parts_ = parts;
    b.width_ = width;
    b.height_ = height;
    const int uvs = parts.mesh != nullptr && parts.uv_per_texture ? b.count_ : 1;
    std::string defines = "#define UVS " + std::to_string(uvs) + "\n";
    if (b.count_ == 4) defines += "#define FOUR\n";
    auto program =
        platform::gl::link_program("BareBlend", defines + kVertexShader, defines + kFragmentShader,
                                   {"a_pos", "a_uv0", "a_uv1", "a_uv2", "a_uv3"});
    if (!program) return program.error();
    b.program_ = std::move(program.value());
    // Textures with content (gradients and rings), so that sampling is not of a constant.
    std::vector<std::uint8_t> pixels(std::size_t(width) * std::size_t(height) * 4);
    for (int t = 0; t < b.count_; ++t) {
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          std::uint8_t* p = &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
          const double r = std::hypot(x - width / 2, y - height / 2);
          p[0] = std::uint8_t(x * 255 / width);
          p[1] = std::uint8_t(y * 255 / height);
          p[2] = std::uint8_t(127.5 + 127.5 * std::sin(r * (0.07 + 0.04 * t)));
          p[3] = 255;
        }
      b.textures_[t] = platform::gl::make_texture();
      glBindTexture(GL_TEXTURE_2D, b.textures_[t].get());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   pixels.data());
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    // Vertices: position (image pixels for the mesh, NDC for the quad), then `uvs` texture
    // coordinates, interleaved; the quad's are the image's corners.
    std::vector<float> vertices;
    std::vector<std::uint16_t> indices;
    if (parts.mesh != nullptr) {
      const core::FaceMesh& m = *parts.mesh;
      for (std::size_t n = 0; n < m.nodes.size(); ++n) {
        vertices.insert(vertices.end(), {m.nodes[n].x, m.nodes[n].y});
        for (int t = 0; t < uvs; ++t) {
          const core::Vec2 r = m.rest(t % int(std::max<std::size_t>(1, m.key_nodes.size())))[n];
          vertices.insert(vertices.end(), {r.x / float(width), r.y / float(height)});
        }
      }
      for (const auto& tri : m.triangles) indices.insert(indices.end(), tri.begin(), tri.end());
    } else {
      vertices = {-1, -1, 0, 1, 1, -1, 1, 1, -1, 1, 0, 0, 1, 1, 1, 0};
      indices = {0, 1, 2, 2, 1, 3};
    }
    b.uvs_ = uvs;
    b.index_count_ = int(indices.size());
    b.vertices_ = platform::gl::make_buffer();
    glBindBuffer(GL_ARRAY_BUFFER, b.vertices_.get());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(),
                 GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    b.indices_ = platform::gl::make_buffer();
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.indices_.get());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * 2), indices.data(),
                 GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    b.u_c_ = glGetUniformLocation(b.program_.get(), "u_c");
    b.u_xform_ = glGetUniformLocation(b.program_.get(), "u_xform");
    glUseProgram(b.program_.get());
    for (int t = 0; t < b.count_; ++t)
      glUniform1i(glGetUniformLocation(b.program_.get(), ("u_tex" + std::to_string(t)).c_str()), t);
    glUseProgram(0);
    return b;
  }

  void draw(int width, int height, float c) {
    glViewport(0, 0, width, height);
    if (parts_.clear) {
      glClearColor(0, 0, 0, 1);
      glClear(GL_COLOR_BUFFER_BIT);
    }
    glUseProgram(program_.get());
    glUniform1f(u_c_, c);
    if (parts_.mesh != nullptr) {
      // Fill, as the renderer places the face: image pixels (y down) -> NDC (y up).
      const float s = std::max(float(width) / float(width_), float(height) / float(height_));
      const float ox = 0.5f * (float(width) - s * float(width_));
      const float oy = 0.5f * (float(height) - s * float(height_));
      glUniform4f(u_xform_, 2.0f * s / float(width), -2.0f * s / float(height),
                  2.0f * ox / float(width) - 1.0f, 1.0f - 2.0f * oy / float(height));
    } else {
      glUniform4f(u_xform_, 1, 1, 0, 0);
    }
    for (int t = count_ - 1; t >= 0; --t) {
      glActiveTexture(GL_TEXTURE0 + GLenum(t));
      glBindTexture(GL_TEXTURE_2D, textures_[t].get());
    }
    const GLsizei stride = GLsizei((2 + 2 * uvs_) * sizeof(float));
    glBindBuffer(GL_ARRAY_BUFFER, vertices_.get());
    for (int a = 0; a <= uvs_; ++a) {
      glVertexAttribPointer(GLuint(a), 2, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<const void*>(std::size_t(a) * 2 * sizeof(float)));
      glEnableVertexAttribArray(GLuint(a));
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.get());
    glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_SHORT, nullptr);
    for (int a = 0; a <= uvs_; ++a) glDisableVertexAttribArray(GLuint(a));
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  }

 private:
  // UVS (1, or one per texture) and FOUR are defined in front.
  static constexpr const char* kVertexShader = R"(
attribute vec2 a_pos;
attribute vec2 a_uv0;
varying vec2 v_uv0;
#if UVS > 1
attribute vec2 a_uv1;
varying vec2 v_uv1;
#endif
#if UVS > 2
attribute vec2 a_uv2;
attribute vec2 a_uv3;
varying vec2 v_uv2;
varying vec2 v_uv3;
#endif
uniform vec4 u_xform;
void main() {
  v_uv0 = a_uv0;
#if UVS > 1
  v_uv1 = a_uv1;
#endif
#if UVS > 2
  v_uv2 = a_uv2;
  v_uv3 = a_uv3;
#endif
  gl_Position = vec4(a_pos * u_xform.xy + u_xform.zw, 0.0, 1.0);
}
)";
  static constexpr const char* kFragmentShader = R"(
precision mediump float;
uniform sampler2D u_tex0;
uniform sampler2D u_tex1;
uniform sampler2D u_tex2;
uniform sampler2D u_tex3;
uniform float u_c;
varying vec2 v_uv0;
#if UVS > 1
varying vec2 v_uv1;
#else
#define v_uv1 v_uv0
#endif
#if UVS > 2
varying vec2 v_uv2;
varying vec2 v_uv3;
#else
#define v_uv2 v_uv0
#define v_uv3 v_uv0
#endif
void main() {
#ifdef FOUR
  vec4 w = vec4(0.4 - 0.2 * u_c, 0.3, 0.2, 0.1 + 0.2 * u_c);
  gl_FragColor = texture2D(u_tex0, v_uv0) * w.x + texture2D(u_tex1, v_uv1) * w.y +
                 texture2D(u_tex2, v_uv2) * w.z + texture2D(u_tex3, v_uv3) * w.w;
#else
  gl_FragColor = mix(texture2D(u_tex0, v_uv0), texture2D(u_tex1, v_uv1), u_c);
#endif
}
)";

  BareBlend() = default;
  platform::gl::Program program_;
  int count_ = 2;
  int uvs_ = 1;
  int width_ = 0, height_ = 0;
  Parts parts_;
  platform::gl::Texture textures_[4];
  platform::gl::Buffer vertices_, indices_;
  int index_count_ = 0;
  GLint u_c_ = -1, u_xform_ = -1;
};

}  // namespace talkface::bench
