#pragma once
/// \file kiosk_backend.hpp
/// KioskBackend: the contract between the kiosk's one frame loop (cmd_run.cpp) and where its
/// frames go, after kmscube's common.h and raylib's rcore_template.c: open (make_kms_backend,
/// make_headless_backend), then run() delivers frames to one callback with their FrameTiming,
/// inside which the loop decides the frame and hands it to draw(), then finish() and report().
/// KMS and headless are peers; the loop never asks which one it drives.
///
/// A backend owns its outputs (the display or the Y4M file, its renderer, the caption painter
/// at its size, the frame dump or contact sheet). Errors carry the exit code the user sees
/// (exit_codes.hpp), so the loop turns any of them into one `fail`.
///
/// Timing: run() calls the callback on the thread that opened the backend, once per frame, with
/// the frame's GL context current where it has one. draw() is the per-frame path: no
/// allocation, no logging, failures of side outputs (dumps) counted.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "app_config.hpp"
#include "caption/caption_painter.hpp"
#include "display/frame_timing.hpp"
#include "kiosk_state.hpp"
#include "render/frame_source.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::app {

/// A failure that ends the run: the process's exit code and the message (without the
/// "talkface run: " prefix, which the loop adds).
struct RunError {
  int code = 1;
  core::Error error;
};
using RunOutcome = std::optional<RunError>;  ///< nullopt: went well

/// The `run` flags a backend reads (docs/cli.md).
struct BackendArgs {
  std::string out;                 ///< headless: the Y4M video
  std::string size = "1280x720";   ///< headless: WxH
  int fps = 30;                    ///< headless: frames per simulated second
  std::string renderer = "gles2";  ///< headless: gles2 or cpu
  std::string contact_sheet;       ///< headless: a PNG of tiles, or empty
  double sheet_every = 0.5;        ///< headless: seconds between tiles
  double max_seconds = 600;        ///< headless: the simulated clock stops here
  std::string dump_frames;         ///< KMS: PPMs of the frames drawn, into this folder
  int dump_every = 1;              ///< KMS: every Nth frame
};

/// What the loop counted, for the backend's summary line.
struct RunCounts {
  std::uint64_t frames = 0;   ///< frames drawn
  std::uint64_t refused = 0;  ///< frames the sampler refused (drawn at rest instead)
  std::size_t spoken = 0, dropped = 0;
  std::uint64_t input_dropped = 0;
};

class KioskBackend {
 public:
  virtual ~KioskBackend() = default;

  /// The loop's callback: makes the frame `timing` describes (calling draw()); false ends the
  /// run, and that frame is not presented.
  using FrameFn = std::function<bool(const platform::display::FrameTiming&)>;

  /// Delivers frames until `frame` returns false, platform::StopSignalGuard::stop_requested(),
  /// or the backend's own end (headless: --max-seconds). An error of the display (a flip
  /// refused or never coming) ends it with that error.
  virtual RunOutcome run(const FrameFn& frame) = 0;

  /// Draws the frame inside the callback: the face as `face`, the caption painter's image over
  /// it (`caption_changed`: repainted since the last frame), and the backend's own record of it
  /// (KMS: the frame dump; headless: the video frame and contact-sheet tile).
  virtual RunOutcome draw(const core::FrameDescription& face, bool caption_changed,
                          const KioskFrame& f, const platform::display::FrameTiming& t) = 0;

  /// The caption painter at the backend's frame size; the loop paints it every frame.
  virtual platform::caption::CaptionPainter& caption() = 0;

  /// After run(): writes what is written at the end (headless: contact sheet, Y4M close).
  virtual RunOutcome finish() = 0;
  /// The summary lines (`run: N frames, ...`); `failed`: the run ends with an error.
  virtual void report(const RunCounts& counts, bool failed) const = 0;

  /// Appended to "run: stopped by a signal" when a signal ended the run.
  virtual std::string stop_note() const = 0;
  /// READY=1 goes out after the frame of this index, with ready_status() as the status: when
  /// the face is first really shown.
  virtual std::uint64_t ready_index() const = 0;
  virtual std::string ready_status() const = 0;
  /// Frames per second of its clock (KMS: the refresh rate), for --stats' interval.
  virtual double fps() const = 0;
  /// Whether a GL context is current during frames (for the GL census in `stats:` lines).
  virtual bool has_gl() const = 0;
};

/// Opens the KMS display (config's device, mode and kms_api), the GLES2 renderer, the caption
/// overlay and, with --dump-frames, the frame dump, into `backend`. Failures: kExitUsage (a bad
/// mode), kExitDisplay (no display, EGL or GL), kExitData (the font), kExitOutput (the dump).
RunOutcome open_kms_backend(const AppConfig& config, const BackendArgs& args,
                            const platform::render::RenderFace& face,
                            std::unique_ptr<KioskBackend>& backend);

/// Opens the headless backend: the renderer (gles2 offscreen or cpu) at --size, the caption
/// painter, the Y4M writer and, with --contact-sheet, the sheet. Failures: kExitUsage (no --out,
/// a bad --size), kExitDisplay (no EGL or GL), kExitData (a font), kExitOutput (the video).
RunOutcome open_headless_backend(const AppConfig& config, const BackendArgs& args,
                                 const platform::render::RenderFace& face,
                                 std::unique_ptr<KioskBackend>& backend);

}  // namespace talkface::app
