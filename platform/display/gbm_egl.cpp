/// \file gbm_egl.cpp
/// GBM device and surface, EGL on GBM, GLES2 context, framebuffers cached per buffer object.

#include "display/gbm_egl.hpp"

#include <EGL/eglext.h>
#include <GLES2/gl2.h>
#include <drm_fourcc.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <cerrno>
#include <cstring>
#include <string_view>

#include "display/kms_atomic.hpp"
#include "gl/driver_pin.hpp"
#include "gl/headless_context.hpp"  // egl_error_name

namespace talkface::platform::display::detail {

namespace {

constexpr std::uint32_t kFormats[] = {DRM_FORMAT_XRGB8888, DRM_FORMAT_ARGB8888, DRM_FORMAT_RGB565};

bool has_word(const char* list, std::string_view word) {
  if (list == nullptr) return false;
  const std::string_view s(list);
  for (std::size_t pos = s.find(word); pos != std::string_view::npos; pos = s.find(word, pos + 1)) {
    const bool start = pos == 0 || s[pos - 1] == ' ';
    const bool end = pos + word.size() == s.size() || s[pos + word.size()] == ' ';
    if (start && end) return true;
  }
  return false;
}

std::string egl_failure(const char* step) {
  return std::string(step) + " failed (" + gl::egl_error_name(eglGetError()) + ")";
}

// The config whose native visual is `format`: GBM surfaces and EGL configs must agree on the
// pixel layout, and eglChooseConfig's order does not put the matching one first.
EGLConfig config_for(EGLDisplay d, std::uint32_t format) {
  const EGLint alpha = format == DRM_FORMAT_ARGB8888 ? 8 : 0;
  const EGLint bits = format == DRM_FORMAT_RGB565 ? 5 : 8;
  const EGLint want[] = {EGL_SURFACE_TYPE, EGL_WINDOW_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_ES2_BIT,
                         EGL_RED_SIZE,     bits,           EGL_GREEN_SIZE,      bits,
                         EGL_BLUE_SIZE,    bits,           EGL_ALPHA_SIZE,      alpha,
                         EGL_NONE};
  EGLint n = 0;
  if (eglChooseConfig(d, want, nullptr, 0, &n) != EGL_TRUE || n <= 0) return nullptr;
  std::vector<EGLConfig> configs(static_cast<std::size_t>(n));
  if (eglChooseConfig(d, want, configs.data(), n, &n) != EGL_TRUE) return nullptr;
  for (EGLint i = 0; i < n; ++i) {
    EGLint visual = 0;
    if (eglGetConfigAttrib(d, configs[static_cast<std::size_t>(i)], EGL_NATIVE_VISUAL_ID,
                           &visual) == EGL_TRUE &&
        static_cast<std::uint32_t>(visual) == format)
      return configs[static_cast<std::size_t>(i)];
  }
  return nullptr;
}

// What gbm_bo_set_user_data keeps per bo: the framebuffer, removed when the bo is destroyed.
struct FbData {
  int fd;
  std::uint32_t fb_id;
};

void destroy_fb(gbm_bo* /*bo*/, void* data) {
  auto* fb = static_cast<FbData*>(data);
  if (fb->fb_id != 0) drmModeRmFB(fb->fd, fb->fb_id);
  delete fb;
}

}  // namespace

std::span<const std::uint32_t> candidate_formats() { return kFormats; }

std::string fourcc_name(std::uint32_t f) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((f >> (8 * i)) & 0xff);
    if (c != ' ') s += c;
  }
  // DRM spells XRGB8888 as 'XR24'; say the name people know.
  if (f == DRM_FORMAT_XRGB8888) return "XRGB8888";
  if (f == DRM_FORMAT_ARGB8888) return "ARGB8888";
  if (f == DRM_FORMAT_RGB565) return "RGB565";
  return s;
}

core::Result<std::unique_ptr<GbmEgl>> GbmEgl::create(const GbmEglRequest& req) {
  std::unique_ptr<GbmEgl> g(new GbmEgl());
  g->fd_ = req.fd;
  g->fb_modifiers_ = req.fb_modifiers;
  g->device_ = gbm_create_device(req.fd);
  if (g->device_ == nullptr)
    return core::Error{"kms: gbm_create_device: " + std::string(std::strerror(errno))};

  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (has_word(client_ext, "EGL_KHR_platform_gbm") ||
      has_word(client_ext, "EGL_MESA_platform_gbm")) {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_display != nullptr)
      g->display_ = get_display(EGL_PLATFORM_GBM_KHR, g->device_, nullptr);
  }
  // EGL without client extensions (old drivers) still takes a gbm_device as its native display.
  if (g->display_ == EGL_NO_DISPLAY)
    g->display_ = eglGetDisplay(reinterpret_cast<EGLNativeDisplayType>(g->device_));
  if (g->display_ == EGL_NO_DISPLAY)
    return core::Error{"kms: " + egl_failure("eglGetPlatformDisplay(GBM)")};
  EGLint major = 0, minor = 0;
  if (eglInitialize(g->display_, &major, &minor) != EGL_TRUE) {
    g->display_ = EGL_NO_DISPLAY;  // not initialised: nothing to terminate
    return core::Error{"kms: " + egl_failure("eglInitialize(GBM display)")};
  }
  gl::pin_gl_driver_for_leak_checks();
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE)
    return core::Error{"kms: " + egl_failure("eglBindAPI")};

  std::string tried;  // "XRGB8888: no EGL config; ARGB8888: gbm_surface_create: ..."
  for (const std::uint32_t format : kFormats) {
    if (!tried.empty()) tried += "; ";
    tried += fourcc_name(format) + ": ";
    EGLConfig config = config_for(g->display_, format);
    if (config == nullptr) {
      tried += "no EGL config with that native visual";
      continue;
    }
    if (!gbm_device_is_format_supported(g->device_, format,
                                        GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING)) {
      tried += "GBM cannot scan it out";
      continue;
    }
    // Explicit modifiers from the plane when the kernel takes them on framebuffers (tiled or
    // compressed layouts are faster to scan out), else the driver's implicit choice.
    std::string how;
    std::vector<std::uint64_t> mods;
    if (req.plane_id != 0 && req.fb_modifiers) mods = plane_modifiers(req.fd, req.plane_id, format);
    // A plane that scans out linear buffers only (vkms, simple display controllers) gains
    // nothing from an explicit list, and Mesa's software GBM refuses one with a warning.
    if (mods.size() == 1 && mods[0] == DRM_FORMAT_MOD_LINEAR) mods.clear();
    if (!mods.empty()) {
      g->surface_ = gbm_surface_create_with_modifiers(
          g->device_, static_cast<std::uint32_t>(req.width), static_cast<std::uint32_t>(req.height),
          format, mods.data(), static_cast<unsigned>(mods.size()));
      how = std::to_string(mods.size()) + " plane modifier(s)";
      if (g->surface_ == nullptr)
        tried += "with modifiers: " + std::string(std::strerror(errno)) + ", ";
    }
    if (g->surface_ == nullptr) {
      g->surface_ = gbm_surface_create(g->device_, static_cast<std::uint32_t>(req.width),
                                       static_cast<std::uint32_t>(req.height), format,
                                       GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
      how = "implicit modifier";
    }
    if (g->surface_ == nullptr) {
      tried += "gbm_surface_create: " + std::string(std::strerror(errno));
      continue;
    }
    g->egl_surface_ = eglCreatePlatformWindowSurface(g->display_, config, g->surface_, nullptr);
    if (g->egl_surface_ == EGL_NO_SURFACE)
      g->egl_surface_ = eglCreateWindowSurface(
          g->display_, config, reinterpret_cast<EGLNativeWindowType>(g->surface_), nullptr);
    if (g->egl_surface_ == EGL_NO_SURFACE) {
      tried += egl_failure("eglCreateWindowSurface");
      gbm_surface_destroy(g->surface_);
      g->surface_ = nullptr;
      continue;
    }
    const EGLint attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
    g->context_ = eglCreateContext(g->display_, config, EGL_NO_CONTEXT, attribs);
    if (g->context_ == EGL_NO_CONTEXT)
      return core::Error{"kms: " + egl_failure("eglCreateContext(GLES2)")};
    if (eglMakeCurrent(g->display_, g->egl_surface_, g->egl_surface_, g->context_) != EGL_TRUE)
      return core::Error{"kms: " + egl_failure("eglMakeCurrent(GBM surface)")};
    g->format_ = format;
    const auto gl_string = [](GLenum name) {
      const auto* s = reinterpret_cast<const char*>(glGetString(name));
      return std::string(s ? s : "?");
    };
    const char* vendor = eglQueryString(g->display_, EGL_VENDOR);
    g->description_ = "gbm " + fourcc_name(format) + " (" + how + "), EGL " +
                      std::to_string(major) + "." + std::to_string(minor) + " (" +
                      (vendor ? vendor : "?") + "), " + gl_string(GL_RENDERER) + ", " +
                      gl_string(GL_VERSION);
    return g;
  }
  return core::Error{"kms: no scanout format works with EGL on GBM (" + tried + ")"};
}

GbmEgl::~GbmEgl() {
  // Reverse order of creation. Destroying the GBM surface destroys its bos, whose user-data
  // callbacks remove the framebuffers through fd_ (still open: the caller owns it).
  if (display_ != EGL_NO_DISPLAY) {
    if (context_ != EGL_NO_CONTEXT && eglGetCurrentContext() == context_)
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    if (egl_surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, egl_surface_);
    eglTerminate(display_);
  }
  if (surface_ != nullptr) gbm_surface_destroy(surface_);
  if (device_ != nullptr) gbm_device_destroy(device_);
}

core::Status GbmEgl::make_current() {
  if (eglMakeCurrent(display_, egl_surface_, egl_surface_, context_) != EGL_TRUE)
    return core::Error{"kms: " + egl_failure("eglMakeCurrent(GBM surface)")};
  return {};
}

gbm_bo* GbmEgl::swap_and_lock() {
  if (eglSwapBuffers(display_, egl_surface_) != EGL_TRUE) return nullptr;
  return gbm_surface_lock_front_buffer(surface_);
}

void GbmEgl::release(gbm_bo* bo) {
  if (bo != nullptr) gbm_surface_release_buffer(surface_, bo);
}

std::uint32_t GbmEgl::framebuffer(gbm_bo* bo, std::string* error) {
  if (auto* fb = static_cast<FbData*>(gbm_bo_get_user_data(bo))) return fb->fb_id;
  const std::uint32_t w = gbm_bo_get_width(bo), h = gbm_bo_get_height(bo);
  const std::uint32_t format = gbm_bo_get_format(bo);
  const std::uint64_t modifier = gbm_bo_get_modifier(bo);
  std::uint32_t handles[4] = {}, strides[4] = {}, offsets[4] = {};
  std::uint64_t modifiers[4] = {};
  const int planes = gbm_bo_get_plane_count(bo);
  for (int i = 0; i < planes && i < 4; ++i) {
    handles[i] = gbm_bo_get_handle_for_plane(bo, i).u32;
    strides[i] = gbm_bo_get_stride_for_plane(bo, i);
    offsets[i] = gbm_bo_get_offset(bo, i);
    modifiers[i] = modifier;
  }
  std::uint32_t fb_id = 0;
  int rc = -1;
  // Explicit modifiers need the kernel's consent; an invalid modifier means "implicit".
  if (fb_modifiers_ && modifier != DRM_FORMAT_MOD_INVALID)
    rc = drmModeAddFB2WithModifiers(fd_, w, h, format, handles, strides, offsets, modifiers, &fb_id,
                                    DRM_MODE_FB_MODIFIERS);
  if (rc != 0) {
    if (modifier != DRM_FORMAT_MOD_INVALID && modifier != DRM_FORMAT_MOD_LINEAR && !fb_modifiers_) {
      if (error != nullptr)
        *error = "kms: buffer has modifier " + std::to_string(modifier) +
                 " but the driver takes no framebuffer modifiers";
      return 0;
    }
    rc = drmModeAddFB2(fd_, w, h, format, handles, strides, offsets, &fb_id, 0);
  }
  if (rc != 0) {
    if (error != nullptr)
      *error = "kms: drmModeAddFB2(" + fourcc_name(format) + "): " + std::strerror(errno);
    return 0;
  }
  gbm_bo_set_user_data(bo, new FbData{fd_, fb_id}, destroy_fb);
  return fb_id;
}

}  // namespace talkface::platform::display::detail
