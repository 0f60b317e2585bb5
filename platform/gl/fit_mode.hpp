#pragma once
/// \file fit_mode.hpp
/// FitMode: how a face image maps onto a target of another aspect ratio. The renderer's
/// setting, in a header of its own without GL, so the kiosk's config (firmware_app) and the CPU
/// path (platform/render) name the same type rather than mapping copies of it by hand.

#include <cstdint>

namespace talkface::platform::gl {

/// How the face image maps onto the target.
enum class FitMode : std::uint8_t {
  Fit,   ///< whole face visible, centred, background bars where aspect ratios differ
  Fill,  ///< target covered, centred, the face cropped where aspect ratios differ
};

}  // namespace talkface::platform::gl
