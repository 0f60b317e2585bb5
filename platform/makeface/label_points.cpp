#include "makeface/label_points.hpp"

#include <array>

#include "face/labelme.hpp"
#include "io/file_io.hpp"

namespace talkface::platform::makeface {

core::Result<core::FeaturePoints> read_label_points(const std::string& path, int frame_w,
                                                    int frame_h) {
  const auto text = read_text_file(path);
  if (!text.ok()) return text.error();
  std::vector<face::FaceError> errors;
  const auto doc = face::parse_labelme(text.value(), path, "label", errors);
  std::vector<std::string> problems;
  for (const auto& e : errors) problems.push_back(e.text());
  core::FeaturePoints points{};
  if (doc) {
    if ((doc->image_width != 0 && doc->image_width != frame_w) ||
        (doc->image_height != 0 && doc->image_height != frame_h))
      problems.push_back(path + ": made for a " + std::to_string(doc->image_width) + "x" +
                         std::to_string(doc->image_height) + " still, but the video's frames are " +
                         std::to_string(frame_w) + "x" + std::to_string(frame_h));
    std::array<bool, core::kFeaturePointCount> seen{};
    for (const auto& p : doc->points) {
      const auto fp = core::parse_feature_point(p.label);
      if (!fp) {
        problems.push_back(path + ": " + p.field + ": \"" + p.label +
                           "\" is not one of the 17 labels (docs/face-format.md)");
        continue;
      }
      if (seen[std::size_t(*fp)]) {
        problems.push_back(path + ": " + p.field + ": \"" + p.label + "\" is given twice");
        continue;
      }
      seen[std::size_t(*fp)] = true;
      points[std::size_t(*fp)] = p.position;
      if (p.position.x < 0 || p.position.y < 0 || p.position.x > float(frame_w) ||
          p.position.y > float(frame_h))
        problems.push_back(path + ": " + p.field + ": \"" + p.label + "\" lies outside the " +
                           std::to_string(frame_w) + "x" + std::to_string(frame_h) + " frame");
    }
    for (int i = 0; i < core::kFeaturePointCount; ++i)
      if (!seen[std::size_t(i)])
        problems.push_back(path + ": \"" +
                           std::string(core::feature_point_label(core::FeaturePoint(i))) +
                           "\" is missing (all 17 points are needed)");
  } else if (problems.empty()) {
    problems.push_back(path + ": not a LabelMe file");
  }
  if (problems.empty()) return points;
  std::string all;
  for (const auto& p : problems) all += (all.empty() ? "" : "\n") + p;
  return core::Error{all};
}

}  // namespace talkface::platform::makeface
