#pragma once
/// \file frame_size.hpp
/// The `--size WxH` of `render` and `run`: one parser, so both take and refuse the same text
/// with the same words (docs/cli.md).

#include <string_view>

#include "talkface/core/result.hpp"

namespace talkface::app {

/// Output frame size in pixels.
struct FrameSize {
  int width = 0;
  int height = 0;
  bool operator==(const FrameSize&) const = default;
};

/// The largest width or height a frame may have (both renderers and the Y4M writer take it).
inline constexpr int kMaxFrameSide = 8192;

/// Parses "WxH": the width, `x` (or `X`: "1280X720" means what it says), the height, each a
/// whole number of decimal digits from 1 to kMaxFrameSide. No sign, space or other text. The
/// error starts with "--size TEXT: ", says what is wrong and shows the form, e.g.
/// "--size 1280x: height must be a whole number from 1 to 8192 (expected WxH, e.g. 1280x720)".
core::Result<FrameSize> parse_size(std::string_view text);

}  // namespace talkface::app
