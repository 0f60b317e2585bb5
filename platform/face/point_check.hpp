#pragma once
/// \file point_check.hpp
/// The 17 feature points of one labelled image, checked the one way every reader of labels
/// needs: a face folder's keys (face_loader) and make-face's --label (makeface/label_points).

#include <array>
#include <string>
#include <vector>

#include "face/face_error.hpp"
#include "face/labelme.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::platform::face {

/// What check_points found. `points` holds every point that was given once with a known label.
struct CheckedPoints {
  core::FeaturePoints points{};
  /// The entry each point came from (for messages naming its field), or null when missing.
  std::array<const LabelledPoint*, core::kFeaturePointCount> source{};
  bool complete = true;  ///< all 17 labels given
  bool inside = true;    ///< none outside the image
};

/// Checks `labelled` (the points of one LabelMe file or one key, read from `file` for `key`,
/// which may be empty): every label one of the 17 (LabelUnknown), none given twice
/// (LabelDuplicate), none missing (LabelMissing) and, when width and height are positive, none
/// outside that image (PointOutside); and, when all are there and inside, in the order of an
/// upright face (PointOrder: left of right, lips top to bottom). Every problem is appended to
/// `errors`; `source` points into `labelled`, which must outlive the result.
CheckedPoints check_points(const std::vector<LabelledPoint>& labelled, const std::string& file,
                           const std::string& key, int width, int height,
                           std::vector<FaceError>& errors);

/// "912x512".
std::string size_text(int width, int height);

/// "(412.0, 260.5)".
std::string point_text(core::Vec2 p);

}  // namespace talkface::platform::face
