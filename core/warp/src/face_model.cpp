#include "talkface/core/warp/face_model.hpp"

namespace talkface::core {
namespace {

constexpr std::array<std::string_view, kFeaturePointCount> kLabels{
    "mouth_left",    "mouth_right",      "upper_lip_top",  "upper_lip_bottom",
    "lower_lip_top", "lower_lip_bottom", "lower_lip_left", "lower_lip_right",
    "forehead",      "temple_right",     "cheek_right",    "jaw_right",
    "chin",          "jaw_left",         "cheek_left",     "temple_left",
    "nose_tip"};

}  // namespace

std::string_view feature_point_label(FeaturePoint p) { return kLabels[static_cast<int>(p)]; }

std::optional<FeaturePoint> parse_feature_point(std::string_view label) {
  for (int i = 0; i < kFeaturePointCount; ++i)
    if (kLabels[i] == label) return static_cast<FeaturePoint>(i);
  return std::nullopt;
}

}  // namespace talkface::core
