// talkface run: the kiosk. A face full screen on a KMS display (or headless into a Y4M file,
// replaying a timed input script), keyboards and a button as input, captions, speech.
//
//   talkface run [--config FILE] [--display kms|headless] [--kms-api auto|atomic|legacy]
//                [--input hid,gpio,stdin] [--layout L] [--gpio-chip C] [--gpio-line L]
//                [--face DIR] [--wpm N] [--script FILE] [--out FILE.y4m] [--size WxH] [--fps N]
//                [--renderer gles2|cpu] [--dump-frames DIR] [--dump-every N] [--stats SECONDS]
//
// This file is the kiosk's one frame loop (run_loop): input, the state machine, the sampler,
// the caption, the service manager and stats, for whichever backend (kiosk_backend.hpp) shows
// the frames. What later work adds to a frame goes into files of its own.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app_config.hpp"
#include "commands.hpp"
#include "control_kiosk.hpp"
#include "data_paths.hpp"
#include "exit_codes.hpp"
#include "io/file_io.hpp"
#include "io/stop_signal_guard.hpp"
#include "kiosk.hpp"
#include "kiosk_backend.hpp"
#include "kiosk_motion.hpp"
#include "kiosk_voice.hpp"

#include <CLI/CLI.hpp>

namespace talkface::app {
namespace {

struct RunArgs {
  std::string config;
  std::string display, kms_api, input, layout, gpio_chip, gpio_line, face, data_dir, audio_device;
  double wpm = 0;
  std::string coarticulation;                 ///< empty: the config's
  std::string passes;                         ///< empty: the config's
  double motion = -1;                         ///< < 0: the config's
  std::int64_t seed = -1;                     ///< < 0: 1 headless, new at each start on KMS
  std::string speech, voice, pronunciations;  ///< empty: the config's
  std::string script;
  BackendArgs backend;
  ControlArgs control;     // --control, --on-enter
  double stats_every = 0;  // seconds of the run between `stats:` lines (0: none)
};

// The one way `run` gives up: the message on stderr, the exit code returned.
int fail(int code, const core::Error& error) {
  std::fprintf(stderr, "talkface run: %s\n", error.message.c_str());
  return code;
}
int fail(const RunError& e) { return fail(e.code, e.error); }

core::Result<AppConfig> load_config(const RunArgs& a) {
  AppConfig c;
  std::string path = a.config;
  if (path.empty() && std::filesystem::exists(kDefaultConfigPath)) path = kDefaultConfigPath;
  if (!path.empty()) {
    auto text = platform::read_text_file(path);
    if (!text) return core::Error{"config: " + text.error().message};
    auto parsed = parse_config(text.value(), path);
    if (!parsed) return parsed.error();
    c = std::move(parsed.value());
  }
  if (!a.display.empty())
    c.display = a.display == "kms" ? DisplayBackend::Kms : DisplayBackend::Headless;
  if (!a.kms_api.empty()) {
    if (auto api = parse_kms_api(a.kms_api))
      c.kms_api = *api;
    else
      return core::Error{"--kms-api " + a.kms_api + ": " + kKmsApiChoices};
  }
  if (!a.input.empty()) {
    if (auto st = parse_input_list(a.input, c); !st)
      return core::Error{"--input: " + st.error().message};
  } else if (!a.script.empty()) {
    c.input_hid = c.input_gpio = c.input_stdin = false;  // a script run is reproducible: no devices
  }
  if (!a.layout.empty()) c.layout = a.layout;
  if (!a.gpio_chip.empty()) c.gpio_chip = a.gpio_chip;
  if (!a.gpio_line.empty()) c.gpio_line = a.gpio_line;
  if (!a.face.empty()) c.face_dir = a.face;
  if (!a.audio_device.empty()) c.audio_device = a.audio_device;
  if (a.wpm > 0) c.wpm = a.wpm;
  if (!a.coarticulation.empty()) c.coarticulation = *core::parse_coarticulation(a.coarticulation);
  if (!a.passes.empty()) c.passes = *platform::gl::parse_pass_mode(a.passes);
  if (a.motion >= 0) c.motion = a.motion;
  if (!a.speech.empty()) c.speech.engine = *parse_speech_engine(a.speech);
  if (!a.voice.empty()) c.speech.voice = a.voice;
  if (!a.pronunciations.empty()) c.speech.pronunciations = a.pronunciations;
  if (auto voice = platform::speech::FliteVoice::check_name(c.speech.voice); !voice.ok())
    return voice.error();
  return c;
}

// The frame loop: opens the backend, then makes every frame it asks for, then closes it.
int run_loop(Kiosk& k, const RunArgs& a, DisplayBackend which) {
  std::unique_ptr<KioskBackend> backend;
  const auto opened = which == DisplayBackend::Kms
                          ? open_kms_backend(k.config, a.backend, k.face.face, backend)
                          : open_headless_backend(k.config, a.backend, k.face.face, backend);
  if (opened) return fail(*opened);
  open_voice(k, which == DisplayBackend::Kms, a.audio_device);  // synthesis off the loop
  const long stats_step =
      a.stats_every > 0 ? std::max(1L, std::lround(a.stats_every * backend->fps())) : 0;
  core::FrameSampler sampler(k.face.face.bank);
  core::FrameDescription desc;
  KioskMotion motion(k.config.motion, motion_seed(a.seed, which == DisplayBackend::Kms),
                     k.face.face.mesh);
  const auto rest_key = std::uint16_t(k.face.key_of_viseme[std::size_t(core::Viseme::CM)]);
  RunCounts counts;
  RunOutcome drawn;
  auto outcome = backend->run([&](const platform::display::FrameTiming& ft) {
    if (k.script_over(ft.clock_s)) return false;
    k.pump(ft.input_s);
    // Agents first: a stop or say changes the utterances the frame's caption views point into.
    if (k.control) k.control->frame(ft, which == DisplayBackend::Headless);
    if (k.voice) k.voice->frame(*k.state, ft);  // the track so far; the sound's clock
    // Sampled at the frame's clock (KMS: the predicted flip), so speech never drifts.
    const KioskFrame f = k.state->frame(ft.clock_s);
    if (!sampler.describe(k.face.blend(f.sample, f.blink), desc)) {
      ++counts.refused;  // counted, not logged per frame; the face is drawn at rest instead
      (void)sampler.describe(core::FrameState{rest_key, rest_key, 0}, desc);
    }
    desc.head = motion.frame(*k.state, ft.clock_s);
    const bool caption_changed = backend->caption().paint(caption_of(f));
    if ((drawn = backend->draw(desc, caption_changed, f, ft))) return false;
    ++counts.frames;
    k.frame_made(double(platform::display::monotonic_ns()) * 1e-9, f.mode);
    if (ft.index == backend->ready_index()) k.ready(backend->ready_status());
    if (stats_step > 0 && ft.index % std::uint64_t(stats_step) == 0)
      print_stats(ft.index, double(ft.index) / backend->fps(), backend->has_gl());
    return true;
  });
  if (!outcome) outcome = drawn;
  if (platform::StopSignalGuard::stop_requested()) {
    k.service.stopping();
    std::fprintf(stderr, "run: stopped by a signal%s\n", backend->stop_note().c_str());
  }
  if (!outcome) outcome = backend->finish();
  if (!outcome && stats_step > 0)
    print_stats(counts.frames, double(counts.frames) / backend->fps(), backend->has_gl());
  counts.spoken = k.state->spoken_count();
  counts.dropped = k.state->dropped();
  counts.input_dropped = k.hub->dropped();
  backend->report(counts, outcome.has_value());
  close_voice(k);
  return outcome ? fail(*outcome) : kExitOk;
}

}  // namespace

int cmd_run(int argc, char** argv) {
  CLI::App app{"Run the kiosk: the face full screen, keyboards and a button as input",
               "talkface run"};
  RunArgs a;
  app.add_option("--config", a.config,
                 std::string("Config file (default: ") + kDefaultConfigPath + " when it exists)");
  app.add_option("--display", a.display, "kms (full screen) or headless (into --out)")
      ->check(CLI::IsMember({"kms", "headless"}));
  app.add_option("--kms-api", a.kms_api,
                 "KMS: modesetting API, auto (atomic where the driver takes it), atomic or legacy");
  app.add_option("--input", a.input, "Input sources, comma-separated: hid, gpio, stdin");
  app.add_option("--layout", a.layout, "Keyboard layout (XKB name: us, de, ...)");
  app.add_option("--gpio-chip", a.gpio_chip, "GPIO chip of the button: name, path or label");
  app.add_option("--gpio-line", a.gpio_line, "GPIO line of the button: offset or name");
  app.add_option("--face", a.face, "Face folder (default: the default face)");
  app.add_option("--data-dir", a.data_dir, "Folder with lexicon.bin and lts.bin");
  app.add_option("--wpm", a.wpm, "Speech rate in words per minute")->check(CLI::Range(60.0, 400.0));
  app.add_option("--coarticulation", a.coarticulation,
                 "on: dominance functions over up to 4 keys; off: the paper's pairwise blend")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--passes", a.passes,
                 "auto (one pass where the keys are within the measured bound) or exact (one "
                 "pass per key); default auto")
      ->check(CLI::IsMember({"auto", "exact"}));
  app.add_option("--motion", a.motion,
                 "Head motion and breathing, 0 (only lips and blinks) to 1 (lively); default 0.3")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--seed", a.seed,
                 "Seed of the head motion (default: 1 headless, new at each start on KMS)")
      ->check(CLI::Range(std::int64_t(0), std::int64_t(0xffffffff)));
  app.add_option("--speech", a.speech, "Speech engine: flite (the voice) or none (silent)")
      ->check(CLI::IsMember({"flite", "none"}));
  app.add_option("--voice", a.voice, "Flite voice: slt, awb, rms, kal16 or a .flitevox file");
  app.add_option("--pronunciations", a.pronunciations, "File of WORD PH ON EMES lines");
  app.add_option("--audio-device", a.audio_device, "ALSA PCM the voice plays on (docs/speech.md)");
  app.add_option("--script", a.script, "Headless: a timed input script to replay (docs/cli.md)");
  app.add_option("--out", a.backend.out, "Headless: the Y4M video to write");
  app.add_option("--size", a.backend.size, "Headless: frame size WxH")->capture_default_str();
  app.add_option("--fps", a.backend.fps, "Headless: frames per second")
      ->check(CLI::Range(1, 240))
      ->capture_default_str();
  app.add_option("--renderer", a.backend.renderer, "Headless: gles2 or cpu")
      ->check(CLI::IsMember({"gles2", "cpu"}))
      ->capture_default_str();
  app.add_option("--contact-sheet", a.backend.contact_sheet,
                 "Headless: also write a PNG of frames every --sheet-every seconds");
  app.add_option("--sheet-every", a.backend.sheet_every,
                 "Headless: seconds between contact-sheet tiles")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  app.add_option("--max-seconds", a.backend.max_seconds,
                 "Headless: stop after this long at the latest")
      ->check(CLI::Range(0.1, 1e7))
      ->capture_default_str();
  app.add_option("--dump-frames", a.backend.dump_frames,
                 "KMS: write the frames drawn as PPMs (and frames.tsv) into DIR");
  app.add_option("--dump-every", a.backend.dump_every, "KMS: dump every Nth frame")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  a.control.add_to(app);
  app.add_option("--stats", a.stats_every,
                 "Print resident memory, GL errors and GL objects every SECONDS of frames")
      ->check(CLI::Range(0.0, 1e6));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  auto config = load_config(a);
  if (!config) return fail(kExitUsage, config.error());
  Kiosk k;
  k.config = std::move(config.value());
  auto speech = SpeechPipeline::load(data_dir(a.data_dir), k.config.speech);
  if (!speech) return fail(kExitData, speech.error());
  if (auto checked = speech.value().verify_data(); !checked.ok())
    return fail(kExitData, checked.error());
  k.speech = std::move(speech.value());
  auto face = load_playable_face(k.config.face_dir);
  if (!face) return fail(kExitData, face.error());
  k.face = std::move(face.value());
  std::fprintf(stderr, "run: face %s (%zu keys%s), %zu-word lexicon\n", k.face.dir.c_str(),
               k.face.face.face.keys.size(), k.face.blink_key >= 0 ? ", blinks" : "",
               k.speech.lexicon().word_count());

  start_speech(k);  // the state machine, speaking through the voice once a run opens it
  if (auto st = open_control(k, a.control); !st) return fail(kExitUsage, st.error());
  auto hub = platform::input::InputHub::create(input_config(k.config));
  if (!hub) return fail(kExitUsage, hub.error());
  k.hub.emplace(std::move(hub.value()));
  if (!a.script.empty()) {
    auto text = platform::read_text_file(a.script);
    if (!text) {
      return fail(kExitData, core::Error{"script: " + text.error().message});
    }
    auto script = platform::input::parse_input_script(text.value(), a.script);
    if (!script) return fail(kExitData, script.error());
    k.script_end = script.value().end;
    auto src = std::make_unique<platform::input::ScriptSource>(std::move(script.value()));
    k.script = src.get();
    k.hub->add_source(std::move(src));
  }
  // One guard for both backends: SIGINT/SIGTERM end the loop after the frame in progress.
  platform::StopSignalGuard signals;
  const int code = run_loop(k, a, k.config.display);
  if (code == kExitDisplay && k.config.display == DisplayBackend::Kms &&
      k.config.headless_fallback && !a.backend.out.empty()) {
    std::fprintf(stderr, "run: no KMS display; headless_fallback is on: rendering into %s\n",
                 a.backend.out.c_str());
    return run_loop(k, a, DisplayBackend::Headless);
  }
  return code;
}

}  // namespace talkface::app
