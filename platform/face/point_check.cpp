#include "face/point_check.hpp"

#include <cstdio>

namespace talkface::platform::face {

std::string point_text(core::Vec2 p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f)", double(p.x), double(p.y));
  return buf;
}

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

namespace {

/// The order of the points on a face that is upright to within a few degrees: left of right
/// (the viewer's left), lips stacked top to bottom, nose between forehead and lips. Swapped
/// labels are the commonest labelling mistake; the warp's fold repair would otherwise hide
/// them and draw a face turned inside out.
void check_order(const CheckedPoints& c, const std::string& file, const std::string& key,
                 std::vector<FaceError>& errors) {
  using FP = core::FeaturePoint;
  struct Rule {
    FP first, second;
    bool along_x;  ///< first.x < second.x, else first.y <= second.y
    const char* what;
  };
  static constexpr Rule kRules[] = {
      {FP::MouthLeft, FP::MouthRight, true, "left of"},
      {FP::LowerLipLeft, FP::LowerLipRight, true, "left of"},
      {FP::MouthLeft, FP::LowerLipLeft, true, "left of"},
      {FP::LowerLipRight, FP::MouthRight, true, "left of"},
      {FP::TempleLeft, FP::TempleRight, true, "left of"},
      {FP::CheekLeft, FP::CheekRight, true, "left of"},
      {FP::JawLeft, FP::JawRight, true, "left of"},
      {FP::UpperLipTop, FP::UpperLipBottom, false, "above"},
      {FP::UpperLipBottom, FP::LowerLipTop, false, "above"},
      {FP::LowerLipTop, FP::LowerLipBottom, false, "above"},
      {FP::Forehead, FP::NoseTip, false, "above"},
      {FP::NoseTip, FP::UpperLipTop, false, "above"},
      {FP::LowerLipBottom, FP::Chin, false, "above"},
  };
  for (const Rule& r : kRules) {
    const auto a = c.points[std::size_t(r.first)], b = c.points[std::size_t(r.second)];
    if (r.along_x ? a.x < b.x : a.y <= b.y) continue;
    const std::string la(core::feature_point_label(r.first)),
        lb(core::feature_point_label(r.second));
    errors.push_back({FaceIssue::PointOrder, file, key, c.source[std::size_t(r.first)]->field,
                      la + " " + point_text(a) + " must be " + r.what + " " + lb + " " +
                          point_text(b) + " (left and right are the viewer's; swapped labels?)"});
  }
}

}  // namespace

CheckedPoints check_points(const std::vector<LabelledPoint>& labelled, const std::string& file,
                           const std::string& key, int width, int height,
                           std::vector<FaceError>& errors) {
  CheckedPoints out;
  auto error = [&](FaceIssue issue, const std::string& field, std::string reason) {
    errors.push_back({issue, file, key, field, std::move(reason)});
  };
  for (const auto& p : labelled) {
    const auto fp = core::parse_feature_point(p.label);
    if (!fp) {
      error(FaceIssue::LabelUnknown, p.field,
            "unknown label \"" + p.label +
                "\" (labels: mouth_left, mouth_right, ..., nose_tip; see docs/face-format.md)");
      continue;
    }
    auto& slot = out.source[std::size_t(*fp)];
    if (slot != nullptr) {
      error(FaceIssue::LabelDuplicate, p.field,
            "label \"" + p.label + "\" given twice (also at " + slot->field + ")");
      continue;
    }
    slot = &p;
    out.points[std::size_t(*fp)] = p.position;
    if (width > 0 && height > 0 &&
        (p.position.x < 0 || p.position.y < 0 || p.position.x > float(width) ||
         p.position.y > float(height))) {
      out.inside = false;
      error(FaceIssue::PointOutside, p.field,
            point_text(p.position) + " is outside the " + size_text(width, height) + " image");
    }
  }
  for (int i = 0; i < core::kFeaturePointCount; ++i)
    if (out.source[std::size_t(i)] == nullptr) {
      out.complete = false;
      const std::string label(core::feature_point_label(core::FeaturePoint(i)));
      error(FaceIssue::LabelMissing, label, "feature point \"" + label + "\" is missing");
    }
  if (out.complete && out.inside) check_order(out, file, key, errors);
  return out;
}

}  // namespace talkface::platform::face
