#pragma once
/// \file gles2_renderer.hpp
/// Gles2Renderer: draws one frame of a face into the current framebuffer with GLES2, by the
/// paper's equation I = (1-c) I_A(c) + c I_B(1-c) and its general form for up to four keys
/// (co-articulation), as core::FrameDescription spells it: for every pass, key k's texture on
/// the shared face mesh with the nodes moved by the weighted sum of its displacement blocks,
/// scaled by the pass's blend weight, the passes added by blending.
///
/// Uploaded once at creation: the key textures, the mesh (rest positions = texture coordinates,
/// triangles) and, on the static path, every pairwise int16 displacement map as GL_SHORT vertex
/// data, so that a frame costs a few uniforms and one draw call per key. The streamed path
/// instead computes node positions on the CPU each frame and uploads them (kept for
/// measurement, docs/rendering.md).
///
/// Knows nothing of displays or files: it draws into whatever framebuffer is bound, filling a
/// viewport the caller gives. Needs the creating GL context current for every call and for its
/// destruction. draw() allocates nothing.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "gl/fit_mode.hpp"
#include "gl/gl_handles.hpp"
#include "gl/one_pass_painter.hpp"
#include "gl/pass_mode.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/face_model.hpp"
#include "talkface/core/warp/frame_sampler.hpp"
#include "talkface/core/warp/pass_spread.hpp"

namespace talkface::platform::gl {

/// Where node positions come from each frame.
enum class VertexPath : std::uint8_t {
  Static,    ///< displacement maps are static GL_SHORT attributes; the shader mixes them
  Streamed,  ///< FrameSampler::positions on the CPU, uploaded (glBufferSubData) every pass
};

struct RendererOptions {
  FitMode fit = FitMode::Fit;
  VertexPath path = VertexPath::Static;
  PassMode passes = PassMode::Auto;
  float one_pass_bound_px = kOnePassBoundPx;
  std::array<float, 3> background{0.0f, 0.0f, 0.0f};  ///< RGB in [0, 1], for Fit's bars
};

/// The scale and offset that place an image of iw x ih into a target of tw x th (pixels, y
/// down): target = image * scale + offset.
struct Placement {
  float scale = 1, offset_x = 0, offset_y = 0;
};
Placement place(FitMode fit, int iw, int ih, int tw, int th);

class Gles2Renderer {
 public:
  /// Uploads the keys of `face` (all of one size), `mesh` and `bank` (rest positions and every
  /// pairwise map). Unless options.passes is Exact on the static path, the renderer keeps a
  /// pointer to `bank` (streamed positions, one-pass frames of 3-4 keys), which must then
  /// outlive it. Measures the bank's core::PassSpread. The error names the step (texture upload,
  /// shader compile, ...) and the GL error.
  static core::Result<Gles2Renderer> create(const core::FaceModel& face, const core::FaceMesh& mesh,
                                            const core::DisplacementBank& bank,
                                            const RendererOptions& options = {});

  /// Draws frame `d` (from core::FrameSampler::describe) into the currently bound
  /// framebuffer's region (x, y, width, height) in GL window coordinates (y up), clearing it to
  /// the background first. Passes with a key or pair out of range are skipped and counted.
  /// Leaves blending off and no program bound.
  void draw(const core::FrameDescription& d, int x, int y, int width, int height);
  void draw(const core::FrameDescription& d, int width, int height) {
    draw(d, 0, 0, width, height);
  }

  int key_count() const { return key_count_; }
  const RendererOptions& options() const { return options_; }
  /// Bytes of static vertex data uploaded (rest positions, triangles, displacement maps).
  std::size_t vertex_bytes() const { return vertex_bytes_; }
  /// Passes refused so far (bad key or pair index).
  std::uint32_t skipped_passes() const { return skipped_; }
  /// Whether draw() would draw `d` in one pass: passes Auto, 2-4 passes, keys and pairs in
  /// range, and within the bound: 2 keys by their weighted spread (core::PassSpread::weighted_px),
  /// 3-4 keys by their passes' deviation from their mean (core::pass_deviation_px).
  bool draws_in_one_pass(const core::FrameDescription& d) const;
  /// Frames drawn in one pass so far, and frames drawn with one pass per key.
  std::uint32_t one_pass_frames() const { return one_pass_frames_; }
  std::uint32_t per_key_frames() const { return per_key_frames_; }
  /// How far apart the per-key passes put the nodes, per ordered pair of keys (measured at
  /// creation).
  const core::PassSpread& pass_spread() const { return spread_; }

 private:
  Gles2Renderer() = default;
  void set_transform(int width, int height);

  RendererOptions options_;
  int key_count_ = 0;
  int node_count_ = 0;
  int pair_count_ = 0;
  int index_count_ = 0;
  int image_width_ = 0;
  int image_height_ = 0;
  std::size_t vertex_bytes_ = 0;
  std::uint32_t skipped_ = 0;
  std::uint32_t one_pass_frames_ = 0;
  std::uint32_t per_key_frames_ = 0;

  std::vector<Texture> textures_;
  Buffer rest_;     ///< node rest positions, GL_SHORT Q12.4
  Buffer indices_;  ///< triangles, GL_UNSIGNED_SHORT
  Buffer maps_;     ///< static path: the bank's blocks, in pair_index order
  Buffer head_;     ///< each node's head weight, GL_FLOAT (core::FaceMesh::head_weights)
  /// Streamed path: positions of pass k in buffer k, so that writing pass 2 never waits for
  /// the GPU to finish reading pass 1's buffer.
  std::array<Buffer, core::kMaxBlendKeys> streamed_;
  Program program_;

  GLint u_xform_ = -1;
  GLint u_uv_scale_ = -1;
  GLint u_move_ = -1;
  GLint u_weight_ = -1;
  GLint u_texture_ = -1;
  GLint u_head_m_ = -1;  ///< the head transform's M (row-major)
  GLint u_head_b_ = -1;  ///< ... and b, Q12.4

  // Streamed path: positions computed by the core's sampler into a geometry sized once.
  std::optional<core::FrameSampler> sampler_;
  core::FrameGeometry geometry_;

  // One pass per frame (PassMode::Auto): the frames within the bound.
  const core::DisplacementBank* bank_ = nullptr;  ///< outlives the renderer, as create() says
  core::PassSpread spread_;
  std::optional<OnePassPainter> one_pass_;
};

}  // namespace talkface::platform::gl
