/// \file kms_atomic.cpp
/// Atomic property plumbing: lookups by name, the modeset and page-flip commits.

#include "display/kms_atomic.hpp"

#include <xf86drm.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include "display/drm_device.hpp"

namespace talkface::platform::display::detail {

namespace {

struct PropsFree {
  void operator()(drmModeObjectProperties* p) const { drmModeFreeObjectProperties(p); }
};
struct PropFree {
  void operator()(drmModePropertyRes* p) const { drmModeFreeProperty(p); }
};
struct BlobFree {
  void operator()(drmModePropertyBlobRes* p) const { drmModeFreePropertyBlob(p); }
};
struct ReqFree {
  void operator()(drmModeAtomicReq* p) const { drmModeAtomicFree(p); }
};
using ReqPtr = std::unique_ptr<drmModeAtomicReq, ReqFree>;

// Adds object.name = value to `req`; the error names the missing property, since a driver
// without, say, the plane's SRC_W cannot be driven this way at all.
core::Status add(drmModeAtomicReq* req, const PropertyIds& obj, const char* name,
                 std::uint64_t value) {
  const std::uint32_t prop = obj.find(name);
  if (prop == 0) return core::Error{"kms: " + obj.what() + " has no property " + name};
  if (drmModeAtomicAddProperty(req, obj.object_id(), prop, value) < 0)
    return core::Error{"kms: drmModeAtomicAddProperty(" + obj.what() + "." + name +
                       "): " + errno_text(errno)};
  return {};
}

}  // namespace

core::Result<PropertyIds> PropertyIds::load(int fd, std::uint32_t id, std::uint32_t type,
                                            const char* what) {
  PropertyIds p;
  p.object_id_ = id;
  p.what_ = std::string(what) + " " + std::to_string(id);
  std::unique_ptr<drmModeObjectProperties, PropsFree> props(
      drmModeObjectGetProperties(fd, id, type));
  if (!props) return core::Error{"kms: properties of " + p.what_ + ": " + errno_text(errno)};
  for (std::uint32_t i = 0; i < props->count_props; ++i) {
    std::unique_ptr<drmModePropertyRes, PropFree> prop(drmModeGetProperty(fd, props->props[i]));
    if (prop) p.ids_.emplace_back(prop->name, prop->prop_id);
  }
  return p;
}

std::uint32_t PropertyIds::find(std::string_view name) const {
  for (const auto& [n, id] : ids_)
    if (n == name) return id;
  return 0;
}

std::vector<std::uint64_t> plane_modifiers(int fd, std::uint32_t plane_id, std::uint32_t format) {
  std::vector<std::uint64_t> out;
  std::unique_ptr<drmModeObjectProperties, PropsFree> props(
      drmModeObjectGetProperties(fd, plane_id, DRM_MODE_OBJECT_PLANE));
  if (!props) return out;
  std::uint64_t blob_id = 0;
  for (std::uint32_t i = 0; i < props->count_props && blob_id == 0; ++i) {
    std::unique_ptr<drmModePropertyRes, PropFree> prop(drmModeGetProperty(fd, props->props[i]));
    if (prop && std::strcmp(prop->name, "IN_FORMATS") == 0) blob_id = props->prop_values[i];
  }
  if (blob_id == 0) return out;
  std::unique_ptr<drmModePropertyBlobRes, BlobFree> blob(
      drmModeGetPropertyBlob(fd, static_cast<std::uint32_t>(blob_id)));
  if (!blob) return out;
  drmModeFormatModifierIterator iter{};
  while (drmModeFormatModifierBlobIterNext(blob.get(), &iter))
    if (iter.fmt == format) out.push_back(iter.mod);
  return out;
}

core::Result<AtomicOutput> AtomicOutput::create(const DrmCard& card, const DrmOutput& output) {
  AtomicOutput a;
  a.fd_ = card.fd.get();
  a.path_ = card.path;
  auto conn = PropertyIds::load(a.fd_, output.connector_id, DRM_MODE_OBJECT_CONNECTOR, "connector");
  if (!conn) return conn.error();
  auto crtc = PropertyIds::load(a.fd_, output.crtc_id, DRM_MODE_OBJECT_CRTC, "CRTC");
  if (!crtc) return crtc.error();
  auto plane = PropertyIds::load(a.fd_, output.plane_id, DRM_MODE_OBJECT_PLANE, "plane");
  if (!plane) return plane.error();
  a.connector_ = std::move(conn.value());
  a.crtc_ = std::move(crtc.value());
  a.plane_ = std::move(plane.value());
  return a;
}

AtomicOutput::AtomicOutput(AtomicOutput&& o) noexcept
    : fd_(o.fd_),
      path_(std::move(o.path_)),
      connector_(std::move(o.connector_)),
      crtc_(std::move(o.crtc_)),
      plane_(std::move(o.plane_)),
      blob_id_(std::exchange(o.blob_id_, 0)),
      flip_req_(std::exchange(o.flip_req_, nullptr)),
      fb_prop_(o.fb_prop_),
      plane_crtc_prop_(o.plane_crtc_prop_),
      test_refused_(o.test_refused_),
      width_(o.width_),
      height_(o.height_) {}

AtomicOutput& AtomicOutput::operator=(AtomicOutput&& o) noexcept {
  if (this != &o) {
    if (blob_id_ != 0) drmModeDestroyPropertyBlob(fd_, blob_id_);
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    connector_ = std::move(o.connector_);
    crtc_ = std::move(o.crtc_);
    plane_ = std::move(o.plane_);
    blob_id_ = std::exchange(o.blob_id_, 0);
    if (flip_req_ != nullptr) drmModeAtomicFree(flip_req_);
    flip_req_ = std::exchange(o.flip_req_, nullptr);
    fb_prop_ = o.fb_prop_;
    plane_crtc_prop_ = o.plane_crtc_prop_;
    test_refused_ = o.test_refused_;
    width_ = o.width_;
    height_ = o.height_;
  }
  return *this;
}

AtomicOutput::~AtomicOutput() {
  if (blob_id_ != 0) drmModeDestroyPropertyBlob(fd_, blob_id_);
  if (flip_req_ != nullptr) drmModeAtomicFree(flip_req_);
}

core::Status AtomicOutput::modeset(const drmModeModeInfo& mode, std::uint32_t fb_id,
                                   void* user_data) {
  test_refused_ = false;
  if (blob_id_ != 0) {
    drmModeDestroyPropertyBlob(fd_, blob_id_);
    blob_id_ = 0;
  }
  if (drmModeCreatePropertyBlob(fd_, &mode, sizeof mode, &blob_id_) != 0) {
    test_refused_ = true;  // nothing was changed; legacy may still work
    return core::Error{"kms: " + path_ + ": mode blob: " + errno_text(errno)};
  }
  width_ = mode.hdisplay;
  height_ = mode.vdisplay;
  ReqPtr req(drmModeAtomicAlloc());
  if (!req) return core::Error{"kms: drmModeAtomicAlloc failed"};
  const std::uint64_t w = static_cast<std::uint64_t>(width_),
                      h = static_cast<std::uint64_t>(height_);
  for (auto st :
       {add(req.get(), connector_, "CRTC_ID", crtc_.object_id()),
        add(req.get(), crtc_, "MODE_ID", blob_id_), add(req.get(), crtc_, "ACTIVE", 1),
        add(req.get(), plane_, "FB_ID", fb_id),
        add(req.get(), plane_, "CRTC_ID", crtc_.object_id()), add(req.get(), plane_, "SRC_X", 0),
        add(req.get(), plane_, "SRC_Y", 0), add(req.get(), plane_, "SRC_W", w << 16),
        add(req.get(), plane_, "SRC_H", h << 16), add(req.get(), plane_, "CRTC_X", 0),
        add(req.get(), plane_, "CRTC_Y", 0), add(req.get(), plane_, "CRTC_W", w),
        add(req.get(), plane_, "CRTC_H", h)}) {
    if (!st) {
      test_refused_ = true;
      return st;
    }
  }
  // TEST_ONLY may not carry PAGE_FLIP_EVENT (the kernel refuses the pair).
  if (drmModeAtomicCommit(fd_, req.get(), DRM_MODE_ATOMIC_TEST_ONLY | DRM_MODE_ATOMIC_ALLOW_MODESET,
                          nullptr) != 0) {
    test_refused_ = true;
    return core::Error{"kms: " + path_ + ": atomic test commit refused: " + errno_text(errno)};
  }
  if (drmModeAtomicCommit(fd_, req.get(), DRM_MODE_ATOMIC_ALLOW_MODESET | DRM_MODE_PAGE_FLIP_EVENT,
                          user_data) != 0)
    return core::Error{"kms: " + path_ + ": atomic modeset commit: " + errno_text(errno)};
  return {};
}

int AtomicOutput::flip(std::uint32_t fb_id, void* user_data) {
  if (flip_req_ == nullptr) {
    flip_req_ = drmModeAtomicAlloc();
    if (flip_req_ == nullptr) return -ENOMEM;
    fb_prop_ = plane_.find("FB_ID");
    plane_crtc_prop_ = plane_.find("CRTC_ID");
  }
  drmModeAtomicSetCursor(flip_req_, 0);
  if (drmModeAtomicAddProperty(flip_req_, plane_.object_id(), fb_prop_, fb_id) < 0 ||
      drmModeAtomicAddProperty(flip_req_, plane_.object_id(), plane_crtc_prop_, crtc_.object_id()) <
          0)
    return -EINVAL;
  if (drmModeAtomicCommit(fd_, flip_req_, DRM_MODE_ATOMIC_NONBLOCK | DRM_MODE_PAGE_FLIP_EVENT,
                          user_data) != 0)
    return -errno;
  return 0;
}

}  // namespace talkface::platform::display::detail
