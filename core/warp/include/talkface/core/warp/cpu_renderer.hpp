#pragma once
/// \file cpu_renderer.hpp
/// CpuRenderer: the reference renderer. Rasterises the warped, textured mesh of every pass of a
/// frame with bilinear sampling and blends the passes by their Q15 weights into an RGBA8 buffer:
/// the paper's I = (1 - c) I_A(c) + c I_B(1 - c). Ground truth for the GL tests, software
/// fallback for offline rendering.
///
/// Rasterisation is exact integer arithmetic on the Q12.4 node positions, sampled at pixel
/// centres with a top-left fill rule, so neighbouring triangles cover every pixel exactly once
/// (no cracks, no double blending). Texture coordinates are the nodes' rest positions; a pass
/// at rest therefore copies its key image exactly (c = 0 gives key A bit for bit).
/// Inverted triangles (fold-overs) are skipped. A frame whose head transform is not the
/// identity has its pass positions moved by the mesh's head weights first (apply_head,
/// head_rig.hpp: rounded to 1/16 px), into a buffer of the renderer's; an identity leaves them
/// untouched, so such frames are exactly those drawn without the head. Owns its accumulation
/// buffer (allocated at construction) and the moved positions (allocated by the first moved
/// frame); render() allocates nothing after that. One renderer per thread.

#include <cstdint>
#include <span>
#include <vector>

#include "talkface/core/image.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::core {

class CpuRenderer {
 public:
  CpuRenderer(int width, int height)
      : width_(width), height_(height), acc_(std::size_t(width) * std::size_t(height) * 4) {}

  /// Draws frame `d` with pass positions `g` into `out`, which must be width x height.
  /// `rest` is the bank's Q12.4 rest positions of every key (DisplacementBank::rest(): texture
  /// coordinates, one block per key). False (nothing drawn) when sizes disagree.
  bool render(const FaceModel& face, const FaceMesh& mesh, std::span<const std::int16_t> rest,
              const FrameDescription& d, const FrameGeometry& g, ImageRgba8& out);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_;
  int height_;
  std::vector<std::uint32_t> acc_;   ///< per pixel and channel: sum of weight_q15 * value
  std::vector<std::int16_t> moved_;  ///< a pass's positions with the head transform applied
};

/// Adds 1 to counts[y * width + x] for every pixel centre covered by each (non-inverted)
/// triangle of the mesh at Q12.4 positions `positions`: a coverage test of the rasteriser
/// rules and of the mesh (1 everywhere = no cracks, no double coverage).
void rasterize_coverage(const FaceMesh& mesh, std::span<const std::int16_t> positions, int width,
                        int height, std::span<std::uint8_t> counts);

/// Peak signal-to-noise ratio of two images of one size over R, G, B (dB; 999 when equal).
double psnr(const ImageRgba8& a, const ImageRgba8& b);

}  // namespace talkface::core
