/// \file headless_context.cpp
/// EGL display and context setup for headless GLES2: surfaceless platform first, then the
/// device platform, with every failed step recorded for the one error message.

#include "gl/headless_context.hpp"

#include "gl/driver_pin.hpp"

#include <EGL/eglext.h>
#include <GLES2/gl2.h>

#include <cstring>
#include <map>
#include <mutex>
#include <string_view>
#include <utility>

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

bool has_word(const char* list, std::string_view word) {
  if (list == nullptr) return false;
  std::string_view s(list);
  std::size_t pos = 0;
  while ((pos = s.find(word, pos)) != std::string_view::npos) {
    const bool start = pos == 0 || s[pos - 1] == ' ';
    const bool end = pos + word.size() == s.size() || s[pos + word.size()] == ' ';
    if (start && end) return true;
    pos += word.size();
  }
  return false;
}

std::string egl_failure(const char* step) {
  return std::string(step) + " failed (" + egl_error_name(eglGetError()) + ")";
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
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) return egl_failure("eglInitialize");
  pin_gl_driver_for_leak_checks();
  st.display = display;
  acquire_display(display);
  const char* ext = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_word(ext, "EGL_KHR_surfaceless_context"))
    return "display lacks EGL_KHR_surfaceless_context (needed to render into an FBO only)";
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE)
    return egl_failure("eglBindAPI(EGL_OPENGL_ES_API)");

  EGLConfig config = nullptr;  // EGL_NO_CONFIG_KHR
  if (!has_word(ext, "EGL_KHR_no_config_context")) {
    const EGLint want[] = {EGL_RENDERABLE_TYPE,
                           EGL_OPENGL_ES2_BIT,
                           EGL_SURFACE_TYPE,
                           0,
                           EGL_RED_SIZE,
                           8,
                           EGL_GREEN_SIZE,
                           8,
                           EGL_BLUE_SIZE,
                           8,
                           EGL_NONE};
    EGLint n = 0;
    if (eglChooseConfig(display, want, &config, 1, &n) != EGL_TRUE)
      return egl_failure("eglChooseConfig");
    if (n < 1) return "eglChooseConfig: no GLES2 config without surface";
  }
  const EGLint attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
  st.context = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
  if (st.context == EGL_NO_CONTEXT) return egl_failure("eglCreateContext(GLES2)");
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, st.context) != EGL_TRUE)
    return egl_failure("eglMakeCurrent(no surface)");

  const auto gl_string = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s ? s : "?");
  };
  st.gl_extensions = gl_string(GL_EXTENSIONS);
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  st.description = std::string("egl: ") + egl_platform_name(st.platform) + " platform, EGL " +
                   std::to_string(major) + "." + std::to_string(minor) + " (" +
                   (vendor ? vendor : "?") + "), GL_RENDERER " + gl_string(GL_RENDERER) + ", " +
                   gl_string(GL_VERSION);
  return "";
}

using GetPlatformDisplay = PFNEGLGETPLATFORMDISPLAYEXTPROC;

std::string try_surfaceless(detail::EglState& st, const char* client_ext) {
  if (!has_word(client_ext, "EGL_MESA_platform_surfaceless"))
    return "client extensions lack EGL_MESA_platform_surfaceless";
  auto get_display =
      reinterpret_cast<GetPlatformDisplay>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr) return "eglGetPlatformDisplayEXT not found";
  EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY)
    return egl_failure("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  return setup_context(st, d);
}

std::string try_devices(std::unique_ptr<detail::EglState>& st, const char* client_ext) {
  if (!has_word(client_ext, "EGL_EXT_platform_device") ||
      !has_word(client_ext, "EGL_EXT_device_enumeration"))
    return "client extensions lack EGL_EXT_platform_device / EGL_EXT_device_enumeration";
  auto get_display =
      reinterpret_cast<GetPlatformDisplay>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (get_display == nullptr || query_devices == nullptr) return "eglQueryDevicesEXT not found";
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (query_devices(16, devices, &count) != EGL_TRUE) return egl_failure("eglQueryDevicesEXT");
  if (count == 0) return "eglQueryDevicesEXT found no device";
  std::string why;
  for (EGLint i = 0; i < count; ++i) {
    st = std::make_unique<detail::EglState>();
    st->platform = EglPlatform::Device;
    EGLDisplay d = get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    std::string r = d == EGL_NO_DISPLAY
                        ? egl_failure("eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT)")
                        : setup_context(*st, d);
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

const char* egl_error_name(EGLint error) {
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
    default: return "EGL error (unknown code)";
  }
}

core::Result<HeadlessContext> HeadlessContext::create(const HeadlessOptions& options) {
  // Client extensions come from EGL_NO_DISPLAY; NULL means EGL 1.4 without
  // EGL_EXT_client_extensions, where no platform display can be asked for.
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_ext == nullptr) eglGetError();  // clear EGL_BAD_DISPLAY from the query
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
  return has_word(state_->gl_extensions.c_str(), name);
}

}  // namespace talkface::platform::gl
