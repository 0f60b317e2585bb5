#pragma once
/// \file caption_layout.hpp
/// Word wrapping for captions: UTF-8 text broken into lines no wider than a width, by a measure
/// the caller gives (a font's advance widths). A word wider than the line is broken between
/// code points. Pure; no font or GL.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace talkface::platform::caption {

/// Width in pixels of a UTF-8 string.
using MeasureFn = std::function<int(std::string_view)>;

/// The lines of `text` wrapped to `max_width`. Runs of spaces collapse at line breaks; an empty
/// text gives no lines.
std::vector<std::string> wrap_text(std::string_view text, int max_width, const MeasureFn& measure);

/// Keeps at most `max_lines`: the last ones when `keep_end` (typing: the cursor's end stays in
/// view), else the first ones with "…" ending the last kept line.
std::vector<std::string> limit_lines(std::vector<std::string> lines, std::size_t max_lines,
                                     bool keep_end);

}  // namespace talkface::platform::caption
