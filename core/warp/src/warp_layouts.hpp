#pragma once
/// \file warp_layouts.hpp
/// detail: key layouts that follow the warp (face_mesh.cpp calls it last). Private to the core.
///
/// Each key's own feature-aware layout (mouth_layout.hpp) puts the nodes between the feature
/// points where that key's lip contours and a harmonic interior put them, which is up to 28 px
/// (default face, mouth-grid nodes) from where the RBF of a transition moves them: the two passes
/// of a frame then put a node in two places (pass_spread.hpp), and one pass per frame would
/// ghost. As the paper's "the mesh is constant for each individual" suggests, here one
/// reference key R (CM, or the face's first key without one) keeps its layout, and every other
/// key k gets rest_k = rest_R + D_Rk: the displacement of the transition R -> k exactly as the
/// bank computes it (the default WarpSettings, border locks, fold repair), snapped to 1/16 px,
/// with the feature nodes put exactly on key k's points (the RBF reaches them only to ~0.3 px
/// under lambda = 0.01). Border nodes stay on the border (their locked axis does not move).
///
/// Except the lip block (the mouth grid's nodes between the mouth corners and the outer lip
/// contours, `own`): there every key keeps its own layout, its rows on that key's lip contours.
/// Measured on the default face (docs/warp.md): warping the lip block too leaves an open mouth's
/// inner-lip rows where CM -> X puts them, which X -> CM does not bring back to within CM's
/// 3 px lip gap; the fold repair can then only unfold by freeing the feature nodes, and 54
/// ordered pairs (open -> closed or rounded) missed their lip points by up to 20.9 px.

#include <string>
#include <vector>

#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::core::detail {

/// The key whose layout the others follow: "CM" if the face has it, else key 0.
int layout_reference_key(const FaceModel& face);

/// Replaces mesh.key_nodes of every key but the reference by the warped reference layout (see
/// above; nodes n with own[n] keep each key's own) and sets mesh.layout_reference_key. Needs a
/// feature-aware mesh with adjacency (the fold repair uses it) and at least two keys; does nothing
/// otherwise. If the warp cannot be solved, or a key's warped layout has an inverted (or flat)
/// triangle at rest, the layouts are left as they are and mesh.layout_note says why. Returns
/// whether the layouts follow the warp now.
bool follow_warp_layouts(const FaceModel& face, FaceMesh& mesh, const std::vector<bool>& own);

}  // namespace talkface::core::detail
