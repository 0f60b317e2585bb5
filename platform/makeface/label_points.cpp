#include "makeface/label_points.hpp"

#include "face/labelme.hpp"
#include "face/point_check.hpp"
#include "io/file_io.hpp"

namespace talkface::platform::makeface {

core::Result<core::FeaturePoints> read_label_points(const std::string& path, int frame_w,
                                                    int frame_h) {
  const auto text = read_text_file(path);
  if (!text.ok()) return text.error();
  std::vector<face::FaceError> errors;
  const auto doc = face::parse_labelme(text.value(), path, "label", errors);
  std::vector<std::string> problems;
  core::FeaturePoints points{};
  if (doc) {
    if ((doc->image_width != 0 && doc->image_width != frame_w) ||
        (doc->image_height != 0 && doc->image_height != frame_h))
      problems.push_back(path + ": made for a " +
                         face::size_text(doc->image_width, doc->image_height) +
                         " still, but the video's frames are " + face::size_text(frame_w, frame_h));
    // The points are checked as a face folder's keys are (face/point_check.hpp).
    points = face::check_points(doc->points, path, "", frame_w, frame_h, errors).points;
  }
  for (const auto& e : errors) problems.push_back(e.text());
  if (!doc && problems.empty()) problems.push_back(path + ": not a LabelMe file");
  if (problems.empty()) return points;
  std::string all;
  for (const auto& p : problems) all += (all.empty() ? "" : "\n") + p;
  return core::Error{all};
}

}  // namespace talkface::platform::makeface
