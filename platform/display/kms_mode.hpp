#pragma once
/// \file kms_mode.hpp
/// Mode choice for the KMS display, as pure functions over plain values (no libdrm types), so
/// that every rule is tested on tables of modes without a display.
///
/// The rule, in order (as kmscube's): the user's request `WxH[@Hz]`, else the connector's
/// preferred mode, else the largest (area, then refresh, then progressive over interlaced).
/// A request is parsed into a tagged ModeRequest first (mpv's way), so a malformed string is an
/// error at configuration time, before any device is opened. A well-formed request that the
/// connector does not offer falls back to the automatic rule, and the choice says so: an
/// unattended kiosk shows its face on a monitor other than the one its config was written for,
/// rather than staying black.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "talkface/core/result.hpp"

namespace talkface::platform::display {

/// What the user asked for.
struct ModeRequest {
  enum class Kind : std::uint8_t {
    Automatic,  ///< "" or "auto" or "preferred": the preferred mode, else the largest
    Largest,    ///< "largest": the largest mode, ignoring the preferred flag
    Size,       ///< "WxH" or "WxH@Hz"
  };
  Kind kind = Kind::Automatic;
  int width = 0;                 ///< pixels, for Size
  int height = 0;                ///< pixels, for Size
  std::int64_t refresh_mhz = 0;  ///< millihertz, for Size; 0 = any refresh
  bool operator==(const ModeRequest&) const = default;
};

/// Parses "", "auto", "preferred", "largest", "WxH", "WxH@Hz" (Hz may have decimals: 59.94;
/// 'x' or 'X'; spaces around are ignored). Width and height are 1..16384, Hz in (0, 1000].
/// The error starts with "kms: bad mode request" and quotes the text.
core::Result<ModeRequest> parse_mode_request(std::string_view text);

/// "1280x720@60", "1920x1080@59.94", "auto", "largest": the request as a user would write it.
std::string format_mode_request(const ModeRequest& r);

/// The numbers of a drmModeModeInfo that set its refresh rate.
struct ModeTimings {
  std::uint32_t clock_khz = 0;  ///< pixel clock, kHz
  std::uint32_t htotal = 0;     ///< pixels per line, blanking included
  std::uint32_t vtotal = 0;     ///< lines per frame, blanking included
  std::uint32_t vscan = 0;      ///< times each line is scanned (0 and 1 both mean once)
  bool interlace = false;       ///< two fields per frame: the field rate is what flips follow
  bool doublescan = false;      ///< each line scanned twice
};

/// Vertical refresh in millihertz, from the pixel clock rather than the mode's rounded integer
/// vrefresh (59.94 Hz modes say 60), rounded to nearest. 0 when the timings are degenerate.
std::int64_t refresh_millihertz(const ModeTimings& t);

/// The refresh period in nanoseconds for a refresh in millihertz (0 for 0).
std::int64_t refresh_period_ns(std::int64_t refresh_mhz);

/// One mode of a connector, in the connector's order.
struct ModeEntry {
  int width = 0;                 ///< pixels
  int height = 0;                ///< pixels
  std::int64_t refresh_mhz = 0;  ///< millihertz (refresh_millihertz)
  bool preferred = false;        ///< DRM_MODE_TYPE_PREFERRED
  bool interlaced = false;       ///< DRM_MODE_FLAG_INTERLACE
};

/// "1920x1080@59.94", "1280x720@60", with an "i" after the height when interlaced.
std::string format_mode(const ModeEntry& m);

/// Which rule picked the mode.
enum class ModeRule : std::uint8_t { Requested, Preferred, Largest };

/// "requested" / "preferred" / "largest".
const char* mode_rule_name(ModeRule r);

struct ModeChoice {
  std::size_t index = 0;  ///< into the table given to choose_mode
  ModeRule rule = ModeRule::Preferred;
  bool request_not_offered = false;  ///< a Size request matched nothing; the rule fell back
  bool operator==(const ModeChoice&) const = default;
};

/// Refresh tolerance of a WxH@Hz request: "60" takes a 59.94 Hz mode when there is no 60.00.
inline constexpr std::int64_t kRefreshToleranceMhz = 1000;

/// Chooses a mode from `modes` for `request`. Entries with a zero size or refresh are unusable
/// and never chosen. A Size request takes the modes of that size; with a refresh, the one
/// nearest to it within kRefreshToleranceMhz; without, the preferred one, else the highest
/// refresh, progressive before interlaced. Ties go to the earlier entry. The error (no usable
/// mode) starts with "kms: no usable mode".
core::Result<ModeChoice> choose_mode(std::span<const ModeEntry> modes, const ModeRequest& request);

}  // namespace talkface::platform::display
