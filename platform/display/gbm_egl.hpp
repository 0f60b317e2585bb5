#pragma once
/// \file gbm_egl.hpp
/// The GBM/EGL layer of the KMS display (mpv's third layer): a GBM device on the card, a GBM
/// surface of the mode's size, EGL on GBM (EGL_PLATFORM_GBM_KHR) with a config whose native
/// visual is the surface's format, a current GLES2 context, and framebuffers for the
/// surface's buffer objects, made once per bo and cached on it (gbm_bo_set_user_data).
/// Internal to talkface_platform_kms.
///
/// Ownership: every handle is owned and released in reverse order of creation by the
/// destructor, which is safe after a failure at any step. The DRM fd is borrowed and must
/// outlive this object (framebuffers are removed through it when their bos die).
/// Threading: the context is current on the creating thread; use and destroy it there.

#include <EGL/egl.h>
#include <gbm.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "talkface/core/result.hpp"

namespace talkface::platform::display::detail {

/// Candidate scanout formats, in order: XRGB8888 (every KMS driver scans it out), ARGB8888
/// (EGL configs with alpha), RGB565 (16-bit panels).
std::span<const std::uint32_t> candidate_formats();

/// "XRGB8888" for a fourcc.
std::string fourcc_name(std::uint32_t fourcc);

struct GbmEglRequest {
  int fd = -1;  ///< the card, borrowed
  int width = 0, height = 0;
  bool fb_modifiers =
      false;  ///< DRM_CAP_ADDFB2_MODIFIERS: framebuffers may carry explicit modifiers
  /// The primary plane, whose IN_FORMATS give the modifiers to try; 0 (legacy): implicit only.
  std::uint32_t plane_id = 0;
};

class GbmEgl {
 public:
  /// Creates the GBM device, then for each candidate format with a matching EGL config a
  /// GBM surface (with the plane's modifiers, else implicit ones), the EGL window surface and
  /// the GLES2 context, and makes it current. The error lists the steps tried, with
  /// eglGetError names.
  static core::Result<std::unique_ptr<GbmEgl>> create(const GbmEglRequest& request);
  ~GbmEgl();
  GbmEgl(const GbmEgl&) = delete;
  GbmEgl& operator=(const GbmEgl&) = delete;

  /// Makes the context current on this thread.
  core::Status make_current();
  /// eglSwapBuffers, then locks the new front buffer. nullptr on failure (counted by caller).
  gbm_bo* swap_and_lock();
  /// Gives a bo back to the surface once it is no longer scanned out.
  void release(gbm_bo* bo);
  /// The framebuffer of `bo`, made on first use (drmModeAddFB2[WithModifiers]) and removed
  /// when the bo is destroyed. 0 on failure, with the reason in *error.
  std::uint32_t framebuffer(gbm_bo* bo, std::string* error);

  std::uint32_t format() const { return format_; }
  /// "gbm: XRGB8888, 2 plane modifiers; egl: EGL 1.5 (Mesa Project); GL_RENDERER ...".
  const std::string& description() const { return description_; }

 private:
  GbmEgl() = default;
  int fd_ = -1;
  bool fb_modifiers_ = false;
  gbm_device* device_ = nullptr;
  gbm_surface* surface_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface egl_surface_ = EGL_NO_SURFACE;
  std::uint32_t format_ = 0;
  std::string description_;
};

}  // namespace talkface::platform::display::detail
