#pragma once
/// \file kms_atomic.hpp
/// The atomic-commit layer of the KMS display (mpv's second layer): properties looked up by
/// name once, a mode blob, and the two commits the display makes: the modeset (tested with
/// TEST_ONLY first, then committed with ALLOW_MODESET) and the nonblocking page flip. Both ask
/// for a page-flip event, whose kernel timestamp drives the display clock. Internal to
/// talkface_platform_kms.

#include <xf86drmMode.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "talkface/core/result.hpp"

namespace talkface::platform::display::detail {

struct DrmCard;
struct DrmOutput;

/// The property ids of one KMS object, by name.
class PropertyIds {
 public:
  /// Reads the properties of object `id` of `type` (DRM_MODE_OBJECT_CONNECTOR, _CRTC, _PLANE).
  static core::Result<PropertyIds> load(int fd, std::uint32_t id, std::uint32_t type,
                                        const char* what);
  /// The id of property `name`, 0 when the object has none.
  std::uint32_t find(std::string_view name) const;
  std::uint32_t object_id() const { return object_id_; }
  const std::string& what() const { return what_; }

 private:
  std::uint32_t object_id_ = 0;
  std::string what_;  ///< "connector 42", for messages
  std::vector<std::pair<std::string, std::uint32_t>> ids_;
};

/// The modifiers the plane's IN_FORMATS blob lists for `format` (fourcc), in its order;
/// empty when the plane has no IN_FORMATS (the driver takes implicit modifiers only).
std::vector<std::uint64_t> plane_modifiers(int fd, std::uint32_t plane_id, std::uint32_t format);

/// Atomic modesetting on one output: connector, CRTC and primary plane. Owns the mode blob.
/// Move-only; needs the card's fd open for its whole life (destroys the blob through it).
class AtomicOutput {
 public:
  static core::Result<AtomicOutput> create(const DrmCard& card, const DrmOutput& output);
  AtomicOutput(AtomicOutput&& o) noexcept;
  AtomicOutput& operator=(AtomicOutput&& o) noexcept;
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  /// Sets `mode` on the CRTC with framebuffer `fb_id` (of the mode's size) on the primary
  /// plane: a TEST_ONLY commit first, so a refusal leaves the screen untouched and the caller
  /// can fall back to the legacy API; then a blocking ALLOW_MODESET commit that sends a
  /// page-flip event with `user_data`. The error names the commit that failed and errno.
  core::Status modeset(const drmModeModeInfo& mode, std::uint32_t fb_id, void* user_data);
  /// Whether the TEST_ONLY commit of the last modeset() was what failed.
  bool test_refused() const { return test_refused_; }

  /// Queues `fb_id` for the next vblank (NONBLOCK | PAGE_FLIP_EVENT). Returns 0 or -errno.
  /// Reuses one request, so this code allocates nothing per frame (libdrm's commit itself
  /// makes a few small allocations).
  int flip(std::uint32_t fb_id, void* user_data);

 private:
  AtomicOutput() = default;
  int fd_ = -1;
  std::string path_;
  PropertyIds connector_, crtc_, plane_;
  std::uint32_t blob_id_ = 0;
  drmModeAtomicReq* flip_req_ = nullptr;  ///< owned, reset and refilled every flip
  std::uint32_t fb_prop_ = 0, plane_crtc_prop_ = 0;
  bool test_refused_ = false;
  int width_ = 0, height_ = 0;
};

}  // namespace talkface::platform::display::detail
