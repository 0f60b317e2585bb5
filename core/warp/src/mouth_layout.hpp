#pragma once
/// \file mouth_layout.hpp
/// detail: the feature-aware layout of the mouth grid (face_mesh.cpp). Private to the core.
///
/// The mouth grid keeps its (cols + 1) x (rows + 1) nodes and its topology for every key, but
/// each key places the interior nodes on its own feature points: nine "anchor" columns (ring,
/// jaw, mouth corner, lower-lip side, mid-line, ... ring) and nine anchor rows (ring, outer
/// upper lip, inner upper lip, lip seam, inner lower lip, outer lower lip, jaw, chin, ring) are
/// chosen once from the mean geometry of all keys; per key
///  - the lip block (corner columns x outer-lip rows) follows the lip contours: the rows pass
///    through the lip points, converge to the mouth corners (kept a hair apart there), and
///    rows between anchor rows are spread evenly;
///  - the chin and the jaw points sit on their slots;
///  - every other interior node is the discrete harmonic interpolant (mean of its four
///    neighbours) of the ring, the lip block and the slots: one sparse factorisation for all keys.
/// The ring of the grid is the same for every key, so the stitching to the face grid is too.

#include <array>
#include <optional>
#include <vector>

#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::core::detail {

/// Anchor line indices of the mouth grid (0 and cols/rows are the ring).
struct MouthLayoutPlan {
  int cols = 0;
  int rows = 0;
  /// ring, jaw_left, mouth_left, lower_lip_left, mid, lower_lip_right, mouth_right, jaw_right, ring
  std::array<int, 9> col{};
  /// ring, upper_lip_top, upper_lip_bottom, seam, lower_lip_top, lower_lip_bottom, jaw, chin, ring
  std::array<int, 9> row{};
  /// Position of every column line (x, cols + 1 values) and row line (y, rows + 1) on the ring:
  /// piecewise linear between the anchors' mean positions over the keys, so that the ring's
  /// nodes line up with the rows and columns inside. The ring is shared by every key.
  std::vector<float> line_x, line_y;
};

/// The grid lines every anchor needs; below this the mouth grid stays regular.
inline constexpr int kMinFeatureCells = 8;

/// Plans the anchors for this face and mouth region, or nullopt when the grid has fewer than
/// kMinFeatureCells cells either way.
std::optional<MouthLayoutPlan> plan_mouth_layout(const FaceModel& face, RectF region, int cols,
                                                 int rows);

/// The node (column, row) of the mouth grid that carries each feature point, or (-1, -1).
std::array<std::array<int, 2>, kFeaturePointCount> feature_slots(const MouthLayoutPlan& plan);

/// Node positions (row-major, (cols + 1) x (rows + 1)) of every key, ring nodes exactly on the
/// region's border, in pixels (not yet snapped). Fails (false) only on a degenerate system.
bool layout_mouth(const FaceModel& face, RectF region, const MouthLayoutPlan& plan,
                  std::vector<std::vector<Vec2>>& out);

}  // namespace talkface::core::detail
