/// \file kiosk_backend_kms.cpp
/// The KMS backend of the kiosk: KmsDisplay's page-flip loop drives the frames, the GLES2
/// renderer draws the face into the scan-out buffer, the overlay renderer the caption over it,
/// and --dump-frames reads back what is about to be scanned out (tests/vboard).

#include <cstdio>
#include <optional>
#include <string>

#include "display/kms_display.hpp"
#include "exit_codes.hpp"
#include "frame_dump.hpp"
#include "gl/gles2_renderer.hpp"
#include "gl/overlay_renderer.hpp"
#include "kiosk_backend.hpp"

namespace talkface::app {
namespace {

namespace display = platform::display;

class KmsBackend final : public KioskBackend {
 public:
  KmsBackend(display::KmsDisplay d, platform::gl::Gles2Renderer r, platform::gl::OverlayRenderer o,
             platform::caption::CaptionPainter c, std::optional<FrameDump> dump)
      : display_(std::move(d)),
        renderer_(std::move(r)),
        overlay_(std::move(o)),
        caption_(std::move(c)),
        dump_(std::move(dump)) {}

  RunOutcome run(const FrameFn& frame) override {
    auto st = display_.run(frame);
    if (!st) return RunError{kExitDisplay, st.error()};
    return std::nullopt;
  }

  RunOutcome draw(const core::FrameDescription& face, bool caption_changed, const KioskFrame& f,
                  const display::FrameTiming& t) override {
    renderer_.draw(face, t.width, t.height);
    if (caption_changed) overlay_.upload(caption_.image());
    if (!caption_.empty()) overlay_.draw(0, caption_.top(), t.width, t.height);
    if (dump_) dump_->frame(t, f);
    return std::nullopt;
  }

  platform::caption::CaptionPainter& caption() override { return caption_; }
  RunOutcome finish() override { return std::nullopt; }  // the CRTC comes back in ~KmsDisplay

  void report(const RunCounts& c,
              bool /*failed: said as well, it tells how far it got*/) const override {
    const auto stats = display_.stats();
    std::fprintf(stderr,
                 "run: %llu frames, %llu missed vblanks, %zu utterances said, %llu refused "
                 "frames, %llu input events dropped\n",
                 static_cast<unsigned long long>(stats.frames),
                 static_cast<unsigned long long>(stats.missed_vblanks), c.spoken,
                 static_cast<unsigned long long>(c.refused),
                 static_cast<unsigned long long>(c.input_dropped));
    if (dump_)
      std::fprintf(stderr, "run: %llu frames dumped, %llu failed\n",
                   static_cast<unsigned long long>(dump_->written()),
                   static_cast<unsigned long long>(dump_->failed()));
  }

  // The CRTC is put back when the backend is destroyed, right after the summary.
  std::string stop_note() const override { return "; restoring the display"; }
  // The callback of frame 1 runs after frame 0's flip: the face is on the screen.
  std::uint64_t ready_index() const override { return 1; }
  std::string ready_status() const override {
    return "showing the face at " + std::to_string(display_.width()) + "x" +
           std::to_string(display_.height());
  }
  double fps() const override { return double(display_.refresh_mhz()) / 1000.0; }
  bool has_gl() const override { return true; }

 private:
  // Declared first, destroyed last: the GL objects below need its context.
  display::KmsDisplay display_;
  platform::gl::Gles2Renderer renderer_;
  platform::gl::OverlayRenderer overlay_;
  platform::caption::CaptionPainter caption_;
  std::optional<FrameDump> dump_;
};

}  // namespace

RunOutcome open_kms_backend(const AppConfig& config, const BackendArgs& args,
                            const platform::render::RenderFace& face,
                            std::unique_ptr<KioskBackend>& backend) {
  display::KmsOptions ko;
  ko.device = config.drm_device;
  ko.api = config.kms_api;
  ko.handle_signals = false;  // the loop's StopSignalGuard sets the same stop flag
  if (!config.mode.empty()) {
    auto m = display::parse_mode_request(config.mode);
    if (!m)
      return RunError{kExitUsage, core::Error{"mode '" + config.mode + "': " + m.error().message}};
    ko.mode = m.value();
  }
  auto d = display::KmsDisplay::open(ko);
  if (!d) return RunError{kExitDisplay, d.error()};
  platform::gl::RendererOptions ro;
  ro.fit = config.fit;
  ro.passes = config.passes;
  auto renderer = platform::gl::Gles2Renderer::create(face.face, face.mesh, face.bank, ro);
  if (!renderer) return RunError{kExitDisplay, renderer.error()};
  auto overlay = platform::gl::OverlayRenderer::create();
  if (!overlay) return RunError{kExitDisplay, overlay.error()};
  auto caption = platform::caption::CaptionPainter::create(config.font, config.font_px,
                                                           d.value().width(), d.value().height());
  if (!caption) return RunError{kExitData, caption.error()};
  std::optional<FrameDump> dump;
  if (!args.dump_frames.empty()) {
    auto fd = FrameDump::open(args.dump_frames, args.dump_every);
    if (!fd) return RunError{kExitOutput, fd.error()};
    dump.emplace(std::move(fd.value()));
    std::fprintf(stderr, "run: dumping every %d. frame into %s\n", args.dump_every,
                 args.dump_frames.c_str());
  }
  backend = std::make_unique<KmsBackend>(std::move(d.value()), std::move(renderer.value()),
                                         std::move(overlay.value()), std::move(caption.value()),
                                         std::move(dump));
  return std::nullopt;
}

}  // namespace talkface::app
