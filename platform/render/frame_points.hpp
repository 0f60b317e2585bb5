#pragma once
/// \file frame_points.hpp
/// FramePoints: where the face's 17 labelled feature points are in a rendered frame, in the
/// output image's pixels, computed the way the frame's pixels move (`render --points`,
/// docs/cli.md). It is the ground truth that make-face's tracker is measured against, so it
/// must not be a second model of the face: it reads the same FrameDescription the renderer
/// draws, the same node positions (FrameSampler::positions), the same head weights and the
/// same placement into the output (gl::place), and nothing else.
///
/// The true place of a point in a blended frame I = sum_k w_k I_k (the paper's in-between and
/// its co-articulated form): pass k draws key k's labelled point, a texture point of key k's
/// rest layout, where the warped triangle holding it puts it (its barycentric weights in the
/// rest triangle applied to the moved nodes, after the node's head move). The regularised RBF
/// only nearly meets its targets, so the passes put one point a little apart; the point's place
/// is their blend-weighted mean sum_k w_k p_k, the centre of the blended feature. That is where
/// the one-pass painter draws it (every node at the weighted mean of its passes), and within the
/// passes' spread of where the per-key passes draw its copies.
///
/// Setup (create) allocates and may fail; compute() allocates nothing. One object per thread.

#include <array>
#include <string>
#include <vector>

#include "render/frame_source.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/face_model.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::platform::render {

class FramePoints {
 public:
  /// Locates every key's labelled points in that key's rest layout (the bank's Q12.4 texture
  /// coordinates), for frames placed into the output as a FrameSource made with `output` places
  /// them (its size, 0 = the face's, and fit). `face` must outlive the object. Fails, naming
  /// the key and the point, when a point lies outside the mesh.
  static core::Result<FramePoints> create(const RenderFace& face, const SourceOptions& output);

  /// The 17 points of frame `d` (FrameSampler::describe on the face's bank, `d.head` the
  /// frame's head transform) in output pixels: x right, y down, 0 at the top-left corner of
  /// the top-left pixel (so a pixel's centre is at +0.5), as face.json's points are. False
  /// (`out` untouched) for a pass whose key is not the face's.
  bool compute(const core::FrameDescription& d, core::FeaturePoints& out);

 private:
  FramePoints(const RenderFace& face, gl::Placement placement);

  const RenderFace* face_;
  gl::Placement placement_;
  core::FrameSampler sampler_;
  core::FrameGeometry geometry_;
  /// Per key, where each of its labelled points lies in its own rest layout.
  std::vector<std::array<core::MeshLocation, core::kFeaturePointCount>> located_;
};

/// The header line of `render --points`: "frame", "time_s", then "LABEL_x", "LABEL_y" for the
/// 17 labels in FeaturePoint order, tab-separated, ending in a newline.
std::string points_tsv_header();

/// Appends one line: the frame index, its time in seconds (6 decimals), then x and y of each
/// point (output pixels, 3 decimals), tab-separated.
void append_points_tsv_row(std::string& tsv, int frame, double time_s,
                           const core::FeaturePoints& points);

}  // namespace talkface::platform::render
