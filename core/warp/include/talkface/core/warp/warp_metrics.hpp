#pragma once
/// \file warp_metrics.hpp
/// WarpMetrics: how well a warp does on one transition of a face, the figures of the kernel
/// table in docs/warp.md. Precomputation-side (allocates, uses float).
///
/// Each figure is measured twice: on the continuous RBF, and through the mesh (the node
/// displacements interpolated linearly inside each triangle, border locks and fold repair
/// applied), which is what the renderer actually shows.

#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/warp_settings.hpp"

namespace talkface::core {

/// Figures of the transition A -> B (A's pass with map A->B, B's pass with map B->A).
struct WarpMetrics {
  int folds = 0;             ///< triangles inverting for some c, both passes together
  float min_area_ratio = 1;  ///< smallest area / rest area over both passes and c in [0, 1]
  /// Feature-point error at c = 1: |p_A + D_AB(p_A) - p_B|, the largest over the 17 points.
  float rbf_error = 0;
  float mesh_error_lips = 0;  ///< through the mesh, the 8 lip points
  float mesh_error_all = 0;   ///< through the mesh, all 17 points
  /// Misalignment at c = 0.5: |(p_A + D_AB(p_A)/2) - (p_B + D_BA(p_B)/2)|, where A's and B's
  /// passes put the same feature point (a double lip when large).
  float rbf_misalign = 0;
  float mesh_misalign_lips = 0;
  float mesh_misalign_jaw = 0;  ///< through the mesh, the chin and the two jaw points
  float mesh_misalign_all = 0;
  int worst_point = 0;  ///< FeaturePoint of mesh_misalign_all

  /// Keeps the worse of each figure.
  void merge(const WarpMetrics& o);
};

/// Measures the transition between keys a and b (a != b) on this mesh.
Result<WarpMetrics> measure_transition(const FaceModel& face, const FaceMesh& mesh, int key_a,
                                       int key_b, const WarpSettings& settings);

}  // namespace talkface::core
