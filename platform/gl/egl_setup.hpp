#pragma once
/// \file egl_setup.hpp
/// The EGL start-up steps that every GLES2 context here goes through, whatever its display
/// (mpv's egl_helpers.c): a platform display, initialisation, config choice, the GLES2 context,
/// and the names of EGL's errors. HeadlessContext (surfaceless and device platforms) and the
/// KMS display's GBM/EGL layer both use them, so both fail with the same words.
///
/// Errors carry no component prefix: each caller adds its own ("kms: ", the HeadlessContext's
/// list of attempts). A failed EGL call is worded "STEP failed (EGL_BAD_...)", with the name of
/// what eglGetError returned right after it.
///
/// Ownership: nothing here owns a handle. A display that egl_initialize initialised, and a
/// context that egl_create_gles2_context made, belong to the caller, who terminates and destroys
/// them (EGL displays are shared per native display, so only the caller knows when).
/// Threading: EGL's error and bound API are per thread; call from the thread that uses the
/// context.

#include <EGL/egl.h>

#include <string>
#include <string_view>

#include "talkface/core/result.hpp"

namespace talkface::platform::gl {

/// "EGL_BAD_ALLOC" etc. for an eglGetError value; "EGL error 0x…" for a code EGL does not define.
std::string egl_error_name(EGLint error);

/// "STEP failed (EGL_…)", with eglGetError's current error (which the call clears).
std::string egl_failure(std::string_view step);

/// Whether the space-separated extension list `list` (an EGL or GL extension string; nullptr
/// for none) names `name` as a whole word.
bool has_extension(const char* list, std::string_view name);

/// The client extensions (EGL_EXT_client_extensions), or nullptr on an EGL 1.4 without them;
/// the EGL_BAD_DISPLAY that such an EGL sets for the query is cleared.
const char* egl_client_extensions();

/// eglGetPlatformDisplayEXT(platform, native_display). `what` names the platform in the error:
/// "eglGetPlatformDisplayEXT(WHAT) failed (EGL_…)", or "eglGetPlatformDisplayEXT not found".
core::Result<EGLDisplay> egl_platform_display(EGLenum platform, void* native_display,
                                              std::string_view what);

struct EglVersion {
  EGLint major = 0;
  EGLint minor = 0;
};

/// eglInitialize on `display`; `what`, when not empty, names it in the error
/// ("eglInitialize(WHAT) failed (EGL_…)").
/// On success the GL driver is pinned for leak checks (driver_pin.hpp) and the caller owns one
/// initialisation of the display.
core::Result<EglVersion> egl_initialize(EGLDisplay display, std::string_view what);

/// What a config must have: GLES2 rendering, the surface types, colour sizes (at least) and,
/// for GBM, the native visual (the surface's DRM fourcc).
struct EglConfigRequest {
  EGLint surface_type = 0;  ///< EGL_WINDOW_BIT for a window surface; 0: no surface at all
  EGLint color_bits = 8;    ///< red, green and blue, each at least
  EGLint alpha_bits = 0;    ///< at least
  /// When not 0, the config whose EGL_NATIVE_VISUAL_ID equals it: GBM surfaces and configs
  /// must agree on the pixel layout, and eglChooseConfig's order does not put that one first.
  EGLint native_visual = 0;
};

/// The first config eglChooseConfig gives for `request` (with native_visual: the first whose
/// visual matches). Errors: "eglChooseConfig failed (EGL_…)", or "no EGL config for …" saying
/// what was asked.
core::Result<EGLConfig> egl_choose_config(EGLDisplay display, const EglConfigRequest& request);

/// Binds the GLES API and creates a GLES2 context on `config` (EGL_NO_CONFIG_KHR, i.e. nullptr,
/// where the display has EGL_KHR_no_config_context). Not made current: the caller knows the
/// surface.
core::Result<EGLContext> egl_create_gles2_context(EGLDisplay display, EGLConfig config);

/// "EGL 1.5 (Mesa Project), GL_RENDERER llvmpipe (…), OpenGL ES 3.2 Mesa 22.3.6": the display's
/// version and vendor and the GL strings of the context current on this thread, for the one
/// start-up log line.
std::string egl_gl_summary(EGLDisplay display, EglVersion version);

}  // namespace talkface::platform::gl
