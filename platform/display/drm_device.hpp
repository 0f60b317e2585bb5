#pragma once
/// \file drm_device.hpp
/// The DRM layer of the KMS display (mpv's first layer): opening a card, finding the card with
/// a connected connector, and choosing the connector, CRTC and primary plane. Internal to
/// talkface_platform_kms (it includes libdrm headers; kms_display.hpp does not).
///
/// Every failure is a core::Error whose message starts with "kms:" and names the device path.

#include <xf86drmMode.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "display/kms_mode.hpp"
#include "io/unique_fd.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::display::detail {

using platform::UniqueFd;

/// An open KMS-capable card.
struct DrmCard {
  UniqueFd fd;
  std::string path;     ///< "/dev/dri/card0"
  std::string driver;   ///< the kernel driver's name: "vc4", "vkms", "i915"
  bool atomic = false;  ///< DRM_CLIENT_CAP_ATOMIC was accepted
  bool monotonic_timestamps =
      true;                   ///< DRM_CAP_TIMESTAMP_MONOTONIC: event times are CLOCK_MONOTONIC
  bool fb_modifiers = false;  ///< DRM_CAP_ADDFB2_MODIFIERS
};

/// The chosen output path: connector -> encoder -> CRTC -> primary plane.
struct DrmOutput {
  std::uint32_t connector_id = 0;
  std::string connector_name;  ///< "HDMI-A-1", "Virtual-1"
  std::uint32_t encoder_id = 0;
  std::uint32_t crtc_id = 0;
  std::uint32_t crtc_index = 0;  ///< position in the card's CRTC list (for possible_crtcs masks)
  std::uint32_t plane_id = 0;    ///< primary plane; 0 when not looked up (legacy)
  std::vector<drmModeModeInfo> modes;  ///< the connector's modes, in its order
  std::vector<ModeEntry> entries;      ///< the same modes for choose_mode
};

/// "HDMI-A-1" for a connector.
std::string connector_name(const drmModeConnector& c);

/// The ModeEntry for a DRM mode (refresh from the pixel clock).
ModeEntry mode_entry(const drmModeModeInfo& m);

/// Opens `path` read-write, checks that it is a DRM device with KMS resources and reads its
/// capabilities; with `want_atomic`, asks for atomic modesetting (refusal is not an error:
/// DrmCard::atomic says false). Errors: "kms: PATH: cannot open: ...", "kms: PATH: not a DRM
/// device (...)", "kms: PATH: DRM device without KMS (a render-only GPU?)".
core::Result<DrmCard> open_card(const std::string& path, bool want_atomic);

/// The card device nodes ("DIR/card0", "DIR/card1", ...) of `dir`, in number order. Errors
/// when the directory does not exist or holds no card: "kms: no DRM device: ...".
core::Result<std::vector<std::string>> list_cards(const std::string& dir);

/// The connector called `name` (any state), or with an empty name the first connected
/// connector that lists modes; then its CRTC: the one it drives now if any (no flicker, and it
/// is the one whose state is restored on exit), else the first its encoders can reach.
/// Errors: "kms: PATH: no connected connector (HDMI-A-1 disconnected, ...)", "kms: PATH: no
/// connector NAME (there are: ...)", "kms: PATH: no CRTC for connector NAME".
core::Result<DrmOutput> find_output(const DrmCard& card, const std::string& name);

/// The primary plane that can feed the output's CRTC (atomic only; needs universal planes,
/// which the atomic cap implies). Sets out.plane_id.
core::Status find_primary_plane(const DrmCard& card, DrmOutput& out);

/// Makes sure the process is DRM master on the card (the first opener is, unless a
/// compositor, X or another kiosk holds the display). The error says who to look for.
core::Status ensure_master(const DrmCard& card);

/// strerror(errno) of the moment, for messages.
std::string errno_text(int err);

}  // namespace talkface::platform::display::detail
