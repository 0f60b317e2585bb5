#pragma once
/// \file pass_mode.hpp
/// PassMode: whether a frame of several keys may be drawn in one pass (docs/rendering.md, "One
/// pass per frame"). The renderer's setting, in a header of its own without GL, as FitMode is,
/// so that the kiosk's config and the command lines name the same type.

#include <cstdint>
#include <optional>
#include <string_view>

namespace talkface::platform::gl {

enum class PassMode : std::uint8_t {
  Auto,   ///< one pass when the frame's weighted spread is within the one-pass bound
  Exact,  ///< always one pass per key: the paper's equation as the CPU reference draws it
};

/// The default bound on a frame's weighted spread (core::PassSpread::weighted_px, pixels) under
/// which it is drawn in one pass, chosen by the PSNR table in docs/rendering.md. A pair of keys
/// whose spread is within twice this is drawn in one pass at every c.
inline constexpr float kOnePassBoundPx = 3.5f;

/// "auto" or "exact"; nothing for anything else.
inline std::optional<PassMode> parse_pass_mode(std::string_view s) {
  if (s == "auto") return PassMode::Auto;
  if (s == "exact") return PassMode::Exact;
  return std::nullopt;
}

}  // namespace talkface::platform::gl
