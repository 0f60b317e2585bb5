#pragma once
/// \file head_rig.hpp
/// The head rig: which part of the face image moves with the head, and by how much.
///
/// The head is the region the face's outline points bound (forehead, temples, cheeks, jaw,
/// chin: their mean over the keys), grown by `margin` (hair and ears lie outside the points),
/// and the neck below the chin. Each node of the mesh gets a head weight
///   w = S(distance outside the head) * B(distance to the image border),
/// S falling from 1 at `margin` to 0 at `margin + band`, B rising from 0 on the border to 1 at
/// `border_band`, both smoothsteps; nodes on the border get 0. A frame's head transform T
/// (head_transform.hpp) moves node p to p + w (T(p) - p): the head moves as one piece, the band
/// around it stretches, the image edge never moves.
///
/// The coarse face grid's cells (~180 x 128 px) cannot carry that fall: a triangle from a
/// temple node to a grid node far out would bend the head itself. So build_face_mesh inserts
/// rings of nodes around the outline (GridSettings::head_ring_nodes), at margin, margin +
/// band / 2 and margin + band, the same in every key's layout, as the face-point nodes are
/// inserted (core/warp/src/face_point_nodes.hpp).

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace talkface::core {

struct HeadRegion {
  std::array<Vec2, 8> outline{};  ///< mean outline points, clockwise from the forehead
  RectF neck;                     ///< below the chin, down past the image's bottom
  Vec2 pivot;                     ///< the neck pivot of the rotation and the scale
  float height = 0;               ///< forehead to chin (pixels)
  float margin = 0;               ///< weight 1 this far outside the outline
  float band = 0;                 ///< ... falling to 0 over this much further
  float border_band = 0;          ///< weight 0 on the image border, rising to 1 over this
  int width = 0, image_height = 0;
};

/// The head region of a face (fractions of the face height: margin 0.15, band 0.35, the pivot
/// 0.2 below the chin, border_band at most 0.2 and within every outline point's distance to the
/// border, so the outline's weight is 1). Empty when the face's outline is degenerate (chin not
/// below the forehead).
std::optional<HeadRegion> head_region(const FaceModel& face);

/// The head weight at image point p (see above), in [0, 1].
float head_weight(const HeadRegion& head, Vec2 p);

/// Sets mesh.head_weights (from the reference layout mesh.nodes), head_pivot, head_height.
void set_head_weights(const HeadRegion& head, FaceMesh& mesh);

/// Applies T to Q12.4 node positions `in` (x at [2n], y at [2n + 1]) with per-node weights,
/// rounding to the nearest 1/16 px, into `out` (same size; may be `in`). The CPU reference's
/// half of what the vertex shader does.
void apply_head(const HeadTransform& t, std::span<const float> weights,
                std::span<const std::int16_t> in, std::span<std::int16_t> out);

}  // namespace talkface::core
