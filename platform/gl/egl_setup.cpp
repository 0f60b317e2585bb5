/// \file egl_setup.cpp
/// EGL display, initialisation, config and GLES2 context steps with their error wording.

#include "gl/egl_setup.hpp"

#include <EGL/eglext.h>
#include <GLES2/gl2.h>

#include <cstdio>
#include <vector>

#include "gl/driver_pin.hpp"

namespace talkface::platform::gl {

namespace {

// "eglInitialize" or "eglInitialize(WHAT)".
std::string step(const char* call, std::string_view what) {
  return what.empty() ? std::string(call) : std::string(call) + "(" + std::string(what) + ")";
}

}  // namespace

std::string egl_error_name(EGLint error) {
  switch (error) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    case EGL_BAD_DEVICE_EXT: return "EGL_BAD_DEVICE_EXT";
    default: break;
  }
  // The code itself, so that a driver's private error can still be looked up.
  char buf[32];
  std::snprintf(buf, sizeof buf, "EGL error 0x%04x", static_cast<unsigned>(error));
  return buf;
}

std::string egl_failure(std::string_view step) {
  return std::string(step) + " failed (" + egl_error_name(eglGetError()) + ")";
}

bool has_extension(const char* list, std::string_view name) {
  if (list == nullptr || name.empty()) return false;
  const std::string_view s(list);
  for (std::size_t pos = s.find(name); pos != std::string_view::npos; pos = s.find(name, pos + 1)) {
    const bool start = pos == 0 || s[pos - 1] == ' ';
    const bool end = pos + name.size() == s.size() || s[pos + name.size()] == ' ';
    if (start && end) return true;
  }
  return false;
}

const char* egl_client_extensions() {
  // Client extensions come from EGL_NO_DISPLAY; NULL means EGL 1.4 without
  // EGL_EXT_client_extensions, where no platform display can be asked for.
  const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (ext == nullptr) eglGetError();  // clear EGL_BAD_DISPLAY from the query
  return ext;
}

core::Result<EGLDisplay> egl_platform_display(EGLenum platform, void* native_display,
                                              std::string_view what) {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr) return core::Error{"eglGetPlatformDisplayEXT not found"};
  EGLDisplay d = get_display(platform, native_display, nullptr);
  if (d == EGL_NO_DISPLAY) return core::Error{egl_failure(step("eglGetPlatformDisplayEXT", what))};
  return d;
}

core::Result<EglVersion> egl_initialize(EGLDisplay display, std::string_view what) {
  EglVersion v;
  if (eglInitialize(display, &v.major, &v.minor) != EGL_TRUE)
    return core::Error{egl_failure(step("eglInitialize", what))};
  pin_gl_driver_for_leak_checks();
  return v;
}

core::Result<EGLConfig> egl_choose_config(EGLDisplay display, const EglConfigRequest& r) {
  const EGLint want[] = {
      EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT, EGL_SURFACE_TYPE, r.surface_type, EGL_RED_SIZE,
      r.color_bits,        EGL_GREEN_SIZE,     r.color_bits,     EGL_BLUE_SIZE,  r.color_bits,
      EGL_ALPHA_SIZE,      r.alpha_bits,       EGL_NONE};
  const auto none = [&] {
    char visual[48] = "";
    if (r.native_visual != 0)
      std::snprintf(visual, sizeof visual, " with native visual 0x%08x",
                    static_cast<unsigned>(r.native_visual));
    return core::Error{
        std::string("no EGL config for GLES2 ") +
        (r.surface_type == EGL_WINDOW_BIT ? "on a window surface"
         : r.surface_type == 0            ? "without a surface"
                                          : "on the asked surface types") +
        ", " + std::to_string(r.color_bits) + "-bit RGB" +
        (r.alpha_bits > 0 ? " and " + std::to_string(r.alpha_bits) + "-bit alpha" : std::string()) +
        visual};
  };
  EGLint n = 0;
  if (eglChooseConfig(display, want, nullptr, 0, &n) != EGL_TRUE)
    return core::Error{egl_failure("eglChooseConfig")};
  if (n <= 0) return none();
  std::vector<EGLConfig> configs(static_cast<std::size_t>(n));
  if (eglChooseConfig(display, want, configs.data(), n, &n) != EGL_TRUE)
    return core::Error{egl_failure("eglChooseConfig")};
  configs.resize(static_cast<std::size_t>(n));
  for (EGLConfig c : configs) {
    EGLint visual = 0;
    if (r.native_visual == 0 ||
        (eglGetConfigAttrib(display, c, EGL_NATIVE_VISUAL_ID, &visual) == EGL_TRUE &&
         visual == r.native_visual))
      return c;
  }
  return none();
}

core::Result<EGLContext> egl_create_gles2_context(EGLDisplay display, EGLConfig config) {
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE)
    return core::Error{egl_failure("eglBindAPI(EGL_OPENGL_ES_API)")};
  const EGLint attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
  EGLContext c = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
  if (c == EGL_NO_CONTEXT) return core::Error{egl_failure("eglCreateContext(GLES2)")};
  return c;
}

std::string egl_gl_summary(EGLDisplay display, EglVersion version) {
  const auto gl_string = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s ? s : "?");
  };
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  return "EGL " + std::to_string(version.major) + "." + std::to_string(version.minor) + " (" +
         (vendor ? vendor : "?") + "), GL_RENDERER " + gl_string(GL_RENDERER) + ", " +
         gl_string(GL_VERSION);
}

}  // namespace talkface::platform::gl
