/// \file kiosk_backend_headless.cpp
/// The headless backend of the kiosk: frames on a simulated clock (frame i shows i / fps), drawn
/// by the GLES2 offscreen or the CPU renderer, the caption composited on the CPU, written to a
/// Y4M file; optionally a contact sheet of a tile every --sheet-every seconds.

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "exit_codes.hpp"
#include "frame_size.hpp"
#include "io/stop_signal_guard.hpp"
#include "kiosk_backend.hpp"
#include "video/contact_sheet.hpp"
#include "video/png_writer.hpp"
#include "video/text_painter.hpp"
#include "video/y4m_writer.hpp"

namespace talkface::app {
namespace {

namespace display = platform::display;
namespace video = platform::video;

class HeadlessBackend final : public KioskBackend {
 public:
  HeadlessBackend(const BackendArgs& args, std::unique_ptr<platform::render::FrameSource> source,
                  platform::caption::CaptionPainter caption, video::Y4mWriter writer)
      : args_(args),
        source_(std::move(source)),
        caption_(std::move(caption)),
        video_(std::move(writer)) {}

  RunOutcome open_sheet() {
    if (args_.contact_sheet.empty()) return std::nullopt;
    auto p = video::TextPainter::open(video::default_font_path(), 13);
    if (!p) return RunError{kExitData, p.error()};
    label_font_.emplace(std::move(p.value()));
    sheet_ = std::make_unique<video::ContactSheet>(*label_font_, 6, 200);
    return std::nullopt;
  }

  RunOutcome run(const FrameFn& frame) override {
    display::FrameTiming t;
    t.width = source_->width();
    t.height = source_->height();
    t.period_ns = std::llround(1e9 / double(args_.fps));
    for (;; ++t.index) {
      t.clock_s = t.input_s = double(t.index) / double(args_.fps);
      t.last_flip_ns = t.index == 0 ? 0 : t.predicted_flip_ns;
      t.predicted_flip_ns = display::monotonic_ns();
      stopped_at_ = t.clock_s;
      if (platform::StopSignalGuard::stop_requested()) break;
      if (t.clock_s >= args_.max_seconds) {
        std::fprintf(stderr, "run: stopped at --max-seconds %.0f\n", args_.max_seconds);
        break;
      }
      if (!frame(t)) break;
    }
    return std::nullopt;
  }

  RunOutcome draw(const core::FrameDescription& face, bool /*caption_changed*/, const KioskFrame& f,
                  const display::FrameTiming& t) override {
    if (auto st = source_->render(face, frame_); !st)
      return RunError{kExitDisplay,
                      core::Error{"frame " + std::to_string(t.index) + ": " + st.error().message}};
    platform::caption::composite_caption(caption_, frame_);
    if (auto st = video_.write_frame(frame_); !st) return RunError{kExitOutput, st.error()};
    const long sheet_step = std::max(1L, std::lround(args_.sheet_every * args_.fps));
    if (sheet_ && long(t.index) % sheet_step == 0 && sheet_->tile_count() < 120) {
      char label[64];
      std::snprintf(label, sizeof label, "%.2f s  %s  %s>%s", t.clock_s, mode_name(f.mode),
                    std::string(core::viseme_name(f.sample.keys[0].viseme)).c_str(),
                    std::string(core::viseme_name(second_key(f.sample).viseme)).c_str());
      (void)sheet_->add(frame_, label);
    }
    return std::nullopt;
  }

  platform::caption::CaptionPainter& caption() override { return caption_; }

  RunOutcome finish() override {
    if (sheet_ && sheet_->tile_count() > 0) {
      auto img = sheet_->compose();
      if (!img || !video::write_png(args_.contact_sheet, img.value()))
        return RunError{kExitOutput,
                        core::Error{args_.contact_sheet + ": contact sheet not written"}};
    }
    if (auto st = video_.close(); !st) return RunError{kExitOutput, st.error()};
    return std::nullopt;
  }

  void report(const RunCounts& c, bool failed) const override {
    if (failed) return;  // the error says what happened; there is no video to sum up
    std::fprintf(
        stderr,
        "run: %llu frames, %zu utterances said, %zu dropped, %llu input events dropped -> %s\n",
        static_cast<unsigned long long>(c.frames), c.spoken, c.dropped,
        static_cast<unsigned long long>(c.input_dropped), args_.out.c_str());
  }

  std::string stop_note() const override {
    char note[32];
    std::snprintf(note, sizeof note, " at %.2f s", stopped_at_);
    return note;
  }
  std::uint64_t ready_index() const override { return 0; }
  std::string ready_status() const override { return "rendering headless into " + args_.out; }
  double fps() const override { return double(args_.fps); }
  bool has_gl() const override { return args_.renderer == "gles2"; }

 private:
  BackendArgs args_;
  std::unique_ptr<platform::render::FrameSource> source_;
  platform::caption::CaptionPainter caption_;
  video::Y4mWriter video_;
  core::ImageRgba8 frame_;  ///< reused frame buffer
  double stopped_at_ = 0;   ///< the clock of the frame not made when the run ended
  std::optional<video::TextPainter> label_font_;
  std::unique_ptr<video::ContactSheet> sheet_;  ///< uses label_font_: declared after it
};

}  // namespace

RunOutcome open_headless_backend(const AppConfig& config, const BackendArgs& args,
                                 const platform::render::RenderFace& face,
                                 std::unique_ptr<KioskBackend>& backend) {
  if (args.out.empty())
    return RunError{kExitUsage, core::Error{"--display headless needs --out FILE.y4m"}};
  const auto size = parse_size(args.size);  // one parser with render's (docs/cli.md)
  if (!size) return RunError{kExitUsage, size.error()};
  platform::render::SourceOptions so;
  so.width = size.value().width;
  so.height = size.value().height;
  so.fit = config.fit;
  so.passes = config.passes;
  auto source = args.renderer == "cpu" ? platform::render::make_cpu_source(face, so)
                                       : platform::render::make_gl_source(face, so);
  if (!source) return RunError{kExitDisplay, source.error()};
  auto caption =
      platform::caption::CaptionPainter::create(config.font, config.font_px, so.width, so.height);
  if (!caption) return RunError{kExitData, caption.error()};
  auto writer = video::Y4mWriter::open(args.out, so.width, so.height, args.fps);
  if (!writer) return RunError{kExitOutput, writer.error()};
  std::fprintf(stderr, "run: headless %dx%d at %d fps, %s -> %s\n", so.width, so.height, args.fps,
               source.value()->description().c_str(), args.out.c_str());
  auto b = std::make_unique<HeadlessBackend>(args, std::move(source.value()),
                                             std::move(caption.value()), std::move(writer.value()));
  if (auto e = b->open_sheet()) return e;
  backend = std::move(b);
  return std::nullopt;
}

}  // namespace talkface::app
