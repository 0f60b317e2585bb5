#pragma once
/// \file face_painter.hpp
/// paint_key: draws one key of the generated default face (a shaded, anti-aliased head with
/// hair, eyes, brows, nose, neck and shoulders) with the mouth of a viseme and a small head
/// pose, and returns the exact positions of its 17 feature points.

#include <string_view>

#include "mouth_shape.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::tools::face_gen {

/// A small rigid head motion, as between photographs: shift in pixels, roll in degrees about
/// the base of the neck's top (below the chin).
struct HeadPose {
  float dx = 0, dy = 0, roll_deg = 0;
};

struct KeySpec {
  std::string_view name;
  MouthShape mouth;
  HeadPose pose;
  bool eyes_closed = false;
};

/// The drawn key: the image and its feature points (image pixels).
struct PaintedKey {
  core::ImageRgba8 image;
  core::FeaturePoints points{};
};

/// Paints a key at `width` x `height` pixels: the layout is designed 512 high and scales with
/// the height; the face keeps its place in the middle and the background and shoulders fill the
/// width (width >= height).
PaintedKey paint_key(const KeySpec& spec, int width, int height, int supersample = 3);

}  // namespace talkface::tools::face_gen
