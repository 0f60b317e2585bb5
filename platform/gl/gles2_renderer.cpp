/// \file gles2_renderer.cpp
/// The GLES2 passes of the paper's equation: one program, one draw call per key of the frame,
/// additive blending between passes.

#include "gl/gles2_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace talkface::platform::gl {

namespace {

// Positions and displacements arrive as Q12.4 integers (GL_SHORT, not normalised) and are
// scaled in the vertex shader, so the maps are uploaded exactly as the core stores them.
// a_d0..a_d2 are the maps from this pass's key towards the other keys of the frame; u_move
// holds their weights. The vertex stage uses highp (the GLES2 default there).
constexpr const char* kVertexShader = R"(
attribute vec2 a_rest;
attribute vec2 a_d0;
attribute vec2 a_d1;
attribute vec2 a_d2;
attribute float a_head;
uniform vec4 u_xform;
uniform vec4 u_head_m;
uniform vec2 u_head_b;
uniform vec2 u_uv_scale;
uniform vec3 u_move;
varying vec2 v_uv;
void main() {
#ifdef STREAMED
  vec2 p = a_d0;  // the CPU's positions of this pass
#else
  vec2 p = a_rest + u_move.x * a_d0 + u_move.y * a_d1 + u_move.z * a_d2;
#endif
  // The head transform T(p) = M p + b (b in Q12.4), by the node's head weight (head_rig.hpp);
  // the identity leaves p exactly as it is.
  p += a_head * (vec2(dot(u_head_m.xy, p), dot(u_head_m.zw, p)) + u_head_b - p);
  v_uv = a_rest * u_uv_scale;
  gl_Position = vec4(p * u_xform.xy + u_xform.zw, 0.0, 1.0);
}
)";

// mediump only, as GLES2 boards without highp fragment support need.
constexpr const char* kFragmentShader = R"(
precision mediump float;
uniform sampler2D u_texture;
uniform float u_weight;
varying vec2 v_uv;
void main() {
  gl_FragColor = texture2D(u_texture, v_uv) * u_weight;
}
)";

enum Attribute : GLuint { kRest = 0, kD0 = 1, kD1 = 2, kD2 = 3, kHead = 4 };

core::Error gl_failure(const std::string& step, const std::string& errors) {
  return core::Error{"talkface::platform::gl::Gles2Renderer::create: " + step + ": " + errors};
}

}  // namespace

Placement place(FitMode fit, int iw, int ih, int tw, int th) {
  const float sx = float(tw) / float(iw), sy = float(th) / float(ih);
  Placement p;
  p.scale = fit == FitMode::Fit ? std::min(sx, sy) : std::max(sx, sy);
  p.offset_x = 0.5f * (float(tw) - p.scale * float(iw));
  p.offset_y = 0.5f * (float(th) - p.scale * float(ih));
  return p;
}

core::Result<Gles2Renderer> Gles2Renderer::create(const core::FaceModel& face,
                                                  const core::FaceMesh& mesh,
                                                  const core::DisplacementBank& bank,
                                                  const RendererOptions& options) {
  if (face.keys.empty()) return gl_failure("face", "no keys");
  if (bank.key_count() != int(face.keys.size()) || bank.node_count() != mesh.node_count())
    return gl_failure("displacement bank", "made for " + std::to_string(bank.key_count()) +
                                               " keys and " + std::to_string(bank.node_count()) +
                                               " nodes, the face has " +
                                               std::to_string(face.keys.size()) + " and the mesh " +
                                               std::to_string(mesh.node_count()));
  if (mesh.width != face.width() || mesh.height != face.height())
    return gl_failure("mesh", "built for " + std::to_string(mesh.width) + "x" +
                                  std::to_string(mesh.height) + ", face is " +
                                  std::to_string(face.width()) + "x" +
                                  std::to_string(face.height()));
  if (!(options.one_pass_bound_px >= 0.0f && std::isfinite(options.one_pass_bound_px)))
    return gl_failure("options", "the one-pass bound must be a finite number of pixels >= 0");
  take_gl_errors();  // errors of earlier callers are not ours
  Gles2Renderer r;
  r.options_ = options;
  r.key_count_ = static_cast<int>(face.keys.size());
  r.node_count_ = mesh.node_count();
  r.pair_count_ = bank.pair_count();
  r.index_count_ = 3 * mesh.triangle_count();
  r.image_width_ = face.width();
  r.image_height_ = face.height();

  GLint max_texture = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
  if (r.image_width_ > max_texture || r.image_height_ > max_texture)
    return gl_failure("textures", "key images of " + std::to_string(r.image_width_) + "x" +
                                      std::to_string(r.image_height_) +
                                      " exceed GL_MAX_TEXTURE_SIZE " + std::to_string(max_texture));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (const core::FaceKey& key : face.keys) {
    if (key.image.width != r.image_width_ || key.image.height != r.image_height_)
      return gl_failure("textures", "key " + key.name + " differs in size");
    Texture t = make_texture();
    glBindTexture(GL_TEXTURE_2D, t.get());
    // Bilinear, no mipmaps: the CPU reference samples the same way, and non-power-of-two
    // textures in GLES2 allow only CLAMP_TO_EDGE without mipmaps.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, r.image_width_, r.image_height_, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, key.image.pixels.data());
    r.textures_.push_back(std::move(t));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  if (auto e = take_gl_errors(); !e.empty()) return gl_failure("texture upload", e);

  // Rest positions (Q12.4) and triangles, shared by every key and pass.
  const auto upload = [&](GLenum target, const void* data, std::size_t bytes, GLenum usage) {
    Buffer b = make_buffer();
    glBindBuffer(target, b.get());
    glBufferData(target, static_cast<GLsizeiptr>(bytes), data, usage);
    r.vertex_bytes_ += usage == GL_STATIC_DRAW ? bytes : 0;
    return b;
  };
  r.rest_ = upload(GL_ARRAY_BUFFER, bank.rest().data(), bank.rest().size_bytes(), GL_STATIC_DRAW);
  // Each node's head weight (0 for every node when the mesh has no head rig).
  std::vector<float> head(std::size_t(r.node_count_), 0.0f);
  if (mesh.has_head_rig()) head = mesh.head_weights;
  r.head_ = upload(GL_ARRAY_BUFFER, head.data(), head.size() * sizeof(float), GL_STATIC_DRAW);
  r.indices_ = upload(GL_ELEMENT_ARRAY_BUFFER, mesh.triangles.data(), mesh.triangles.size() * 6,
                      GL_STATIC_DRAW);
  if (options.path == VertexPath::Static) {
    // The bank's blocks as they are: each is a GL_SHORT vec2 array over the nodes, so a pass
    // points an attribute at block `pair` by offset. About 0.66 MB for 27 keys.
    r.maps_ = upload(GL_ARRAY_BUFFER, bank.all().data(), bank.all().size_bytes(), GL_STATIC_DRAW);
  } else {
    r.sampler_.emplace(bank);
    r.geometry_ = core::FrameGeometry(r.node_count_);
    for (Buffer& b : r.streamed_)
      b = upload(GL_ARRAY_BUFFER, nullptr, std::size_t(r.node_count_) * 4, GL_STREAM_DRAW);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (auto e = take_gl_errors(); !e.empty()) return gl_failure("vertex upload", e);

  const std::string vs =
      std::string(options.path == VertexPath::Streamed ? "#define STREAMED\n" : "") + kVertexShader;
  auto program = link_program("Gles2Renderer", vs, kFragmentShader,
                              {"a_rest", "a_d0", "a_d1", "a_d2", "a_head"});
  if (!program)
    return core::Error{"talkface::platform::gl::Gles2Renderer::create: " + program.error().message};
  r.program_ = std::move(program.value());
  r.u_xform_ = glGetUniformLocation(r.program_.get(), "u_xform");
  r.u_uv_scale_ = glGetUniformLocation(r.program_.get(), "u_uv_scale");
  r.u_move_ = glGetUniformLocation(r.program_.get(), "u_move");
  r.u_weight_ = glGetUniformLocation(r.program_.get(), "u_weight");
  r.u_texture_ = glGetUniformLocation(r.program_.get(), "u_texture");
  r.u_head_m_ = glGetUniformLocation(r.program_.get(), "u_head_m");
  r.u_head_b_ = glGetUniformLocation(r.program_.get(), "u_head_b");
  if (auto e = take_gl_errors(); !e.empty()) return gl_failure("program", e);

  // One pass per frame: measured per pair now, chosen per frame in draw().
  r.spread_ = core::PassSpread::measure(bank);
  r.bank_ = &bank;
  if (options.passes == PassMode::Auto) {
    OnePassPainter::Borrowed names;
    for (const Texture& t : r.textures_) names.textures.push_back(t.get());
    names.rest = r.rest_.get();
    names.maps = r.maps_.get();
    names.head = r.head_.get();
    names.indices = r.indices_.get();
    names.index_count = r.index_count_;
    names.image_width = r.image_width_;
    names.image_height = r.image_height_;
    auto painter = OnePassPainter::create(bank, options.path, std::move(names));
    if (!painter)
      return core::Error{"talkface::platform::gl::Gles2Renderer::create: " +
                         painter.error().message};
    r.one_pass_.emplace(std::move(painter.value()));
    if (auto e = take_gl_errors(); !e.empty()) return gl_failure("one-pass programs", e);
  }
  return r;
}

bool Gles2Renderer::draws_in_one_pass(const core::FrameDescription& d) const {
  if (!one_pass_ || d.pass_count < 2 || d.pass_count > core::kMaxBlendKeys) return false;
  for (int k = 0; k < d.pass_count; ++k) {
    const core::PassDescription& pass = d.passes[std::size_t(k)];
    // Every pass moves towards every other key of the frame, as FrameSampler::describe gives.
    if (pass.key >= key_count_ || pass.term_count != d.pass_count - 1) return false;
    for (int t = 0; t < pass.term_count; ++t)
      if (pass.terms[std::size_t(t)].pair >= pair_count_) return false;
  }
  // Two keys by the pairs' spread measured at load, which costs the frame nothing (the static
  // path computes no positions on the CPU); three or four by their passes' own positions, which
  // their one pass computes on the CPU anyway: each of their passes moves towards several keys
  // at once, and the pairs' bound on them is loose (docs/rendering.md, One pass per frame).
  if (d.pass_count == 2) return spread_.within(d, options_.one_pass_bound_px);
  return core::pass_deviation_px(*bank_, d) <= options_.one_pass_bound_px;
}

void Gles2Renderer::set_transform(int width, int height) {
  const Placement pl = place(options_.fit, image_width_, image_height_, width, height);
  const float s = pl.scale, ox = pl.offset_x, oy = pl.offset_y;
  // Q12.4 image pixels (y down) -> normalised device coordinates (y up).
  glUniform4f(u_xform_, 2.0f * s / (16.0f * float(width)), -2.0f * s / (16.0f * float(height)),
              2.0f * ox / float(width) - 1.0f, 1.0f - 2.0f * oy / float(height));
  glUniform2f(u_uv_scale_, 1.0f / (16.0f * float(image_width_)),
              1.0f / (16.0f * float(image_height_)));
}

void Gles2Renderer::draw(const core::FrameDescription& d, int x, int y, int width, int height) {
  glViewport(x, y, width, height);
  glScissor(x, y, width, height);
  glEnable(GL_SCISSOR_TEST);
  glClearColor(options_.background[0], options_.background[1], options_.background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  if (draws_in_one_pass(d)) {
    one_pass_->draw(d, place(options_.fit, image_width_, image_height_, width, height), width,
                    height);
    ++one_pass_frames_;
    glDisable(GL_SCISSOR_TEST);
    return;
  }
  ++per_key_frames_;

  glUseProgram(program_.get());
  set_transform(width, height);
  glUniform1i(u_texture_, 0);
  glUniform4f(u_head_m_, d.head.m00, d.head.m01, d.head.m10, d.head.m11);
  glUniform2f(u_head_b_, d.head.bx * float(core::kQ4One), d.head.by * float(core::kQ4One));
  glBindBuffer(GL_ARRAY_BUFFER, head_.get());
  glVertexAttribPointer(kHead, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(kHead);
  glActiveTexture(GL_TEXTURE0);
  glBindBuffer(GL_ARRAY_BUFFER, rest_.get());
  glVertexAttribPointer(kRest, 2, GL_SHORT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(kRest);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.get());
  if (sampler_) sampler_->positions(d, geometry_);

  const std::size_t block_bytes = std::size_t(node_count_) * 4;
  const int passes = std::min<int>(d.pass_count, core::kMaxBlendKeys);
  // Pass 1 writes, the others add: (GL_ONE, GL_ONE) sums the weighted passes. With no folds
  // every pixel of the face is covered exactly once per pass, so the sum is the equation.
  bool first = true;
  for (int k = 0; k < passes; ++k) {
    const core::PassDescription& pass = d.passes[std::size_t(k)];
    bool ok = pass.key < key_count_ && pass.term_count < core::kMaxBlendKeys;
    for (int t = 0; ok && t < pass.term_count; ++t)
      ok = pass.terms[std::size_t(t)].pair < pair_count_;
    if (!ok) {
      ++skipped_;
      continue;
    }
    // Each key has its own rest layout (its texture coordinates, core::FaceMesh): block
    // pass.key of the rest buffer.
    glBindBuffer(GL_ARRAY_BUFFER, rest_.get());
    glVertexAttribPointer(kRest, 2, GL_SHORT, GL_FALSE, 0,
                          reinterpret_cast<const void*>(std::size_t(pass.key) * block_bytes));
    if (options_.path == VertexPath::Static) {
      float move[3] = {0, 0, 0};
      glBindBuffer(GL_ARRAY_BUFFER, maps_.get());
      for (int t = 0; t < 3; ++t) {
        const GLuint attr = kD0 + GLuint(t);
        if (t < pass.term_count) {
          const core::PassTerm& term = pass.terms[std::size_t(t)];
          glVertexAttribPointer(
              attr, 2, GL_SHORT, GL_FALSE, 0,
              reinterpret_cast<const void*>(std::size_t(term.pair) * block_bytes));
          glEnableVertexAttribArray(attr);
          move[t] = float(term.weight_q15) / 32768.0f;
        } else {
          glDisableVertexAttribArray(attr);
          glVertexAttrib2f(attr, 0.0f, 0.0f);
        }
      }
      glUniform3f(u_move_, move[0], move[1], move[2]);
    } else {
      glBindBuffer(GL_ARRAY_BUFFER, streamed_[std::size_t(k)].get());
      glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(block_bytes),
                      geometry_.positions[std::size_t(k)].data());
      glVertexAttribPointer(kD0, 2, GL_SHORT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(kD0);
    }
    glUniform1f(u_weight_, float(pass.blend_q15) / 32768.0f);
    glBindTexture(GL_TEXTURE_2D, textures_[pass.key].get());
    if (first) {
      glDisable(GL_BLEND);
    } else {
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE);
    }
    glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_SHORT, nullptr);
    first = false;
  }
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  for (GLuint a = kRest; a <= kHead; ++a) glDisableVertexAttribArray(a);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  // Unbound, so that deleting the renderer really frees its program (GL defers deleting a
  // program in use) and whatever draws next (captions on KMS) starts from plain state.
  glUseProgram(0);
}

}  // namespace talkface::platform::gl
