#include "face/labelme.hpp"

#include <nlohmann/json.hpp>

#include "face/json_strict.hpp"

namespace talkface::platform::face {

using nlohmann::json;

std::optional<LabelMeDocument> parse_labelme(std::string_view text, const std::string& file,
                                             const std::string& key,
                                             std::vector<FaceError>& errors) {
  auto doc = detail::parse_json_strict(text, file, key, errors);
  if (!doc) return std::nullopt;
  auto err = [&](FaceIssue issue, std::string field, std::string reason) {
    errors.push_back({issue, file, key, std::move(field), std::move(reason)});
  };
  if (!doc->is_object()) {
    err(FaceIssue::FieldType, "",
        "a LabelMe file must be a JSON object, not " + detail::json_type_name(*doc));
    return std::nullopt;
  }
  LabelMeDocument out;
  if (auto it = doc->find("imagePath"); it != doc->end() && it->is_string())
    out.image_path = it->get<std::string>();
  for (const char* name : {"imageWidth", "imageHeight"}) {
    auto it = doc->find(name);
    if (it == doc->end() || it->is_null()) continue;
    if (!it->is_number_integer() || it->get<long long>() <= 0 || it->get<long long>() > 1 << 20) {
      err(FaceIssue::FieldType, name, "must be a positive integer");
      continue;
    }
    (std::string_view(name) == "imageWidth" ? out.image_width : out.image_height) = it->get<int>();
  }
  auto shapes = doc->find("shapes");
  if (shapes == doc->end()) {
    err(FaceIssue::FieldMissing, "shapes", "no \"shapes\" array");
    return std::nullopt;
  }
  if (!shapes->is_array()) {
    err(FaceIssue::FieldType, "shapes", "must be an array, not " + detail::json_type_name(*shapes));
    return std::nullopt;
  }
  for (std::size_t i = 0; i < shapes->size(); ++i) {
    const json& shape = (*shapes)[i];
    const std::string field = "shapes[" + std::to_string(i) + "]";
    if (!shape.is_object()) {
      err(FaceIssue::FieldType, field, "a shape must be an object");
      continue;
    }
    auto label_it = shape.find("label");
    if (label_it == shape.end() || !label_it->is_string()) {
      err(FaceIssue::FieldMissing, field + ".label", "a shape needs a string label");
      continue;
    }
    const std::string label = label_it->get<std::string>();
    const bool feature_label = core::parse_feature_point(label).has_value();
    std::string type = "polygon";  // LabelMe's own default when shape_type is absent
    if (auto t = shape.find("shape_type"); t != shape.end() && t->is_string())
      type = t->get<std::string>();
    if (type != "point") {
      if (feature_label)
        err(FaceIssue::ShapeType, field,
            "label \"" + label + "\" is on a " + type +
                " shape; feature points must be shapes of type point");
      continue;  // other annotations in the same file are not ours to judge
    }
    auto pts = shape.find("points");
    if (pts == shape.end() || !pts->is_array() || pts->size() != 1 || !(*pts)[0].is_array() ||
        (*pts)[0].size() != 2) {
      err(FaceIssue::FieldType, field + ".points", "a point shape needs \"points\": [[x, y]]");
      continue;
    }
    auto x = detail::json_number((*pts)[0][0]);
    auto y = detail::json_number((*pts)[0][1]);
    if (!x || !y) {
      err(FaceIssue::FieldType, field + ".points", "coordinates must be finite numbers");
      continue;
    }
    out.points.push_back({label, {float(*x), float(*y)}, field + " (" + label + ")"});
  }
  return out;
}

std::string write_labelme(const core::FeaturePoints& points, const std::string& image_path,
                          int width, int height) {
  json shapes = json::array();
  for (int i = 0; i < core::kFeaturePointCount; ++i) {
    const auto& p = points[std::size_t(i)];
    shapes.push_back({{"label", std::string(core::feature_point_label(core::FeaturePoint(i)))},
                      {"points", json::array({json::array({p.x, p.y})})},
                      {"group_id", nullptr},
                      {"description", ""},
                      {"shape_type", "point"},
                      {"flags", json::object()}});
  }
  json doc = {{"version", "5.2.1"},      {"flags", json::object()}, {"shapes", shapes},
              {"imagePath", image_path}, {"imageData", nullptr},    {"imageHeight", height},
              {"imageWidth", width}};
  return doc.dump(2) + "\n";
}

}  // namespace talkface::platform::face
