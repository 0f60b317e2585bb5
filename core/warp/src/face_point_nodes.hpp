#pragma once
/// \file face_point_nodes.hpp
/// detail: nodes of their own for the feature points the mouth grid does not carry (face_mesh.cpp).
/// Private to the core.
///
/// The forehead, the temples, the cheeks and the nose tip lie in the coarse face grid (or its
/// frame), whose cells are ~170 x 128 px: a head shift of a few pixels between keys moves those
/// points, but the cell's nodes sit on the image border or far away and cannot follow, so
/// through the mesh the two passes of a transition put the point up to ~7 px apart (a double
/// forehead at c = 0.5). Here each such point becomes a node of the shared topology, placed in
/// every key's layout at that key's point:
///  - at the mean position over the keys, the triangle holding it is split in three; if the
///    point is close to an edge relative to the triangle (the points of the keys fall on both
///    sides of it, or a sliver would result), that edge is split instead, with the triangle on
///    its other side (possibly a mouth triangle, so the node may lie on the mouth grid's ring);
///  - then edges opposite the new node are flipped (face triangles only, never the mouth grid)
///    while that raises the worst shape quality over the reference and every key's layout;
///  - a point whose insertion would leave any triangle of any layout inverted is left out (its
///    feature_nodes entry stays -1) and the mesh is as before for it.
/// The topology stays one index buffer for every key; only the rest positions differ per key.

#include <span>

#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::core::detail {

/// Inserts a node for every feature point with mesh.feature_nodes[f] < 0, into mesh.nodes (the
/// mean position, snapped to 1/16 px), mesh.locks, mesh.key_nodes (each key's point, snapped),
/// mesh.triangles / regions, and sets feature_nodes. Needs a feature-aware mesh (key_nodes
/// for every key of `face`); does nothing otherwise. Adjacency is left to the caller.
/// Returns the number of points inserted.
int insert_feature_point_nodes(const FaceModel& face, FaceMesh& mesh);

/// Inserts one node at reference position `ref` with rest position per_key[k] in key k's
/// layout (snapped by the caller), as above: split, flips, kept only if no layout inverts.
/// Returns the new node's index, or -1 (mesh untouched). Adjacency is left to the caller.
int insert_node(FaceMesh& mesh, Vec2 ref, std::span<const Vec2> per_key);

}  // namespace talkface::core::detail
