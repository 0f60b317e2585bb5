#pragma once
/// \file kms_display.hpp
/// KmsDisplay: full-screen GLES2 output on a DRM/KMS display, no X or Wayland. kmscube's
/// contract: the display run()s, the scene draw()s a frame; page-flip events from the kernel
/// drive the clock, and each draw is told when its frame will be on screen (the predicted
/// flip), which is the time to sample the speech track at.
///
/// Start-up (open): the card (configured, or the first /dev/dri/cardN with a connected
/// connector), DRM master, connector, CRTC, primary plane, mode (choose_mode), atomic
/// modesetting where the driver accepts it (else the legacy API), GBM surface, EGL on GBM, a
/// current GLES2 context. One line says what was chosen. Nothing on screen changes until the
/// first frame of run(), which sets the mode with it.
///
/// Exit: the destructor waits for a pending flip, restores the CRTC as it was found (mode and
/// framebuffer, or off), then releases every handle in reverse order. It is safe after a
/// failure at any step of open. SIGINT and SIGTERM set a flag (handle_signals) that ends
/// run() after the current frame; the restore then happens in the destructor, not in the
/// handler. The previous handlers come back when the display is destroyed.
///
/// Threading: one thread opens, runs and destroys the display; GL objects made while its
/// context is current (the renderer) must be destroyed before it. request_stop() may be
/// called from any thread or signal handler.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "display/frame_timing.hpp"
#include "display/kms_mode.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::display {

/// Which modesetting API to use.
enum class KmsApi : std::uint8_t {
  Automatic,  ///< atomic when the driver accepts DRM_CLIENT_CAP_ATOMIC and the test commit, else
              ///< legacy
  Atomic,     ///< atomic or fail
  Legacy,     ///< drmModeSetCrtc + drmModePageFlip
};

struct KmsOptions {
  std::string device;                ///< "/dev/dri/card1"; empty: discover in dri_dir
  std::string dri_dir = "/dev/dri";  ///< where discovery looks for card* nodes
  std::string connector;             ///< "HDMI-A-1"; empty: the first connected connector
  ModeRequest mode;                  ///< from parse_mode_request; default: preferred, else largest
  KmsApi api = KmsApi::Automatic;
  /// SIGINT/SIGTERM end run() (and so restore the CRTC), through a StopSignalGuard the display
  /// owns; off when the caller holds its own guard (the kiosk), which sets the same flag.
  bool handle_signals = true;
  int flip_timeout_ms = 2000;  ///< a flip event later than this ends run() with an error
  bool log = true;             ///< print the start-up choice (and fallbacks) to stderr
};

/// Counters for logs and tests after run().
struct KmsStats {
  std::uint64_t frames = 0;          ///< frames presented
  std::uint64_t missed_vblanks = 0;  ///< vblanks with no new frame while running
  std::uint64_t swap_failures = 0;   ///< eglSwapBuffers or lock_front_buffer failures
};

namespace detail {
struct KmsState;
}

class KmsDisplay {
 public:
  /// Opens the display (see the file comment). Errors, all starting with "kms:": no DRM device
  /// (with the directory looked in), the path not a DRM/KMS device, no connected connector
  /// (listing connectors and states), no DRM master (who may hold it), no usable mode, and
  /// failures of GBM or EGL with eglGetError's name.
  static core::Result<KmsDisplay> open(const KmsOptions& options);

  KmsDisplay(KmsDisplay&&) noexcept;
  KmsDisplay& operator=(KmsDisplay&&) noexcept;
  ~KmsDisplay();

  /// Called once per frame with framebuffer 0 bound, the viewport set to the whole mode and
  /// the context current. Return false to stop: that frame is not presented.
  using DrawFn = std::function<bool(const FrameTiming&)>;

  /// Draws and presents frames until `draw` returns false, request_stop() is called, a signal
  /// arrives or `max_frames` (0: no limit) frames were presented. The first frame sets the
  /// mode (atomic: a TEST_ONLY commit, then ALLOW_MODESET; on refusal in Automatic mode the
  /// legacy API). Each later frame is a nonblocking page flip; the loop waits for its event
  /// before drawing the next. Errors: modeset refused, flip failed, flip event timeout.
  core::Status run(const DrawFn& draw, std::uint64_t max_frames = 0);

  /// Asks run() to return after the frame in progress. Async-signal-safe.
  static void request_stop();
  /// Whether a stop was requested or SIGINT/SIGTERM arrived. It stays set (so the app knows
  /// to exit, and run() called again returns at once) until clear_stop().
  static bool stop_requested();
  static void clear_stop();

  /// Makes the display's context current on this thread again.
  core::Status make_current();

  int width() const;
  int height() const;
  std::int64_t refresh_mhz() const;
  std::int64_t period_ns() const;
  /// Whether frames go through the atomic API (may turn false at the first frame of run()).
  bool atomic() const;
  /// The start-up line: "kms: /dev/dri/card0 (vkms), connector Virtual-1, mode 1024x768@60
  /// (preferred), atomic, CRTC 37, plane 31; gbm XRGB8888 (...), EGL 1.5 (Mesa Project), ...".
  const std::string& description() const;
  KmsStats stats() const;

 private:
  explicit KmsDisplay(std::unique_ptr<detail::KmsState> state);
  std::unique_ptr<detail::KmsState> state_;
};

}  // namespace talkface::platform::display
