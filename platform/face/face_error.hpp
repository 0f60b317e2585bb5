#pragma once
/// \file face_error.hpp
/// FaceError: one problem found in a face folder, naming the file, the key and the field. The
/// loader collects every problem it finds rather than stopping at the first, so that someone
/// labelling 26 photos fixes them all in one round.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace talkface::platform::face {

/// What kind of problem; tests check that each malformed case gives its own kind.
enum class FaceIssue : std::uint8_t {
  FileUnreadable,     ///< face.json or a LabelMe file cannot be opened
  JsonSyntax,         ///< not valid JSON
  DuplicateField,     ///< the same field twice in one JSON object
  SchemaVersion,      ///< schema_version missing or not one this loader knows
  FieldMissing,       ///< a required field is absent
  FieldType,          ///< a field has the wrong type or an out-of-range value
  KeyMissing,         ///< one of the 26 viseme keys is absent
  KeyUnknown,         ///< a key name that is neither a viseme nor a known extra
  ImageMissing,       ///< the key's image file does not exist or cannot be opened
  ImageCorrupt,       ///< the image is truncated, corrupt or not PNG/JPEG
  ImageSizeMismatch,  ///< keys differ in size, or a LabelMe file's size disagrees
  PointOutside,       ///< a feature point lies outside its image
  LabelMissing,       ///< one of the 17 feature point labels is absent
  LabelDuplicate,     ///< a label given twice
  LabelUnknown,       ///< a label not among the 17
  PointOrder,         ///< points out of order (left/right or top/bottom swapped)
  ShapeType,          ///< a LabelMe shape carrying a feature label is not a single point
  FoldOver,           ///< a transition between two keys folds the mesh
  WarpInvalid,        ///< the warp engine refuses the points (coinciding points, singular system)
};

/// The name of an issue kind, e.g. "point-outside".
std::string_view face_issue_name(FaceIssue issue);

/// One problem. Empty parts are left out of text().
struct FaceError {
  FaceIssue issue;
  std::string file;    ///< path as given, relative to the face folder where possible
  std::string key;     ///< key name ("AA", "blink"), empty for face-wide problems
  std::string field;   ///< JSON path of the field ("keys.AA.points.chin"), or empty
  std::string reason;  ///< what is wrong, in words

  /// "face.json: key AA: keys.AA.points.chin: outside the 512x512 image (600, 20)".
  std::string text() const;
};

/// All errors, one per line, each prefixed by "error: ".
std::string join_face_errors(const std::vector<FaceError>& errors);

}  // namespace talkface::platform::face
