/// \file kms_display.cpp
/// KmsDisplay: start-up (device, output, mode, API, GBM/EGL), the page-flip loop, and the
/// restore of the previous CRTC state on the way out.

#include "display/kms_display.hpp"

#include <GLES2/gl2.h>
#include <poll.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <optional>

#include "display/drm_device.hpp"
#include "display/flip_clock.hpp"
#include "display/gbm_egl.hpp"
#include "display/kms_atomic.hpp"
#include "io/stop_signal_guard.hpp"

namespace talkface::platform::display {

namespace {

// "kms: a: b" -> "a: b", for messages that gather several.
std::string strip_prefix(const std::string& m) {
  return m.rfind("kms: ", 0) == 0 ? m.substr(5) : m;
}

void log_line(bool enabled, const std::string& line) {
  if (enabled) std::fprintf(stderr, "%s\n", line.c_str());
}

struct CrtcFree {
  void operator()(drmModeCrtc* p) const { drmModeFreeCrtc(p); }
};

}  // namespace

namespace detail {

// Members in order of creation; the destructor restores the CRTC first, then members die in
// reverse order: GBM/EGL (removing framebuffers through the fd), the atomic blob, the fd, and
// last the signal handlers.
struct KmsState {
  std::optional<StopSignalGuard> signals;  ///< with handle_signals
  KmsOptions options;
  DrmCard card;
  DrmOutput output;
  drmModeModeInfo mode{};
  ModeEntry mode_entry;
  ModeChoice choice;
  std::unique_ptr<drmModeCrtc, CrtcFree> saved_crtc;
  std::optional<AtomicOutput> atomic;
  std::unique_ptr<GbmEgl> gbm;
  FlipClock clock{1};
  KmsStats stats;
  std::string description;

  bool modeset_done = false;  // the CRTC was changed: restore it
  bool flip_pending = false;
  gbm_bo* scanned_bo = nullptr;  // on screen now
  gbm_bo* pending_bo = nullptr;  // queued for the next vblank
  bool logged_restore_failure = false;

  KmsState() = default;
  KmsState(const KmsState&) = delete;
  KmsState& operator=(const KmsState&) = delete;
  ~KmsState() { shutdown(); }

  void shutdown();
  core::Status wait_for_flip();
  void on_flip(unsigned sec, unsigned usec);
  core::Status present(gbm_bo* bo);
};

namespace {

void page_flip_handler(int /*fd*/, unsigned /*sequence*/, unsigned sec, unsigned usec, void* data) {
  static_cast<KmsState*>(data)->on_flip(sec, usec);
}

}  // namespace

void KmsState::on_flip(unsigned sec, unsigned usec) {
  std::int64_t t =
      static_cast<std::int64_t>(sec) * 1000000000LL + static_cast<std::int64_t>(usec) * 1000;
  // Without monotonic kernel timestamps (old drivers) the time of arrival is the best estimate.
  if (!card.monotonic_timestamps || t == 0) t = monotonic_ns();
  clock.on_flip(t);
  flip_pending = false;
  if (scanned_bo != nullptr && gbm) gbm->release(scanned_bo);
  scanned_bo = pending_bo;
  pending_bo = nullptr;
}

core::Status KmsState::wait_for_flip() {
  drmEventContext ctx{};
  ctx.version = 2;
  ctx.page_flip_handler = page_flip_handler;
  const std::int64_t deadline =
      monotonic_ns() + static_cast<std::int64_t>(options.flip_timeout_ms) * 1000000LL;
  while (flip_pending) {
    const std::int64_t left_ms = (deadline - monotonic_ns()) / 1000000LL;
    if (left_ms <= 0) {
      return core::Error{"kms: " + card.path + ": page flip did not complete within " +
                         std::to_string(options.flip_timeout_ms) + " ms"};
    }
    pollfd p{card.fd.get(), POLLIN, 0};
    const int rc = poll(&p, 1, static_cast<int>(left_ms));
    if (rc < 0 && errno == EINTR) continue;  // a signal: the flip is still owed, keep waiting
    if (rc < 0) return core::Error{"kms: poll on " + card.path + ": " + errno_text(errno)};
    if (rc > 0 && drmHandleEvent(card.fd.get(), &ctx) != 0)
      return core::Error{"kms: drmHandleEvent: " + errno_text(errno)};
  }
  return {};
}

core::Status KmsState::present(gbm_bo* bo) {
  std::string why;
  const std::uint32_t fb = gbm->framebuffer(bo, &why);
  if (fb == 0) {
    gbm->release(bo);
    return core::Error{why};
  }
  const int fd = card.fd.get();
  if (!modeset_done) {
    if (atomic) {
      core::Status st = atomic->modeset(mode, fb, this);
      if (st.ok()) {
        modeset_done = true;
        pending_bo = bo;
        flip_pending = true;
        return wait_for_flip();
      }
      if (options.api == KmsApi::Atomic || !atomic->test_refused()) {
        gbm->release(bo);
        return st;
      }
      log_line(options.log, st.error().message + "; using the legacy API");
      atomic.reset();
    }
    if (drmModeSetCrtc(fd, output.crtc_id, fb, 0, 0, &output.connector_id, 1, &mode) != 0) {
      const int err = errno;
      gbm->release(bo);
      return core::Error{"kms: " + card.path + ": drmModeSetCrtc(" + format_mode(mode_entry) +
                         "): " + errno_text(err)};
    }
    // SetCrtc returns with the frame on screen and sends no event: its return is the flip time.
    modeset_done = true;
    clock.on_flip(monotonic_ns());
    scanned_bo = bo;
    return {};
  }
  const int rc =
      atomic
          ? atomic->flip(fb, this)
          : (drmModePageFlip(fd, output.crtc_id, fb, DRM_MODE_PAGE_FLIP_EVENT, this) == 0 ? 0
                                                                                          : -errno);
  if (rc != 0) {
    gbm->release(bo);
    return core::Error{std::string("kms: ") + (atomic ? "atomic page flip" : "drmModePageFlip") +
                       ": " + errno_text(-rc)};
  }
  pending_bo = bo;
  flip_pending = true;
  return wait_for_flip();
}

void KmsState::shutdown() {
  if (flip_pending) (void)wait_for_flip();  // a bo still queued must land before it is freed
  if (modeset_done && card.fd) {
    const drmModeCrtc* s = saved_crtc.get();
    int rc = 0;
    if (s != nullptr && s->mode_valid && s->buffer_id != 0) {
      drmModeModeInfo m = s->mode;
      rc = drmModeSetCrtc(card.fd.get(), s->crtc_id, s->buffer_id, s->x, s->y, &output.connector_id,
                          1, &m);
    } else {
      // It was off (or its state unknown): turn it off again.
      rc = drmModeSetCrtc(card.fd.get(), output.crtc_id, 0, 0, 0, nullptr, 0, nullptr);
    }
    if (rc != 0 && !logged_restore_failure) {
      logged_restore_failure = true;
      log_line(true, "kms: could not restore the previous state of CRTC " +
                         std::to_string(output.crtc_id) + ": " + errno_text(errno));
    }
    modeset_done = false;
  }
  if (gbm) {
    gbm->release(scanned_bo);
    gbm->release(pending_bo);
  }
  scanned_bo = pending_bo = nullptr;
}

}  // namespace detail

namespace {

// The card and output: the configured device, else the first card in dri_dir with a
// connected connector (every card's reason is kept for the error).
core::Status find_card(detail::KmsState& st, bool want_atomic) {
  const KmsOptions& o = st.options;
  if (!o.device.empty()) {
    auto card = detail::open_card(o.device, want_atomic);
    if (!card) return card.error();
    auto out = detail::find_output(card.value(), o.connector);
    if (!out) return out.error();
    st.card = std::move(card.value());
    st.output = std::move(out.value());
    return {};
  }
  auto paths = detail::list_cards(o.dri_dir);
  if (!paths) return paths.error();
  std::string reasons;
  std::string only_error;
  for (const std::string& path : paths.value()) {
    auto card = detail::open_card(path, want_atomic);
    auto out = card ? detail::find_output(card.value(), o.connector)
                    : core::Result<detail::DrmOutput>(card.error());
    if (out) {
      st.card = std::move(card.value());
      st.output = std::move(out.value());
      return {};
    }
    only_error = out.error().message;
    reasons += (reasons.empty() ? "" : "; ") + strip_prefix(out.error().message);
  }
  if (paths.value().size() == 1) return core::Error{only_error};
  return core::Error{"kms: no usable DRM device in " + o.dri_dir + ": " + reasons};
}

std::string offered_modes(const std::vector<ModeEntry>& modes) {
  std::string s;
  for (std::size_t i = 0; i < modes.size() && i < 12; ++i)
    s += (i ? ", " : "") + format_mode(modes[i]);
  if (modes.size() > 12) s += ", ...";
  return s;
}

}  // namespace

core::Result<KmsDisplay> KmsDisplay::open(const KmsOptions& options) {
  auto st = std::make_unique<detail::KmsState>();
  st->options = options;
  if (options.handle_signals) st->signals.emplace();
  const bool want_atomic = options.api != KmsApi::Legacy;
  if (auto s = find_card(*st, want_atomic); !s) return s.error();
  if (options.api == KmsApi::Atomic && !st->card.atomic)
    return core::Error{"kms: " + st->card.path + ": the driver (" + st->card.driver +
                       ") refuses atomic modesetting"};
  if (auto s = detail::ensure_master(st->card); !s) return s.error();

  auto choice = choose_mode(st->output.entries, options.mode);
  if (!choice)
    return core::Error{choice.error().message + " (connector " + st->output.connector_name + ")"};
  st->choice = choice.value();
  st->mode = st->output.modes[st->choice.index];
  st->mode_entry = st->output.entries[st->choice.index];
  st->clock = FlipClock(refresh_period_ns(st->mode_entry.refresh_mhz));
  if (st->choice.request_not_offered) {
    log_line(options.log, "kms: mode " + format_mode_request(options.mode) + " is not offered by " +
                              st->output.connector_name + " (it offers " +
                              offered_modes(st->output.entries) + "); using the " +
                              mode_rule_name(st->choice.rule) + " mode");
  }

  // Atomic needs the primary plane and the properties by name; a driver short of either is
  // driven through the legacy API instead (unless atomic was demanded).
  if (st->card.atomic) {
    core::Status s = detail::find_primary_plane(st->card, st->output);
    if (s) {
      auto a = detail::AtomicOutput::create(st->card, st->output);
      if (a)
        st->atomic.emplace(std::move(a.value()));
      else
        s = a.error();
    }
    if (!s) {
      if (options.api == KmsApi::Atomic) return s.error();
      log_line(options.log, s.error().message + "; using the legacy API");
    }
  }

  st->saved_crtc.reset(drmModeGetCrtc(st->card.fd.get(), st->output.crtc_id));

  detail::GbmEglRequest req;
  req.fd = st->card.fd.get();
  req.width = st->mode_entry.width;
  req.height = st->mode_entry.height;
  req.fb_modifiers = st->card.fb_modifiers;
  req.plane_id = st->atomic ? st->output.plane_id : 0;
  auto gbm = detail::GbmEgl::create(req);
  if (!gbm) return gbm.error();
  st->gbm = std::move(gbm.value());

  std::string d = "kms: " + st->card.path + " (" + st->card.driver + "), connector " +
                  st->output.connector_name + ", mode " + format_mode(st->mode_entry) + " (" +
                  mode_rule_name(st->choice.rule) + "), " + (st->atomic ? "atomic" : "legacy") +
                  ", CRTC " + std::to_string(st->output.crtc_id);
  if (st->atomic) d += ", plane " + std::to_string(st->output.plane_id);
  d += "; " + st->gbm->description();
  st->description = std::move(d);
  log_line(options.log, st->description);
  return KmsDisplay(std::move(st));
}

KmsDisplay::KmsDisplay(std::unique_ptr<detail::KmsState> state) : state_(std::move(state)) {}
KmsDisplay::KmsDisplay(KmsDisplay&&) noexcept = default;
KmsDisplay& KmsDisplay::operator=(KmsDisplay&&) noexcept = default;
KmsDisplay::~KmsDisplay() = default;

core::Status KmsDisplay::run(const DrawFn& draw, std::uint64_t max_frames) {
  detail::KmsState& st = *state_;
  const int w = st.mode_entry.width, h = st.mode_entry.height;
  std::uint64_t presented = 0;
  while (!StopSignalGuard::stop_requested() && (max_frames == 0 || presented < max_frames)) {
    FrameTiming t;
    t.index = st.stats.frames;
    const std::int64_t now = monotonic_ns();
    t.predicted_flip_ns = st.clock.predict(now);
    t.last_flip_ns = st.clock.last_flip_ns();
    t.period_ns = st.clock.period_ns();
    t.missed_vblanks = st.clock.missed();
    t.width = w;
    t.height = h;
    t.clock_s = double(t.predicted_flip_ns) * 1e-9;  // what is drawn now is seen then
    t.input_s = double(now) * 1e-9;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
    if (!draw(t)) break;
    gbm_bo* bo = st.gbm->swap_and_lock();
    if (bo == nullptr) {
      // Counted; a surface that never gives a buffer again is an error, not a spin.
      if (++st.stats.swap_failures > 3)
        return core::Error{"kms: eglSwapBuffers / gbm_surface_lock_front_buffer keep failing"};
      continue;
    }
    if (auto s = st.present(bo); !s) return s;
    ++st.stats.frames;
    ++presented;
  }
  st.stats.missed_vblanks = st.clock.missed();
  return {};
}

void KmsDisplay::request_stop() { StopSignalGuard::request_stop(); }
bool KmsDisplay::stop_requested() { return StopSignalGuard::stop_requested(); }
void KmsDisplay::clear_stop() { StopSignalGuard::clear_stop(); }
core::Status KmsDisplay::make_current() { return state_->gbm->make_current(); }
int KmsDisplay::width() const { return state_->mode_entry.width; }
int KmsDisplay::height() const { return state_->mode_entry.height; }
std::int64_t KmsDisplay::refresh_mhz() const { return state_->mode_entry.refresh_mhz; }
std::int64_t KmsDisplay::period_ns() const { return state_->clock.period_ns(); }
bool KmsDisplay::atomic() const { return state_->atomic.has_value(); }
const std::string& KmsDisplay::description() const { return state_->description; }
KmsStats KmsDisplay::stats() const {
  KmsStats s = state_->stats;
  s.missed_vblanks = state_->clock.missed();
  return s;
}

}  // namespace talkface::platform::display
