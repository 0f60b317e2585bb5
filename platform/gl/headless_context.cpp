/// \file headless_context.cpp
/// EGL display and context setup for headless GLES2: surfaceless platform first, then the
/// device platform, with every failed step recorded for the one error message.

#include "gl/headless_context.hpp"

#include <EGL/eglext.h>
#include <GLES2/gl2.h>

#include <map>
#include <mutex>
#include <utility>

#include "gl/egl_setup.hpp"

namespace talkface::platform::gl {

namespace {

// EGL hands out one EGLDisplay per (platform, native display), and eglTerminate on it frees
// everything made on it, including other HeadlessContexts' contexts. So displays are counted:
// the last owner terminates.
std::mutex g_display_mutex;
std::map<EGLDisplay, int> g_display_users;

void acquire_display(EGLDisplay d) {
  std::lock_guard lock(g_display_mutex);
  ++g_display_users[d];
}

void release_display(EGLDisplay d) {
  std::lock_guard lock(g_display_mutex);
  auto it = g_display_users.find(d);
  if (it == g_display_users.end()) return;
  if (--it->second == 0) {
    g_display_users.erase(it);
    eglTerminate(d);
  }
}

}  // namespace

namespace detail {

/// Owns the display reference and the context; tears down in reverse order of setup.
struct EglState {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EglPlatform platform = EglPlatform::Surfaceless;
  std::string description;
  std::string gl_extensions;

  EglState() = default;
  EglState(const EglState&) = delete;
  EglState& operator=(const EglState&) = delete;
  ~EglState() {
    if (display == EGL_NO_DISPLAY) return;
    if (eglGetCurrentContext() == context)
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    release_display(display);
  }
};

}  // namespace detail

namespace {

/// Initialises `display` and makes a current GLES2 context on it with no surface. Returns ""
/// on success, else the step that failed and the EGL error.
std::string setup_context(detail::EglState& st, EGLDisplay display) {
  auto version = egl_initialize(display, "");
  if (!version) return version.error().message;
  st.display = display;
  acquire_display(display);
  const char* ext = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(ext, "EGL_KHR_surfaceless_context"))
    return "display lacks EGL_KHR_surfaceless_context (needed to render into an FBO only)";

  EGLConfig config = nullptr;  // EGL_NO_CONFIG_KHR
  if (!has_extension(ext, "EGL_KHR_no_config_context")) {
    auto chosen = egl_choose_config(display, EglConfigRequest{});  // no surface, 8-bit RGB
    if (!chosen) return chosen.error().message;
    config = chosen.value();
  }
  auto context = egl_create_gles2_context(display, config);
  if (!context) return context.error().message;
  st.context = context.value();
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, st.context) != EGL_TRUE)
    return egl_failure("eglMakeCurrent(no surface)");

  const auto* gl_ext = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
  st.gl_extensions = gl_ext ? gl_ext : "";
  st.description = std::string("egl: ") + egl_platform_name(st.platform) + " platform, " +
                   egl_gl_summary(display, version.value());
  return "";
}

std::string try_surfaceless(detail::EglState& st, const char* client_ext) {
  if (!has_extension(client_ext, "EGL_MESA_platform_surfaceless"))
    return "client extensions lack EGL_MESA_platform_surfaceless";
  auto d = egl_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY,
                                "EGL_PLATFORM_SURFACELESS_MESA");
  return d ? setup_context(st, d.value()) : d.error().message;
}

std::string try_devices(std::unique_ptr<detail::EglState>& st, const char* client_ext) {
  if (!has_extension(client_ext, "EGL_EXT_platform_device") ||
      !has_extension(client_ext, "EGL_EXT_device_enumeration"))
    return "client extensions lack EGL_EXT_platform_device / EGL_EXT_device_enumeration";
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (query_devices == nullptr) return "eglQueryDevicesEXT not found";
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (query_devices(16, devices, &count) != EGL_TRUE) return egl_failure("eglQueryDevicesEXT");
  if (count == 0) return "eglQueryDevicesEXT found no device";
  std::string why;
  for (EGLint i = 0; i < count; ++i) {
    st = std::make_unique<detail::EglState>();
    st->platform = EglPlatform::Device;
    auto d = egl_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], "EGL_PLATFORM_DEVICE_EXT");
    std::string r = d ? setup_context(*st, d.value()) : d.error().message;
    if (r.empty()) {
      st->description += " (device " + std::to_string(i) + " of " + std::to_string(count) + ")";
      return "";
    }
    why += (why.empty() ? "" : "; ") + std::string("device ") + std::to_string(i) + ": " + r;
  }
  return why;
}

}  // namespace

const char* egl_platform_name(EglPlatform p) {
  return p == EglPlatform::Surfaceless ? "surfaceless" : "device";
}

core::Result<HeadlessContext> HeadlessContext::create(const HeadlessOptions& options) {
  const char* client_ext = egl_client_extensions();
  std::string tried;
  for (EglPlatform p : options.order) {
    auto st = std::make_unique<detail::EglState>();
    st->platform = p;
    std::string why = p == EglPlatform::Surfaceless ? try_surfaceless(*st, client_ext)
                                                    : try_devices(st, client_ext);
    if (why.empty()) return HeadlessContext(std::move(st));
    tried += std::string("\n  ") + egl_platform_name(p) + " platform: " + why;
  }
  if (options.order.empty()) tried = "\n  (no platform was asked for)";
  return core::Error{
      "talkface::platform::gl::HeadlessContext::create: no headless GLES2 context. Tried:" + tried};
}

HeadlessContext::HeadlessContext(std::unique_ptr<detail::EglState> state)
    : state_(std::move(state)) {}
HeadlessContext::HeadlessContext(HeadlessContext&&) noexcept = default;
HeadlessContext& HeadlessContext::operator=(HeadlessContext&&) noexcept = default;
HeadlessContext::~HeadlessContext() = default;

core::Status HeadlessContext::make_current() {
  if (eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context) != EGL_TRUE)
    return core::Error{"talkface::platform::gl::HeadlessContext::make_current: " +
                       egl_failure("eglMakeCurrent")};
  return {};
}

EglPlatform HeadlessContext::platform() const { return state_->platform; }
const std::string& HeadlessContext::description() const { return state_->description; }
bool HeadlessContext::has_gl_extension(const char* name) const {
  return has_extension(state_->gl_extensions.c_str(), name);
}

}  // namespace talkface::platform::gl
