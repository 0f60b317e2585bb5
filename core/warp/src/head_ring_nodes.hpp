#pragma once
/// \file head_ring_nodes.hpp
/// detail: the rings of nodes around the head outline that carry the head weight's fall
/// (head_rig.hpp; face_mesh.cpp calls it). Private to the core.
///
/// Three rings, at the head region's margin (weight 1), margin + band / 2 (0.5) and margin +
/// band (0): on each, kRingPoints points on rays from the outline's centre, each the ray's
/// crossing of the outline pushed out by the ring's offset. A point is left out when it lies
/// within kBorderClear px of the image border (the border fall is the border nodes' job),
/// inside the mouth region grown by one mouth cell (the mouth grid is fine enough there), or
/// nearer than a third of the ring spacing to a node there is already (no slivers); each
/// other point is inserted like a face-point node (face_point_nodes.hpp: split, flips, kept
/// only if no key's layout inverts), at the same place in every key's layout.

#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/head_rig.hpp"

namespace talkface::core::detail {

/// Inserts the rings into a feature-aware mesh (nothing otherwise); sets
/// mesh.head_node_begin. Returns the number of nodes inserted.
int insert_head_ring_nodes(const HeadRegion& head, const GridSettings& grid, FaceMesh& mesh);

}  // namespace talkface::core::detail
