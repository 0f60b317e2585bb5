#pragma once
/// \file one_pass_painter.hpp
/// OnePassPainter: draws a frame of 2-4 keys in ONE pass, for the frames whose per-key passes
/// put every node within a measured bound of each other (core::PassSpread; docs/rendering.md,
/// "One pass per frame"). Every node goes to the weighted mean of its pass positions, each key
/// keeps its own rest layout as its texture coordinates, and one fragment shader blends the
/// 2-4 textures with the frame's weights, as the bare blend does: each pixel is written once
/// instead of once per key.
///
/// Node positions: for two keys on the static path the vertex shader mixes them from the static
/// attributes, w_A rest_A + w_B rest_B + w_A w_B (D_AB + D_BA) (the mean of the two passes,
/// exactly); for three or four keys, or on the streamed path, core::mean_positions computes
/// them on the CPU and they are uploaded per frame into a ring of stream buffers.
///
/// A part of Gles2Renderer: it borrows the renderer's key textures, rest and map buffers, and
/// needs the renderer's GL context current for every call and for its destruction. draw()
/// allocates nothing.

#include <array>
#include <cstdint>
#include <vector>

#include "gl/gl_handles.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::platform::gl {

struct Placement;
enum class VertexPath : std::uint8_t;

class OnePassPainter {
 public:
  /// The renderer's GL names the painter draws with (it owns none of them): the key textures,
  /// the buffer of the bank's rest layouts, of its blocks (static path; 0 otherwise), of the
  /// nodes' head weights (GL_FLOAT) and the triangles, and the key images' size.
  struct Borrowed {
    std::vector<GLuint> textures;
    GLuint rest = 0, maps = 0, head = 0, indices = 0;
    int index_count = 0;
    int image_width = 0, image_height = 0;
  };

  /// Compiles the programs of 2, 3 and 4 keys and sizes the stream buffers for `bank`'s nodes.
  /// Keeps a pointer to `bank` (3-4 keys are always streamed), which must outlive it. The
  /// error names the program and carries the compiler's log.
  static core::Result<OnePassPainter> create(const core::DisplacementBank& bank, VertexPath path,
                                             Borrowed names);

  /// Draws `d` (2-4 passes, keys and pairs in range: the caller checks) into the current
  /// viewport of width x height as `placement` puts the face, blending off, over what is there.
  /// Leaves no program, buffer or texture bound and its attributes disabled.
  void draw(const core::FrameDescription& d, const Placement& placement, int width, int height);

 private:
  /// One program: the keys it blends and its uniforms.
  struct Keyed {
    Program program;
    GLint u_xform = -1, u_uv_scale = -1, u_blend = -1, u_geometry = -1, u_cross = -1;
    GLint u_head_m = -1, u_head_b = -1;
  };
  OnePassPainter() = default;

  const core::DisplacementBank* bank_ = nullptr;
  Borrowed names_;
  bool static_pairs_ = true;  ///< two keys mixed in the shader from the static attributes
  std::array<Keyed, core::kMaxBlendKeys - 1> programs_;  ///< [n - 2] blends n keys
  /// Mean positions of the frame, in the next of three buffers each frame so that writing one
  /// never waits for the GPU to finish reading the last frame's.
  std::array<Buffer, 3> stream_;
  int next_stream_ = 0;
  std::vector<std::int16_t> mean_;
};

}  // namespace talkface::platform::gl
