#pragma once
/// \file face_mesh.hpp
/// FaceMesh: the one triangle mesh every key is drawn with, the paper's coarse face grid and fine
/// mouth grid stitched together so that they can neither crack nor overlap.
///
/// Construction (all in image pixels):
///  - the face grid: face_cols x face_rows cells over the whole image;
///  - the mouth region R: the bounding box of the lip, jaw and chin points of every key (so the
///    jaw drop is carried by the fine grid), grown by mouth_margin * height on each side; a
///    side that would come within one mouth cell of the image border is put ON the border;
///  - the face cells that touch R (or pass within one mouth cell of it) form a block U of whole
///    cells; they are removed, and R is covered by the mouth grid (mouth_cols x mouth_rows cells,
///    two triangles each);
///  - the frame U \ R is cut along the four diagonals from U's corners to R's corners into four
///    trapezoids, each triangulated by zipping the nodes of U's side to the ring nodes of R's side
///    (a side of R on the image border has no trapezoid).
/// Every triangle shares whole edges with its neighbours (no T-junction), so any positions of the
/// nodes give a crack-free, single-cover picture as long as no triangle inverts (fold_check.hpp).
///
/// Feature-aware layout (mouth grids of at least 8 x 8 cells): the topology is the same for every
/// key, but each key has its own rest positions (= texture coordinates in its image): the mouth
/// grid's interior rows and columns pass through that key's lip, jaw and chin points, so those 11
/// feature points are mesh nodes of every key (feature_nodes) and a transition moves them exactly
/// as the RBF does. Without this, a closed mouth's inner lips (3 px apart) share one cell and no
/// piecewise-linear map can open them: the mid-transition frame shows a double lip (docs/warp.md).
/// The other 6 points (forehead, temples, cheeks, nose tip) get nodes of their own inserted into
/// the face grid or its frame (GridSettings::face_point_nodes; core/warp/src/face_point_nodes.hpp),
/// placed at each key's point, so all 17 are nodes and a head shift is carried exactly too.
/// Apart from those inserted nodes, the face grid, the frame and the mouth grid's ring are the
/// same in every key's own layout. Then (GridSettings::warp_layouts, on by default) the layouts
/// are made to follow the warp: one reference key keeps its own, every other key's is the
/// reference's moved by the transition's warp (but for its own lip block and feature points),
/// so that the two passes of a frame put the nodes between the feature points nearer one place
/// too (core/warp/src/warp_layouts.hpp).
///
/// Nodes on the image border may only slide along it: their displacement across the border is
/// forced to 0 (so the warped mesh always covers the whole image and the corners never move).
///
/// The topology is static: a GLES2 renderer uploads triangles once and one block of rest
/// positions per key. Immutable after build; safe to share between threads.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_model.hpp"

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
  int width = 0;  ///< image size the mesh was built for (pixels)
  int height = 0;
  RectF mouth;                      ///< the mouth region R
  RectF face_hole;                  ///< the block U of removed face cells
  std::vector<Vec2> nodes;          ///< rest positions = texture coords (pixels)
  std::vector<std::uint8_t> locks;  ///< NodeLock bits per node
  std::vector<std::array<std::uint16_t, 3>> triangles;  ///< counter-clockwise on screen
  std::vector<MeshRegion> regions;                      ///< per triangle
  int mouth_node_begin = 0;                             ///< nodes [begin, end) are the mouth grid
  int mouth_node_end = 0;
  /// Rest positions of every node in each key's image (pixels, snapped to 1/16 px), when the
  /// layout is feature-aware; empty when every key uses `nodes` (then `nodes` is the layout).
  /// `nodes` is always the regular reference layout (what the grids are before adaptation).
  std::vector<std::vector<Vec2>> key_nodes;
  /// The node that carries each feature point in every key's layout, or -1. The points outside
  /// the mouth grid have nodes after the mouth grid's (from mouth_node_end on).
  std::array<int, kFeaturePointCount> feature_nodes = filled(-1);
  /// The key whose layout every other key's follows (GridSettings::warp_layouts,
  /// core/warp/src/warp_layouts.hpp: rest_k = rest_R + D_Rk), or -1 when each key has its own.
  int layout_reference_key = -1;
  /// Why the layouts are not what the settings ask for (a key's own layout inverted at rest, so
  /// every key uses the regular grid; or the warped layouts inverted, so each key keeps its
  /// own), for diagnostics; empty when they are.
  std::string layout_note;
  /// Node adjacency (CSR: the neighbours of n are neighbours[neighbour_begin[n] ..
  /// neighbour_begin[n + 1]]), for smoothing passes such as fold repair.
  std::vector<int> neighbour_begin;
  std::vector<int> neighbours;
  /// The head rig (head_rig.hpp), when the face has one: each node's head weight (1 moves
  /// with the head, 0 stays; 0 on the image border), the neck pivot and the face height
  /// (forehead to chin, pixels). Nodes [head_node_begin, node_count()) are the ring around the
  /// head outline (GridSettings::head_ring_nodes) that carries the weight's fall.
  std::vector<float> head_weights;
  Vec2 head_pivot;
  float head_height = 0;
  int head_node_begin = 0;

  int node_count() const { return static_cast<int>(nodes.size()); }
  int triangle_count() const { return static_cast<int>(triangles.size()); }
  bool feature_aware() const { return !key_nodes.empty(); }
  bool has_head_rig() const { return head_weights.size() == nodes.size() && !nodes.empty(); }
  /// Rest positions of key `key`'s mesh (texture coordinates in its image).
  std::span<const Vec2> rest(int key) const {
    return key_nodes.empty() ? std::span<const Vec2>(nodes)
                             : std::span<const Vec2>(key_nodes[std::size_t(key)]);
  }

 private:
  static std::array<int, kFeaturePointCount> filled(int v) {
    std::array<int, kFeaturePointCount> a{};
    a.fill(v);
    return a;
  }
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

/// The triangle holding p (rest positions `rest`: mesh.rest(key) for a key's mesh), or
/// triangle = -1 when p is outside the image.
MeshLocation locate(const FaceMesh& mesh, std::span<const Vec2> rest, Vec2 p);
/// locate() in the reference layout mesh.nodes.
inline MeshLocation locate(const FaceMesh& mesh, Vec2 p) { return locate(mesh, mesh.nodes, p); }

/// Fills mesh.neighbour_begin / neighbours from the triangles (for meshes built by hand).
void build_adjacency(FaceMesh& mesh);

/// The piecewise-linear displacement of the mesh at a located point: what the renderer does to
/// the pixel that sits there at rest.
Vec2 interpolate(const FaceMesh& mesh, const MeshLocation& at, std::span<const Vec2> displacements);

/// The largest distance (pixels) between the warped outer ring of the mouth grid and the warped
/// inner border of the face grid, measured geometrically (sampled along every border edge of
/// each side, distance to the nearest border segment of the other), for node positions
/// `positions`. 0 for a stitched mesh; the measure does not assume the stitching.
float max_border_gap(const FaceMesh& mesh, std::span<const Vec2> positions);

}  // namespace talkface::core
