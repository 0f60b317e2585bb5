/// \file drm_device.cpp
/// Opening DRM cards, finding a connected connector and the CRTC and plane to drive it.

#include "display/drm_device.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xf86drm.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

namespace talkface::platform::display::detail {

namespace {

// libdrm hands out malloc'd structures, each with its own free function.
struct ResFree {
  void operator()(drmModeRes* p) const { drmModeFreeResources(p); }
};
struct ConnectorFree {
  void operator()(drmModeConnector* p) const { drmModeFreeConnector(p); }
};
struct EncoderFree {
  void operator()(drmModeEncoder* p) const { drmModeFreeEncoder(p); }
};
struct PlaneResFree {
  void operator()(drmModePlaneRes* p) const { drmModeFreePlaneResources(p); }
};
struct PlaneFree {
  void operator()(drmModePlane* p) const { drmModeFreePlane(p); }
};
struct PropsFree {
  void operator()(drmModeObjectProperties* p) const { drmModeFreeObjectProperties(p); }
};
struct PropFree {
  void operator()(drmModePropertyRes* p) const { drmModeFreeProperty(p); }
};
struct VersionFree {
  void operator()(drmVersion* p) const { drmFreeVersion(p); }
};
using ResPtr = std::unique_ptr<drmModeRes, ResFree>;
using ConnectorPtr = std::unique_ptr<drmModeConnector, ConnectorFree>;
using EncoderPtr = std::unique_ptr<drmModeEncoder, EncoderFree>;

const char* connection_name(drmModeConnection c) {
  switch (c) {
    case DRM_MODE_CONNECTED: return "connected";
    case DRM_MODE_DISCONNECTED: return "disconnected";
    default: return "state unknown";
  }
}

// Number of "cardN", or -1 for other names (renderD128, by-path, ...).
int card_number(const char* name) {
  if (std::strncmp(name, "card", 4) != 0 || name[4] == '\0') return -1;
  int n = 0;
  for (const char* p = name + 4; *p != '\0'; ++p) {
    if (*p < '0' || *p > '9' || n > 100000) return -1;
    n = n * 10 + (*p - '0');
  }
  return n;
}

std::uint32_t crtc_index_of(const drmModeRes& res, std::uint32_t crtc_id) {
  for (int i = 0; i < res.count_crtcs; ++i)
    if (res.crtcs[i] == crtc_id) return static_cast<std::uint32_t>(i);
  return UINT32_MAX;
}

}  // namespace

std::string errno_text(int err) { return std::strerror(err); }

std::string connector_name(const drmModeConnector& c) {
  const char* type = drmModeGetConnectorTypeName(c.connector_type);
  return std::string(type != nullptr ? type : "Unknown") + "-" +
         std::to_string(c.connector_type_id);
}

ModeEntry mode_entry(const drmModeModeInfo& m) {
  ModeTimings t;
  t.clock_khz = m.clock;
  t.htotal = m.htotal;
  t.vtotal = m.vtotal;
  t.vscan = m.vscan;
  t.interlace = (m.flags & DRM_MODE_FLAG_INTERLACE) != 0;
  t.doublescan = (m.flags & DRM_MODE_FLAG_DBLSCAN) != 0;
  ModeEntry e;
  e.width = m.hdisplay;
  e.height = m.vdisplay;
  e.refresh_mhz = refresh_millihertz(t);
  // A driver that leaves the clock out still says the integer refresh.
  if (e.refresh_mhz == 0) e.refresh_mhz = static_cast<std::int64_t>(m.vrefresh) * 1000;
  e.preferred = (m.type & DRM_MODE_TYPE_PREFERRED) != 0;
  e.interlaced = t.interlace;
  return e;
}

core::Result<DrmCard> open_card(const std::string& path, bool want_atomic) {
  DrmCard card;
  card.path = path;
  card.fd = UniqueFd(::open(path.c_str(), O_RDWR | O_CLOEXEC));
  if (!card.fd) {
    const int err = errno;
    std::string msg = "kms: " + path + ": cannot open: " + errno_text(err);
    if (err == EACCES) msg += " (add the user to the 'video' group, or run as root)";
    return core::Error{msg};
  }
  const int fd = card.fd.get();
  // DRM_IOCTL_VERSION answers on every DRM node and on nothing else.
  std::unique_ptr<drmVersion, VersionFree> version(drmGetVersion(fd));
  if (!version) {
    return core::Error{"kms: " + path +
                       ": not a DRM device (DRM_IOCTL_VERSION: " + errno_text(errno) + ")"};
  }
  card.driver.assign(version->name, static_cast<std::size_t>(std::max(version->name_len, 0)));
  if (want_atomic) card.atomic = drmSetClientCap(fd, DRM_CLIENT_CAP_ATOMIC, 1) == 0;
  std::uint64_t cap = 0;
  card.monotonic_timestamps = drmGetCap(fd, DRM_CAP_TIMESTAMP_MONOTONIC, &cap) == 0 && cap != 0;
  cap = 0;
  card.fb_modifiers = drmGetCap(fd, DRM_CAP_ADDFB2_MODIFIERS, &cap) == 0 && cap != 0;
  ResPtr res(drmModeGetResources(fd));
  if (!res || res->count_connectors == 0 || res->count_crtcs == 0) {
    return core::Error{"kms: " + path + ": DRM device (driver " + card.driver +
                       ") without KMS outputs (a render-only GPU?)"};
  }
  return card;
}

core::Result<std::vector<std::string>> list_cards(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) {
    const int err = errno;
    if (err == ENOENT)
      return core::Error{"kms: no DRM device: " + dir +
                         " does not exist (no display driver loaded)"};
    return core::Error{"kms: no DRM device: cannot read " + dir + ": " + errno_text(err)};
  }
  std::vector<std::pair<int, std::string>> found;
  while (const dirent* e = ::readdir(d)) {
    const int n = card_number(e->d_name);
    if (n >= 0) found.emplace_back(n, dir + "/" + e->d_name);
  }
  ::closedir(d);
  if (found.empty()) return core::Error{"kms: no DRM device: no card* in " + dir};
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

core::Result<DrmOutput> find_output(const DrmCard& card, const std::string& name) {
  const int fd = card.fd.get();
  ResPtr res(drmModeGetResources(fd));
  if (!res) return core::Error{"kms: " + card.path + ": drmModeGetResources: " + errno_text(errno)};
  ConnectorPtr chosen;
  std::string seen;  // "HDMI-A-1 disconnected, DSI-1 connected but lists no mode"
  for (int i = 0; i < res->count_connectors && !chosen; ++i) {
    ConnectorPtr c(drmModeGetConnector(fd, res->connectors[i]));
    if (!c) continue;
    const std::string cname = connector_name(*c);
    if (!seen.empty()) seen += ", ";
    seen += cname + " " + connection_name(c->connection);
    if (!name.empty()) {
      if (cname == name) {
        if (c->count_modes == 0) {
          return core::Error{"kms: " + card.path + ": connector " + name + " is " +
                             connection_name(c->connection) + " and lists no mode"};
        }
        chosen = std::move(c);
      }
      continue;
    }
    if (c->connection != DRM_MODE_CONNECTED) continue;
    if (c->count_modes == 0) {
      seen += " but lists no mode";
      continue;
    }
    chosen = std::move(c);
  }
  if (!chosen) {
    if (!name.empty())
      return core::Error{"kms: " + card.path + ": no connector " + name + " (there are: " + seen +
                         ")"};
    return core::Error{"kms: " + card.path + ": no connected connector (" + seen + ")"};
  }

  DrmOutput out;
  out.connector_id = chosen->connector_id;
  out.connector_name = connector_name(*chosen);
  out.modes.assign(chosen->modes, chosen->modes + chosen->count_modes);
  for (const auto& m : out.modes) out.entries.push_back(mode_entry(m));

  // The CRTC it is driven by now, if any.
  if (chosen->encoder_id != 0) {
    EncoderPtr enc(drmModeGetEncoder(fd, chosen->encoder_id));
    if (enc && enc->crtc_id != 0) {
      const std::uint32_t idx = crtc_index_of(*res, enc->crtc_id);
      if (idx != UINT32_MAX) {
        out.encoder_id = enc->encoder_id;
        out.crtc_id = enc->crtc_id;
        out.crtc_index = idx;
        return out;
      }
    }
  }
  // Else the first CRTC one of its encoders can reach.
  for (int e = 0; e < chosen->count_encoders; ++e) {
    EncoderPtr enc(drmModeGetEncoder(fd, chosen->encoders[e]));
    if (!enc) continue;
    for (int i = 0; i < res->count_crtcs; ++i) {
      if ((enc->possible_crtcs & (1u << i)) == 0) continue;
      out.encoder_id = enc->encoder_id;
      out.crtc_id = res->crtcs[i];
      out.crtc_index = static_cast<std::uint32_t>(i);
      return out;
    }
  }
  return core::Error{"kms: " + card.path + ": no CRTC for connector " + out.connector_name};
}

core::Status find_primary_plane(const DrmCard& card, DrmOutput& out) {
  const int fd = card.fd.get();
  std::unique_ptr<drmModePlaneRes, PlaneResFree> planes(drmModeGetPlaneResources(fd));
  if (!planes)
    return core::Error{"kms: " + card.path + ": drmModeGetPlaneResources: " + errno_text(errno)};
  std::uint32_t fallback = 0;  // a plane of unknown type that can feed the CRTC
  for (std::uint32_t i = 0; i < planes->count_planes; ++i) {
    std::unique_ptr<drmModePlane, PlaneFree> plane(drmModeGetPlane(fd, planes->planes[i]));
    if (!plane || (plane->possible_crtcs & (1u << out.crtc_index)) == 0) continue;
    std::unique_ptr<drmModeObjectProperties, PropsFree> props(
        drmModeObjectGetProperties(fd, plane->plane_id, DRM_MODE_OBJECT_PLANE));
    bool typed = false;
    for (std::uint32_t p = 0; props && p < props->count_props; ++p) {
      std::unique_ptr<drmModePropertyRes, PropFree> prop(drmModeGetProperty(fd, props->props[p]));
      if (!prop || std::strcmp(prop->name, "type") != 0) continue;
      typed = true;
      if (props->prop_values[p] == DRM_PLANE_TYPE_PRIMARY) {
        out.plane_id = plane->plane_id;
        return {};
      }
    }
    if (!typed && fallback == 0) fallback = plane->plane_id;
  }
  if (fallback != 0) {
    out.plane_id = fallback;
    return {};
  }
  return core::Error{"kms: " + card.path + ": no primary plane for CRTC " +
                     std::to_string(out.crtc_id)};
}

core::Status ensure_master(const DrmCard& card) {
  const int fd = card.fd.get();
  if (drmIsMaster(fd)) return {};
  if (drmSetMaster(fd) == 0) return {};
  const int err = errno;
  return core::Error{"kms: " + card.path + ": not DRM master (drmSetMaster: " + errno_text(err) +
                     "): another program holds the display (a compositor, X, another "
                     "talkface); stop it, or run as root"};
}

}  // namespace talkface::platform::display::detail
