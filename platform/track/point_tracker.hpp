#pragma once
/// \file point_tracker.hpp
/// make-face's tracking (docs/make-face.md, Tracking): the 17 feature points of one labelled
/// frame followed through a video, frame by frame, by pyramidal Lucas-Kanade optical flow
/// (OpenCV's video module, kept inside point_tracker.cpp: no OpenCV type crosses this header).
///
/// Each step tracks the points from the previous frame to the next, checks every point by
/// tracking it back (the forward-backward check of Kalal, Mikolajczyk and Matas; a lip point
/// that fails it once more at the full image only, its windows alike), then, where
/// the next frame still looks like the labelled one around a point, refines it by LK from the
/// labelled frame itself, so that the error of a long run does not grow with its length
/// (frame-to-frame tracking alone drifts like a random walk). A point that fails the check, or
/// that LK loses, is re-estimated from the motion of its nearest good neighbours since its last
/// good position (the outer lips' mid-line: from the head's and the chin's since the labelled
/// frame), and
/// flagged. The face's outline points are followed at stand-ins inside the face and reported at
/// their labelled offset (TrackOptions::outline_inset_px); the lips' inner edges and the lower
/// lip's sides are placed from the outer lips by the labelled mouth's shape
/// (TrackOptions::lip_shape), the sides then looked for across the mouth's line by the labelled
/// frame's strip about them (TrackOptions::side_search_px).
///
/// Coordinates are image pixels as face.json's: x right, y down, 0 at the top-left corner of the
/// top-left pixel, so a pixel's centre is at +0.5.

#include <cstdint>
#include <memory>
#include <vector>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::platform::track {

/// An 8-bit luma image, row-major, top row first, no padding (width * height bytes). A Y4M
/// file's Y plane is one as it is.
struct GrayFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

/// BT.601 luma of an RGBA image (0.299 R + 0.587 G + 0.114 B, full range, alpha ignored).
GrayFrame to_gray(const core::ImageRgba8& image);

/// `points` with the lips' inner edges and the lower lip's sides placed from its corners and
/// outer edges by the mouth of `labelled` (TrackOptions::lip_shape), the outer edges' mid-line
/// points first put back at their labelled place along the corners' line (a fraction of the
/// mouth's width; LK cannot see motion along an edge): each lip keeps its
/// labelled thickness across the corners' line, times `scale` (the head's since the labelled
/// frame), and each side its place between its corner and the lower lip's bottom. A closed mouth
/// pressed tighter than when labelled keeps the labelled gap between the inner edges (at least
/// 1.5 times the warp's least separation), both lips thinned in proportion.
core::FeaturePoints place_lips_by_shape(const core::FeaturePoints& labelled, double scale,
                                        core::FeaturePoints points);

/// A lower lip's side placed at `start` (by the lips' shape, above) looked for along `across`
/// (the normal of the corners' line; normalised here) within `range_px`: the place where the
/// strip of `labelled` about `label` (7 px along the lip, 15 px across it: the lip's outer edge
/// against the skin below) matches `frame` best, by the sum of absolute differences, to a
/// fraction of a pixel. `start` when the best lies at the end of the range (nothing there looks
/// like the side), or for an empty frame or a zero direction (TrackOptions::side_search_px).
core::Vec2 find_lip_side(const GrayFrame& labelled, core::Vec2 label, const GrayFrame& frame,
                         core::Vec2 start, core::Vec2 across, double range_px);

struct TrackOptions;
/// The points TrackOptions::lip_shape places (bit i for point i; 0 when it is off): their
/// motion is the outer lips', so measures of the lips' motion leave them out.
std::uint32_t shaped_points(const TrackOptions& options);

/// The tracker's settings. The defaults are the measured choices of docs/make-face.md.
struct TrackOptions {
  int window = 21;  ///< LK window, pixels square (odd)
  /// The lips' LK window (odd; 0: `window`). Smaller than the face's: a window about a lip's
  /// point takes in the other lip and the mouth's inside as the mouth opens, and follows them
  /// (docs/make-face.md, Measured on the default face, and The lips' shape).
  int lip_window = 11;
  /// The face's outline points (forehead to chin) are followed at a stand-in this far inside
  /// the face, towards the nose tip (at most half the way), and reported at their labelled
  /// offset from it. On the outline a window is half backdrop, or neck, which does not move
  /// with the jaw, and the outline's edge outweighs the skin's texture, so motion along the
  /// outline does not show (the jaw's worst, docs/make-face.md). 0: tracked where they are.
  double outline_inset_px = 12;
  /// The lips' other points (the inner edges of both lips, the lower lip's sides) are placed
  /// from the outer four by the labelled frame's mouth: each lip keeps its labelled thickness
  /// across the mouth's line, scaled as the head is, and each side its place between its corner
  /// and the lower lip's bottom. Their own windows see the teeth and the mouth's dark come and
  /// go, which LK cannot follow (docs/make-face.md, Lips). false: tracked as the others.
  bool lip_shape = true;
  /// The lower lip's sides, once the lips' shape has placed them, are looked for across the
  /// corners' line within this distance (pixels; 0: not): the place where the labelled frame's
  /// strip about the side (the lip's outer edge against the skin below) matches best. The
  /// shape of one example puts them up to 6 px low on a rounded mouth (docs/make-face.md).
  double side_search_px = 8;
  int levels = 3;  ///< pyramid levels above the full image (OpenCV's maxLevel)
  /// A point whose track back to the previous frame lands further than this from where it
  /// started has failed the forward-backward check.
  double max_fb_error_px = 1.0;
  /// Refine every point by LK from the labelled frame, the frame-to-frame estimate as the start.
  bool refine_to_labelled = true;
  /// A lip point that fails the forward-backward check is checked again on the way back at the
  /// full image only, from where it started, and kept if it lands within max_fb_error_px and
  /// its windows in the two frames differ by at most this mean absolute difference, grey
  /// levels (0: never). At the pyramid's coarse levels a lip's window takes in the whole mouth,
  /// and the way back from a mouth that opened in one frame flew off by up to 114 px though
  /// the way there was right (docs/make-face.md, The lips' way back).
  double max_fine_back_difference = 4.0;
  /// A refinement is taken only if it tracks back to the labelled point within this distance
  /// (its own forward-backward check) ...
  double max_refine_fb_error_px = 0.5;
  /// ... and moves the frame-to-frame estimate by no more than this (beyond it the labelled
  /// frame's patch has matched something else: a lip that changed its shape).
  double max_refine_shift_px = 2.0;
  /// A point not refined is looked for afresh where the labelled frame has it (moved as the
  /// refined points moved), and taken there if it tracks back within max_refine_fb_error_px and
  /// the two windows differ by at most this mean absolute difference, grey levels (0: never),
  /// and by less than they do where the point was followed to: along the jaw's edge the found
  /// point slid to another place that the labelled window matches nearly as well.
  double max_anchor_difference = 6.0;
  int max_iterations = 40;  ///< LK iterations per pyramid level
  double epsilon = 0.001;   ///< LK stops when an iteration moves the point less, pixels
  /// A lost point is moved by the motion of this many of its nearest trusted neighbours
  /// (nearest in the labelled frame; their similarity, a shift with one). The top of the upper
  /// lip is put where the labelled frame has it, moved as the head (forehead, temples, cheeks,
  /// nose) moved since then instead, and the lower lip's bottom the same and as far again as
  /// the chin moved against the head; the points the lips' shape places are nobody's neighbour.
  int neighbours = 4;
};

/// Where the points are in one frame.
struct TrackStep {
  core::FeaturePoints points{};
  /// Bit i (FeaturePoint i) set: point i failed the forward-backward check, or LK lost it, and
  /// was re-estimated from its neighbours' motion and its last good position. The points the
  /// lips' shape places (TrackOptions::lip_shape) have neither this bit nor `refined`'s.
  std::uint32_t reestimated = 0;
  /// Bit i set: point i was refined against the labelled frame, or found again there after it
  /// was lost (then its reestimated bit is clear); see TrackOptions.
  std::uint32_t refined = 0;
};

/// Follows the points frame by frame from a labelled frame, in one direction (forwards, or
/// backwards through frames fed in reverse order). Owns copies of the frames it needs (the
/// labelled one and the last); not thread-safe, one tracker per direction. Every step costs
/// six LK solves of the 17 points and one image pyramid.
class PointTracker {
 public:
  PointTracker(const GrayFrame& labelled, const core::FeaturePoints& labels,
               TrackOptions options = {});
  ~PointTracker();
  PointTracker(PointTracker&&) noexcept;
  PointTracker& operator=(PointTracker&&) noexcept;

  /// The points in `next`, the frame after the last one given (the labelled frame first).
  /// Errors: a frame whose size differs from the labelled frame's (both sizes named), a frame
  /// whose pixels do not fill width x height, an empty labelled frame.
  core::Result<TrackStep> step(const GrayFrame& next);

  /// The points in the last frame given (the labels before the first step).
  const core::FeaturePoints& points() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace talkface::platform::track
