#pragma once
/// \file frame_rotation.hpp
/// Quarter turns of an RGBA picture, for the display matrix a phone writes (MediaDecoder).

#include "talkface/core/image.hpp"

namespace talkface::platform::decode {

/// `image` turned clockwise by `degrees` (0, 90, 180 or 270; any other value is taken modulo a
/// turn and rounded down to a quarter). A quarter turn swaps the width and the height.
core::ImageRgba8 rotate_clockwise(const core::ImageRgba8& image, int degrees);

}  // namespace talkface::platform::decode
