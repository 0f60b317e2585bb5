#pragma once
/// \file fold_check.hpp
/// Fold-over check: does any triangle of the mesh invert while a key's mesh moves towards
/// another key's geometry, at ANY c in [0, 1]? Used by the tests, the kernel table
/// (docs/warp.md) and the face checker.
///
/// A pass moves node n to rest[n] + c * d[n]. A triangle's signed area is then a quadratic in c,
/// A(c) = A0 + A1 c + A2 c^2, so "inverts somewhere in [0, 1]" is decided exactly from A(1) and
/// the parabola's vertex, not by sampling c. A triangle counts as folded when A(c) <= 0.
///
/// A transition A -> B draws two passes: A's mesh with the map A->B, and B's mesh with the map
/// B->A (c running the other way), so a transition folds if either ordered pair does.

#include <span>
#include <string>
#include <vector>

#include "talkface/core/face_mesh.hpp"
#include "talkface/core/rbf_warp.hpp"
#include "talkface/core/result.hpp"

namespace talkface::core {

/// Number of triangles of `mesh` that invert for some c in [0, 1] when node n moves by
/// c * displacements[n] (pixels).
int count_inverted_triangles(const FaceMesh& mesh, std::span<const Vec2> displacements);

/// The smallest of A(c)/A0 over c in [0, 1] for one triangle: 1 = rigid, 0 = collapses,
/// negative = inverts. Lets callers report how close a warp comes to folding.
float min_area_ratio(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 d0, Vec2 d1, Vec2 d2);

/// The per-node displacement map of A's mesh towards B (pixels, float reference path): the RBF
/// evaluated at every node, border locks applied, then fold repair if settings ask for it.
Result<std::vector<Vec2>> pair_displacements(const FaceModel& face, const FaceMesh& mesh,
                                             int key_a, int key_b, const WarpSettings& settings);

/// Relaxes the displacements of the nodes of inverting triangles towards the mean of their
/// neighbours (a Laplacian smoothing step, half way each sweep) until nothing inverts or
/// `iterations` sweeps have run. Locked components stay 0. Returns the folds left.
int repair_folds(const FaceMesh& mesh, std::span<Vec2> displacements, int iterations);

/// Fold-overs of A's mesh (built from face.grid) moving towards B with this warp: the count of
/// count_inverted_triangles. Fails on bad input (validate_face) or a singular system.
Result<int> count_fold_overs(const FaceModel& face, int key_a, int key_b,
                             const WarpSettings& settings);

/// One ordered pair that folds.
struct FoldedPair {
  int key_a = 0;
  int key_b = 0;
  int triangles = 0;
};

/// Fold-overs of a whole face: every ordered pair A != B.
struct FoldSummary {
  int pairs_checked = 0;
  int pairs_folded = 0;
  int triangles_folded = 0;        ///< summed over pairs
  std::vector<FoldedPair> folded;  ///< the pairs that fold, in (A, B) order
  /// "face 'x': 3 of 12 ordered pairs fold (AA->CM: 4 triangles, ...)" or "... no fold-overs".
  std::string message(const FaceModel& face) const;
};

/// Checks every ordered pair of the face with one mesh. Fails on bad input.
Result<FoldSummary> check_fold_overs(const FaceModel& face, const WarpSettings& settings);

}  // namespace talkface::core
