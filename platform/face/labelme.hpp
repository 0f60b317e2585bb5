#pragma once
/// \file labelme.hpp
/// LabelMe point files: the JSON that the LabelMe annotation tool saves beside an image. Only
/// shapes of type "point" carry feature points; other shapes are ignored unless they use one of
/// the 17 feature labels (then it is an error: a polygon named "chin" is a labelling mistake).
///
/// LabelMe stores pixel coordinates with the origin at the top-left corner of the image, the
/// same convention as core::FaceModel, so points are taken as they are.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "face/face_error.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::platform::face {

/// One labelled point as read, before the 17 labels are checked.
struct LabelledPoint {
  std::string label;
  core::Vec2 position;
  std::string field;  ///< where it came from, for messages ("shapes[3]" or "keys.AA.points.chin")
};

/// The parts of a LabelMe document that a face needs.
struct LabelMeDocument {
  std::string image_path;  ///< "imagePath" as written (relative to the JSON file)
  int image_width = 0;     ///< "imageWidth", 0 if absent
  int image_height = 0;    ///< "imageHeight", 0 if absent
  std::vector<LabelledPoint> points;
};

/// Parses a LabelMe JSON document. Problems are appended to `errors` with `file` and `key` filled
/// in; returns nullopt when the document is unusable (syntax error, no "shapes" array).
std::optional<LabelMeDocument> parse_labelme(std::string_view text, const std::string& file,
                                             const std::string& key,
                                             std::vector<FaceError>& errors);

/// Writes a LabelMe 5 document (shape_type "point", imageData null) for the 17 points of a key.
std::string write_labelme(const core::FeaturePoints& points, const std::string& image_path,
                          int width, int height);

}  // namespace talkface::platform::face
