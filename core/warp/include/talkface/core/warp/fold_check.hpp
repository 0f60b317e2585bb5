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

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/warp_settings.hpp"

namespace talkface::core {

/// Number of triangles of `mesh` at rest positions `rest` (mesh.rest(key) for a key's pass) that
/// invert for some c in [0, 1] when node n moves by c * displacements[n] (pixels).
int count_inverted_triangles(const FaceMesh& mesh, std::span<const Vec2> rest,
                             std::span<const Vec2> displacements);
/// The same in the reference layout mesh.nodes (meshes built by hand, one layout for all keys).
inline int count_inverted_triangles(const FaceMesh& mesh, std::span<const Vec2> displacements) {
  return count_inverted_triangles(mesh, mesh.nodes, displacements);
}

/// The smallest of A(c)/A0 over c in [0, 1] for one triangle: 1 = rigid, 0 = collapses,
/// negative = inverts. Lets callers report how close a warp comes to folding.
/// (Inline: the precompute calls it for every triangle of every pair.)
inline float min_area_ratio(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 d0, Vec2 d1, Vec2 d2) {
  const float e1x = p1.x - p0.x, e1y = p1.y - p0.y, e2x = p2.x - p0.x, e2y = p2.y - p0.y;
  const float f1x = d1.x - d0.x, f1y = d1.y - d0.y, f2x = d2.x - d0.x, f2y = d2.y - d0.y;
  const double a0 = e1x * e2y - e1y * e2x;
  const double a1 = double(e1x * f2y - e1y * f2x) + double(f1x * e2y - f1y * e2x);
  const double a2 = f1x * f2y - f1y * f2x;
  double mn = std::min(a0, a0 + a1 + a2);
  if (a2 > 0) {
    const double c = -a1 / (2 * a2);
    if (c > 0 && c < 1) mn = std::min(mn, a0 + c * (a1 + c * a2));
  }
  return a0 > 0 ? static_cast<float>(mn / a0) : -1.0f;
}

/// The per-node displacement map of A's mesh (rest positions mesh.rest(key_a)) towards B
/// (pixels, float reference path): the RBF evaluated at every node, border locks applied, then
/// fold repair if settings ask for it.
Result<std::vector<Vec2>> pair_displacements(const FaceModel& face, const FaceMesh& mesh, int key_a,
                                             int key_b, const WarpSettings& settings);

/// Relaxes the displacements of the nodes of inverting triangles (rest positions `rest`) towards
/// the mean of their neighbours (a Laplacian smoothing step, half way each sweep) until nothing
/// inverts or `iterations` sweeps have run; the patch smoothed grows by a ring of nodes every 8
/// sweeps. Locked components stay 0. Feature nodes (mesh.feature_nodes) keep their
/// displacement, so repair does not misalign a feature point, unless folds are left after
/// `iterations` sweeps: then up to `iterations` more run with them free. Returns the folds left.
int repair_folds(const FaceMesh& mesh, std::span<const Vec2> rest, std::span<Vec2> displacements,
                 int iterations);

/// Whole 1/16 px steps a node may move in each axis when unfold_on_grid repairs a fold that
/// rounding left: 4 steps = 0.25 px, well below what shows (docs/warp.md).
inline constexpr int kGridRepairSteps = 4;

/// Repairs the folds that rounding to the bank's 1/16 px grid (displacement_bank.hpp) leaves:
/// the float repair above stops as soon as nothing inverts, so a sliver it leaves at an area
/// ratio of 0.001 can tip over when its corners are rounded, and repairing the rounded map in
/// float only lands on another sliver that rounding tips again. Here `displacements` are on
/// that grid (multiples of 1/16 px, as from_q4 gives them) and stay on it: for a triangle that
/// inverts, one of its corners moves by whole steps, at most `max_steps` in each axis (locked
/// axes not at all), to the nearest place (Chebyshev distance) where fewer of that node's
/// triangles invert, the one with the largest smallest area ratio among them; feature nodes
/// (mesh.feature_nodes) move only when no other corner can. Every move lowers the count of
/// inverting triangles by at least one and nothing else changes, so the repair ends after at
/// most as many moves as there were folds. Returns the folds left (0 unless some inverting
/// triangle has no such move).
int unfold_on_grid(const FaceMesh& mesh, std::span<const Vec2> rest, std::span<Vec2> displacements,
                   int max_steps = kGridRepairSteps);

/// "0 fold-overs", "1 fold-over", "3 fold-overs": the count as the tools print it.
std::string fold_over_count(int n);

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
