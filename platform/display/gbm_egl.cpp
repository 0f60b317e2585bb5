/// \file gbm_egl.cpp
/// GBM device and surface, EGL on GBM, GLES2 context, framebuffers cached per buffer object.

#include "display/gbm_egl.hpp"

#include <EGL/eglext.h>
#include <drm_fourcc.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <cerrno>
#include <cstring>

#include "display/kms_atomic.hpp"
#include "gl/egl_setup.hpp"

namespace talkface::platform::display::detail {

namespace {

constexpr std::uint32_t kFormats[] = {DRM_FORMAT_XRGB8888, DRM_FORMAT_ARGB8888, DRM_FORMAT_RGB565};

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

  const char* client_ext = gl::egl_client_extensions();
  std::string why_not_platform;
  if (gl::has_extension(client_ext, "EGL_KHR_platform_gbm") ||
      gl::has_extension(client_ext, "EGL_MESA_platform_gbm")) {
    auto d = gl::egl_platform_display(EGL_PLATFORM_GBM_KHR, g->device_, "EGL_PLATFORM_GBM_KHR");
    if (d)
      g->display_ = d.value();
    else
      why_not_platform = d.error().message + "; ";
  }
  // EGL without client extensions (old drivers) still takes a gbm_device as its native display.
  if (g->display_ == EGL_NO_DISPLAY)
    g->display_ = eglGetDisplay(reinterpret_cast<EGLNativeDisplayType>(g->device_));
  if (g->display_ == EGL_NO_DISPLAY)
    return core::Error{"kms: " + why_not_platform + gl::egl_failure("eglGetDisplay(gbm_device)")};
  auto version = gl::egl_initialize(g->display_, "GBM display");
  if (!version) {
    g->display_ = EGL_NO_DISPLAY;  // not initialised: nothing to terminate
    return core::Error{"kms: " + version.error().message};
  }

  std::string tried;  // "XRGB8888: no EGL config; ARGB8888: gbm_surface_create: ..."
  for (const std::uint32_t format : kFormats) {
    if (!tried.empty()) tried += "; ";
    tried += fourcc_name(format) + ": ";
    gl::EglConfigRequest want;
    want.surface_type = EGL_WINDOW_BIT;
    want.color_bits = format == DRM_FORMAT_RGB565 ? 5 : 8;
    want.alpha_bits = format == DRM_FORMAT_ARGB8888 ? 8 : 0;
    want.native_visual = static_cast<EGLint>(format);
    auto config = gl::egl_choose_config(g->display_, want);
    if (!config) {
      tried += config.error().message;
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
    g->egl_surface_ =
        eglCreatePlatformWindowSurface(g->display_, config.value(), g->surface_, nullptr);
    if (g->egl_surface_ == EGL_NO_SURFACE)
      g->egl_surface_ = eglCreateWindowSurface(
          g->display_, config.value(), reinterpret_cast<EGLNativeWindowType>(g->surface_), nullptr);
    if (g->egl_surface_ == EGL_NO_SURFACE) {
      tried += gl::egl_failure("eglCreateWindowSurface");
      gbm_surface_destroy(g->surface_);
      g->surface_ = nullptr;
      continue;
    }
    auto context = gl::egl_create_gles2_context(g->display_, config.value());
    if (!context) return core::Error{"kms: " + context.error().message};
    g->context_ = context.value();
    if (eglMakeCurrent(g->display_, g->egl_surface_, g->egl_surface_, g->context_) != EGL_TRUE)
      return core::Error{"kms: " + gl::egl_failure("eglMakeCurrent(GBM surface)")};
    g->format_ = format;
    g->description_ = "gbm " + fourcc_name(format) + " (" + how + "), " +
                      gl::egl_gl_summary(g->display_, version.value());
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
    return core::Error{"kms: " + gl::egl_failure("eglMakeCurrent(GBM surface)")};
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
