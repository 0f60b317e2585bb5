#pragma once
/// \file key_image.hpp
/// The picture side of make-face's keys (docs/make-face.md, Keys): the crop box, a picked frame
/// cropped and scaled to the key size with its points carried along, brightness matched to the
/// labelled frame's so that blended keys do not flicker, and the eye region's change that finds
/// a blink. OpenCV's imgproc does the scaling, inside key_image.cpp.

#include <span>
#include <string_view>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_model.hpp"
#include "track/point_tracker.hpp"

namespace talkface::platform::makeface {

/// A rectangle of the video frame, pixels.
struct CropBox {
  int x = 0, y = 0, width = 0, height = 0;
};

/// Parses --crop "X,Y,W,H" (non-negative integers, W and H ≥ 16) and checks it lies inside a
/// frame of `frame_w` × `frame_h`. Errors say which and why.
core::Result<CropBox> parse_crop(std::string_view text, int frame_w, int frame_h);

/// The default crop: the box around every tracked point of every frame (the head's outline
/// points bound it), grown by `margin` of its height above and below and as much at the sides,
/// then widened or heightened to `aspect` (width / height: the default face's 912/512) and
/// moved, or shrunk, to lie inside the frame.
CropBox default_crop(std::span<const core::FeaturePoints> points, int frame_w, int frame_h,
                     double aspect, double margin = 0.35);

/// `frame` cut to `box` and scaled to `out_w` × `out_h` (area averaging down, bilinear up; a
/// box of the output's size is copied exactly), and its points carried into the key's pixels.
struct KeyImage {
  core::ImageRgba8 image;
  core::FeaturePoints points{};
};
KeyImage crop_key(const core::ImageRgba8& frame, const core::FeaturePoints& points,
                  const CropBox& box, int out_w, int out_h);

/// The mean luma of the face above the mouth (between the temples and cheeks, from the
/// hairline to the nose tip): the skin, which the light changes and the speech does not.
double face_luma(const core::ImageRgba8& image, const core::FeaturePoints& points);

/// Scales the key's colours so its face_luma matches `target_luma` (one gain on R, G and B);
/// gains within 0.2 % of 1 are left alone, so a key that already matches keeps its pixels.
/// Returns the gain applied.
double match_brightness(core::ImageRgba8& image, const core::FeaturePoints& points,
                        double target_luma);

/// The eye region of a frame's points: across the face between the temples, from a little
/// above the temples (eyebrow height) to half-way down to the nose tip.
CropBox eye_region(const core::FeaturePoints& points, int frame_w, int frame_h);

/// The mean absolute difference, grey levels, between the eye region of `frame` (placed by its
/// points) and the same region of `labelled` (placed by the labels): the eyes' change from the
/// labelled frame, with the head's motion taken out: the labelled frame is compared where the
/// skull's points (forehead, temples, nose tip) put it, by the similarity that moves them, and
/// the same difference over the cheeks below the eyes, which a blink leaves alone, is taken
/// away (what the registration leaves, and the light). Large while the eyes are closed, near 0
/// otherwise.
double eye_change(const track::GrayFrame& frame, const core::FeaturePoints& points,
                  const track::GrayFrame& labelled, const core::FeaturePoints& labels);

}  // namespace talkface::platform::makeface
