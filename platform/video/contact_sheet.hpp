#pragma once
/// \file contact_sheet.hpp
/// ContactSheet: sampled frames shrunk into a grid of tiles, each labelled under it (for
/// example "1.23 s  AA>CM c=0.40"), so that a render can be judged at a glance.

#include <string>
#include <vector>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "video/text_painter.hpp"

namespace talkface::platform::video {

/// Collects tiles one frame at a time (frames need not outlive add()) and composes the sheet.
class ContactSheet {
 public:
  /// Tiles are `tile_width` pixels wide, their height following the frames' aspect ratio;
  /// `columns` tiles a row. Labels are drawn with `painter`, which must outlive the sheet.
  ContactSheet(const TextPainter& painter, int columns, int tile_width);

  /// Shrinks `frame` (area average) into a new tile labelled `label`. All frames of a sheet
  /// have the size of the first; others are refused.
  core::Status add(const core::ImageRgba8& frame, const std::string& label);

  int tile_count() const { return static_cast<int>(tiles_.size()); }

  /// The sheet: dark background, tiles left to right and top to bottom, label centred below
  /// each. An empty sheet gives an error.
  core::Result<core::ImageRgba8> compose() const;

 private:
  struct Tile {
    core::ImageRgba8 image;
    std::string label;
  };
  const TextPainter* painter_;
  int columns_;
  int tile_width_;
  int frame_width_ = 0;
  int frame_height_ = 0;
  std::vector<Tile> tiles_;
};

/// Area-average shrink (or nearest enlarge) of `src` into a new image of w x h.
core::ImageRgba8 resize_area(const core::ImageRgba8& src, int w, int h);

}  // namespace talkface::platform::video
