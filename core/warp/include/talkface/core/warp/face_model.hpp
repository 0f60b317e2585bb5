#pragma once
/// \file face_model.hpp
/// FaceModel: the key images of a face, the 17 labelled feature points of each, and the grid
/// settings. Plain data: reading files is the loader's job (platform), warping is rbf_warp's.
///
/// Coordinates are image pixels, x to the right, y down, origin at the top-left corner of the
/// top-left pixel (so a pixel's centre is at +0.5). The four image corners are pinned feature
/// points as well (the paper's "convexity" points); they are implied, not stored.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "talkface/core/image.hpp"

namespace talkface::core {

/// A point in image pixels.
struct Vec2 {
  float x = 0;
  float y = 0;
};

/// The 17 labelled feature points of the paper: 8 on the lips, 8 on the face boundary, 1 on the
/// nose. Left and right are the viewer's (image) left and right.
enum class FeaturePoint : std::uint8_t {
  // lips (8): the corners, the outer and inner edges of both lips on the mid-line, and two
  // points on the outer lower lip half-way to the corners (the lower lip and jaw move most).
  MouthLeft,
  MouthRight,
  UpperLipTop,
  UpperLipBottom,
  LowerLipTop,
  LowerLipBottom,
  LowerLipLeft,
  LowerLipRight,
  // face boundary (8), clockwise from the top of the forehead
  Forehead,
  TempleRight,
  CheekRight,
  JawRight,
  Chin,
  JawLeft,
  CheekLeft,
  TempleLeft,
  // nose (1)
  NoseTip,
};

inline constexpr int kFeaturePointCount = 17;
inline constexpr int kLipPointCount = 8;  ///< the first 8 FeaturePoints are the lips

/// The label of a feature point as it appears in face.json and LabelMe files ("mouth_left").
std::string_view feature_point_label(FeaturePoint p);

/// Parses a label as feature_point_label prints it.
std::optional<FeaturePoint> parse_feature_point(std::string_view label);

/// The 17 points of one key image, indexed by FeaturePoint.
using FeaturePoints = std::array<Vec2, kFeaturePointCount>;

/// One key image of a face: a viseme ("AA", "CM", ...) or an extra key ("blink").
struct FaceKey {
  std::string name;
  ImageRgba8 image;
  FeaturePoints points{};
};

/// Mesh settings. Cell counts are the paper's defaults; cell sizes follow the image size.
struct GridSettings {
  int face_cols = 3;  ///< coarse grid over the whole image (paper: 3 x 4)
  int face_rows = 4;
  int mouth_cols = 14;  ///< fine grid over the mouth region (paper: 14 x 13)
  int mouth_rows = 13;
  /// Margin around the bounding box of the lip points (over all keys) that makes the mouth
  /// region, as a fraction of the image height.
  float mouth_margin = 0.06f;
  /// The feature points outside the mouth grid (forehead, temples, cheeks, nose tip) become
  /// nodes of the face grid, placed at each key's point (face_mesh.hpp); false keeps the
  /// plain face grid (for comparisons: those points then misalign by several pixels).
  bool face_point_nodes = true;
  /// Rings of nodes around the head outline (head_rig.hpp), so that the head weight falls
  /// from 1 to 0 smoothly in the coarse face grid; false leaves the grid as it is (the
  /// weights are then carried by whatever nodes there are, and the head is not rigid).
  bool head_ring_nodes = true;
  /// Every key's layout but its lip block follows the warp from one reference key (rest_k =
  /// rest_R + D_Rk, face_mesh.hpp), so that the passes of a frame put the nodes nearer one
  /// place and more frames can be drawn in one pass; false keeps each key's own feature-aware
  /// layout (for comparisons).
  bool warp_layouts = true;
};

/// A face: K key images of one size with their feature points.
struct FaceModel {
  std::string name;
  std::vector<FaceKey> keys;
  GridSettings grid;

  int width() const { return keys.empty() ? 0 : keys.front().image.width; }
  int height() const { return keys.empty() ? 0 : keys.front().image.height; }
  /// Index of the key with this name, or -1.
  int find_key(std::string_view key_name) const {
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i].name == key_name) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace talkface::core
