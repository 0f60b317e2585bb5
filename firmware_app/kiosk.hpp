#pragma once
/// \file kiosk.hpp
/// Kiosk: what the frame loop (cmd_run.cpp) works with whichever backend shows the frames: the
/// config, speech, the face, the state machine, the input hub and the service manager's side;
/// plus the settings it derives from the config and the `stats:` line.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "app_config.hpp"
#include "caption/caption_painter.hpp"
#include "face_setup.hpp"
#include "input/input_hub.hpp"
#include "input/script_source.hpp"
#include "kiosk_state.hpp"
#include "service/service_notifier.hpp"
#include "speech_pipeline.hpp"

namespace talkface::app {

class KioskVoice;    // kiosk_voice.hpp: the synthesis worker and the sound out
class KioskControl;  // control_kiosk.hpp: the control socket

struct Kiosk {
  AppConfig config;
  SpeechPipeline speech;
  PlayableFace face;
  std::unique_ptr<KioskState> state;
  /// The control socket when --control or control_socket names one (open_control); destroyed
  /// before the state it listens to.
  std::unique_ptr<KioskControl> control;
  /// The voice while a run has one (kiosk_voice.hpp: open_voice); the state's Speaker uses it.
  std::unique_ptr<KioskVoice> voice;
  std::optional<platform::input::InputHub> hub;
  platform::input::ScriptSource* script = nullptr;  ///< owned by the hub; null without --script
  std::optional<double> script_end;                 ///< the script's `end` line, if it has one
  /// systemd's side (Type=notify, WatchdogSec): a frame made is the kiosk alive.
  platform::service::ServiceNotifier service = platform::service::ServiceNotifier::from_environment(
      [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
  std::optional<KioskMode> said_mode;

  /// Feeds the input that is due at `now` (kiosk clock, seconds) to the state machine.
  void pump(double now);
  /// Whether a scripted run is over at `t`: its `end` line, else 1 s after its last event once
  /// the kiosk is idle again. Always false without a script.
  bool script_over(double t) const;
  /// After each frame: the watchdog is fed from the frame loop, so a hang anywhere in it (input,
  /// drawing, a flip that never comes) stops the pings; the status follows the mode.
  void frame_made(double now, KioskMode mode);
  /// READY=1 with what the kiosk shows; the next frame puts the mode back in the status line.
  void ready(const std::string& what);
};

platform::input::InputConfig input_config(const AppConfig& c);
KioskOptions kiosk_options(const AppConfig& c, bool face_has_blink);
platform::caption::CaptionContent caption_of(const KioskFrame& f);

/// One `stats:` line on stderr (tests/soak reads them): resident memory from /proc/self/statm
/// and, when a GL context is current (`gl`), glGetError and the census of live GL objects.
void print_stats(std::uint64_t frame, double t, bool gl);

}  // namespace talkface::app
