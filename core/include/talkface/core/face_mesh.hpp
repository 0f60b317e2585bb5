#pragma once
/// \file face_mesh.hpp
/// FaceMesh: the one triangle mesh every key is drawn with, the paper's coarse face grid and fine
/// mouth grid stitched together so that they can neither crack nor overlap.
///
/// Construction (all in image pixels, rest positions = texture coordinates):
///  - the face grid: face_cols x face_rows cells over the whole image;
///  - the mouth region R: the bounding box of the lip points of every key, grown by
///    mouth_margin * height on each side, kept at least 2 px inside the image;
///  - the face cells that touch R (or pass within one mouth cell of it) form a block U of whole
///    cells; they are removed, and R is covered by the mouth grid (mouth_cols x mouth_rows cells,
///    two triangles each);
///  - the frame U \ R is cut along the four diagonals from U's corners to R's corners into four
///    trapezoids, each triangulated by zipping the nodes of U's side to the ring nodes of R's side.
/// Every triangle shares whole edges with its neighbours (no T-junction), so any positions of the
/// nodes give a crack-free, single-cover picture as long as no triangle inverts (fold_check.hpp).
///
/// Nodes on the image border may only slide along it: their displacement across the border is
/// forced to 0 (so the warped mesh always covers the whole image and the corners never move).
///
/// The topology is static: a GLES2 renderer uploads nodes (texture coordinates) and triangles
/// once. Immutable after build; safe to share between threads.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "talkface/core/face_model.hpp"
#include "talkface/core/result.hpp"

namespace talkface::core {

/// An axis-aligned rectangle in pixels.
struct RectF {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// Which grid a triangle belongs to.
enum class MeshRegion : std::uint8_t { Face, Mouth };

/// Per-node constraints.
enum NodeLock : std::uint8_t {
  kLockNone = 0,
  kLockX = 1,  ///< on the left or right image border: dx is 0
  kLockY = 2,  ///< on the top or bottom image border: dy is 0
};

struct FaceMesh {
  int width = 0;   ///< image size the mesh was built for (pixels)
  int height = 0;
  RectF mouth;     ///< the mouth region R
  RectF face_hole; ///< the block U of removed face cells
  std::vector<Vec2> nodes;                        ///< rest positions = texture coords (pixels)
  std::vector<std::uint8_t> locks;                ///< NodeLock bits per node
  std::vector<std::array<std::uint16_t, 3>> triangles;  ///< counter-clockwise on screen
  std::vector<MeshRegion> regions;                ///< per triangle
  int mouth_node_begin = 0;                       ///< nodes [begin, end) are the mouth grid
  int mouth_node_end = 0;

  int node_count() const { return static_cast<int>(nodes.size()); }
  int triangle_count() const { return static_cast<int>(triangles.size()); }
};

/// The mouth region R of a face with these settings (see above), in pixels.
RectF mouth_region(const FaceModel& face, const GridSettings& grid);

/// Builds the mesh for face.grid. Fails on bad settings (non-positive cell counts, a mouth grid
/// whose cells would be under 1 px, more than 65535 nodes) or an empty face.
Result<FaceMesh> build_face_mesh(const FaceModel& face);
Result<FaceMesh> build_face_mesh(const FaceModel& face, const GridSettings& grid);

/// Twice the signed area of triangle (a, b, c): positive when counter-clockwise on screen
/// (x right, y down, so "counter-clockwise" as seen on the screen).
inline float signed_area2(Vec2 a, Vec2 b, Vec2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// Forces the locked components of per-node displacements to zero (in place).
void apply_locks(const FaceMesh& mesh, std::span<Vec2> displacements);

/// Where a rest-position point lies in the mesh: a triangle and barycentric weights.
struct MeshLocation {
  int triangle = -1;
  std::array<float, 3> weights{};
};

/// The triangle holding p (rest positions), or triangle = -1 when p is outside the image.
MeshLocation locate(const FaceMesh& mesh, Vec2 p);

/// The piecewise-linear displacement of the mesh at a located point: what the renderer does to
/// the pixel that sits there at rest.
Vec2 interpolate(const FaceMesh& mesh, const MeshLocation& at, std::span<const Vec2> displacements);

/// The largest distance (pixels) between the warped outer ring of the mouth grid and the warped
/// inner border of the face grid, measured geometrically (sampled along every border edge of
/// each side, distance to the nearest border segment of the other), for node positions
/// `positions`. 0 for a stitched mesh; the measure does not assume the stitching.
float max_border_gap(const FaceMesh& mesh, std::span<const Vec2> positions);

}  // namespace talkface::core
