// talkface run: the kiosk. A face full screen on a KMS display (or headless into a Y4M file,
// replaying a timed input script), keyboards and a button as input, captions, speech.
//
//   talkface run [--config FILE] [--display kms|headless] [--input hid,gpio,stdin] [--layout L]
//                [--gpio-chip C] [--gpio-line L] [--face DIR] [--wpm N]
//                [--script FILE] [--out FILE.y4m] [--size WxH] [--fps N] [--renderer gles2|cpu]
//                [--dump-frames DIR] [--dump-every N] [--stats SECONDS]
#include <time.h>
#include <unistd.h>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include "app_config.hpp"
#include "caption/caption_painter.hpp"
#include "commands.hpp"
#include "data_paths.hpp"
#include "display/kms_display.hpp"
#include "exit_codes.hpp"
#include "face_setup.hpp"
#include "frame_dump.hpp"
#include "gl/gl_handles.hpp"
#include "gl/gles2_renderer.hpp"
#include "gl/overlay_renderer.hpp"
#include "input/input_hub.hpp"
#include "input/script_source.hpp"
#include "io/file_io.hpp"
#include "kiosk_state.hpp"
#include "service/service_notifier.hpp"
#include "speech_pipeline.hpp"
#include "video/contact_sheet.hpp"
#include "video/png_writer.hpp"
#include "video/text_painter.hpp"
#include "video/y4m_writer.hpp"

#include <CLI/CLI.hpp>

namespace talkface::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void run_headless_on_signal(int) { g_stop = 1; }

struct RunArgs {
  std::string config;
  std::string display, input, layout, gpio_chip, gpio_line, face, data_dir;
  double wpm = 0;
  std::string script, out, size = "1280x720", renderer = "gles2", contact_sheet;
  double sheet_every = 0.5;
  int fps = 30;
  double max_seconds = 600;
  std::string dump_frames;  // KMS: PNGs of the frames drawn (tests/vboard)
  int dump_every = 1;
  double stats_every = 0;  // headless: seconds of the run between `stats:` lines (0: none)
};

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

// One `stats:` line (tests/soak): resident memory from /proc/self/statm and, when a GL context
// is current (the gles2 renderer), glGetError and the census of live GL objects.
void print_stats(long frame, double t, bool gl) {
  long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = -1;
    std::fclose(f);
  }
  const long rss_kb = resident * (sysconf(_SC_PAGESIZE) / 1024);
  if (!gl) {
    std::fprintf(stderr, "stats: frame %ld t %.2f rss_kb %ld\n", frame, t, rss_kb);
    return;
  }
  const std::string errors = platform::gl::take_gl_errors();
  const auto c = platform::gl::count_gl_objects();
  std::fprintf(stderr,
               "stats: frame %ld t %.2f rss_kb %ld gl_errors %s gl_objects %d (textures %d buffers "
               "%d framebuffers %d "
               "renderbuffers %d shaders %d programs %d)\n",
               frame, t, rss_kb, errors.empty() ? "none" : errors.c_str(), c.total(), c.textures,
               c.buffers, c.framebuffers, c.renderbuffers, c.shaders, c.programs);
}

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
  if (a.wpm > 0) c.wpm = a.wpm;
  return c;
}

platform::input::InputConfig input_config(const AppConfig& c) {
  platform::input::InputConfig ic;
  ic.hid = c.input_hid;
  ic.gpio = c.input_gpio;
  ic.stdin_lines = c.input_stdin;
  ic.hid_config.layout =
      c.layout_variant.empty() ? c.layout : c.layout + "(" + c.layout_variant + ")";
  ic.hid_config.repeat.delay = c.repeat_delay_ms / 1000.0;
  ic.hid_config.repeat.rate = c.repeat_rate_hz;
  ic.gpio_config.chip = c.gpio_chip;
  ic.gpio_config.line = c.gpio_line;
  ic.gpio_config.active_low = c.gpio_active_low;
  ic.gpio_config.button.debounce = c.debounce_ms / 1000.0;
  ic.gpio_config.button.long_press = c.long_press_ms / 1000.0;
  return ic;
}

KioskOptions kiosk_options(const AppConfig& c, bool face_has_blink) {
  KioskOptions o;
  o.queue_capacity = std::size_t(c.queue);
  o.max_chars = std::size_t(c.max_chars);
  o.short_press = c.short_press;
  o.long_press = c.long_press;
  o.blink = c.blink && face_has_blink;
  o.blink_min_s = c.blink_min_s;
  o.blink_max_s = c.blink_max_s;
  return o;
}

platform::caption::CaptionContent caption_of(const KioskFrame& f) {
  const bool typing = !f.typed.empty();
  return {f.spoken, f.typed, typing && f.cursor_on, f.notice};
}

// Everything both display paths share: config, speech, face, state machine, input.
struct Kiosk {
  AppConfig config;
  SpeechPipeline speech;
  PlayableFace face;
  std::unique_ptr<KioskState> state;
  std::optional<platform::input::InputHub> hub;
  platform::input::ScriptSource* script = nullptr;  // owned by the hub
  std::optional<double> script_end;
  // systemd's side (Type=notify, WatchdogSec): a frame made is the kiosk alive.
  platform::service::ServiceNotifier service = platform::service::ServiceNotifier::from_environment(
      [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
  std::optional<KioskMode> said_mode;

  // Feeds the input that is due at `now` to the state machine.
  void pump(double now) {
    platform::InputEvent ev[64];
    for (std::size_t n = hub->poll(now, ev, 64), i = 0; i < n; ++i) state->handle(ev[i], now);
  }

  // After each frame: the watchdog is fed from the frame loop, so a hang anywhere in it (input,
  // drawing, a flip that never comes) stops the pings; the status follows the mode.
  void frame_made(double now, KioskMode mode) {
    service.alive(now);
    if (said_mode == mode) return;
    said_mode = mode;
    service.status(std::string(mode_name(mode)) + ", " + std::to_string(state->spoken_count()) +
                   " said");
  }
  // READY=1 with what the kiosk shows; the next frame puts the mode back in the status line.
  void ready(const std::string& what) {
    service.ready(what);
    said_mode.reset();
  }
};

int run_headless(Kiosk& k, const RunArgs& a) {
  if (a.out.empty()) {
    std::fprintf(stderr, "talkface run: --display headless needs --out FILE.y4m\n");
    return kExitUsage;
  }
  platform::render::SourceOptions so;
  char x = 0, extra = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d%c", &so.width, &x, &so.height, &extra) != 3 || x != 'x' ||
      so.width <= 0 || so.height <= 0 || so.width > 8192 || so.height > 8192) {
    std::fprintf(stderr, "talkface run: --size %s: expected WxH, e.g. 1280x720\n", a.size.c_str());
    return kExitUsage;
  }
  so.fit = k.config.fit == FitMode::Fill ? platform::render::FitMode::Fill
                                         : platform::render::FitMode::Fit;
  auto source = a.renderer == "cpu" ? platform::render::make_cpu_source(k.face.face, so)
                                    : platform::render::make_gl_source(k.face.face, so);
  if (!source) {
    std::fprintf(stderr, "talkface run: %s\n", source.error().message.c_str());
    return kExitDisplay;
  }
  auto caption = platform::caption::CaptionPainter::create(k.config.font, k.config.font_px,
                                                           so.width, so.height);
  if (!caption) {
    std::fprintf(stderr, "talkface run: %s\n", caption.error().message.c_str());
    return kExitData;
  }
  auto video = platform::video::Y4mWriter::open(a.out, so.width, so.height, a.fps);
  if (!video) {
    std::fprintf(stderr, "talkface run: %s\n", video.error().message.c_str());
    return kExitOutput;
  }
  std::fprintf(stderr, "run: headless %dx%d at %d fps, %s -> %s\n", so.width, so.height, a.fps,
               source.value()->description().c_str(), a.out.c_str());
  std::signal(SIGINT, run_headless_on_signal);
  std::signal(SIGTERM, run_headless_on_signal);

  // The contact sheet: a tile every sheet_every seconds, labelled with the time and the mode.
  std::optional<platform::video::TextPainter> label_font;
  std::unique_ptr<platform::video::ContactSheet> sheet;
  if (!a.contact_sheet.empty()) {
    auto p = platform::video::TextPainter::open(platform::video::default_font_path(), 13);
    if (!p) {
      std::fprintf(stderr, "talkface run: %s\n", p.error().message.c_str());
      return kExitData;
    }
    label_font.emplace(std::move(p.value()));
    sheet = std::make_unique<platform::video::ContactSheet>(*label_font, 6, 200);
  }
  const long sheet_step = std::max(1L, std::lround(a.sheet_every * a.fps));
  const long stats_step = a.stats_every > 0 ? std::max(1L, std::lround(a.stats_every * a.fps)) : 0;
  core::FrameSampler sampler(k.face.face.bank);
  core::FrameDescription desc;
  core::ImageRgba8 frame;
  const double last_event = k.script ? k.script->end_time() : 0.0;
  long i = 0;
  for (;; ++i) {
    // Frame i shows time i / fps: a simulated clock, so the same script gives the same video.
    const double t = double(i) / double(a.fps);
    if (g_stop) {
      k.service.stopping();
      std::fprintf(stderr, "run: stopped by a signal at %.2f s\n", t);
      break;
    }
    if (k.script_end ? t >= *k.script_end
                     : (k.script && k.script->finished() && t >= last_event + 1.0 &&
                        k.state->mode() == KioskMode::Idle))
      break;
    if (t >= a.max_seconds) {
      std::fprintf(stderr, "run: stopped at --max-seconds %.0f\n", a.max_seconds);
      break;
    }
    k.pump(t);
    const KioskFrame f = k.state->frame(t);
    if (!sampler.describe(k.face.state(f.sample, f.blink), desc)) {
      std::fprintf(stderr, "talkface run: frame %ld: the sampler refused the keys\n", i);
      return kExitFailure;
    }
    if (auto st = source.value()->render(desc, frame); !st) {
      std::fprintf(stderr, "talkface run: frame %ld: %s\n", i, st.error().message.c_str());
      return kExitDisplay;
    }
    caption.value().paint(caption_of(f));
    platform::caption::composite_caption(caption.value(), frame);
    if (auto st = video.value().write_frame(frame); !st) {
      std::fprintf(stderr, "talkface run: %s\n", st.error().message.c_str());
      return kExitOutput;
    }
    k.frame_made(monotonic_s(), f.mode);
    if (i == 0) k.ready("rendering headless into " + a.out);
    if (stats_step > 0 && i % stats_step == 0) print_stats(i, t, a.renderer == "gles2");
    if (sheet && i % sheet_step == 0 && sheet->tile_count() < 120) {
      char label[64];
      std::snprintf(label, sizeof label, "%.2f s  %s  %s>%s", t, mode_name(f.mode),
                    std::string(core::viseme_name(f.sample.a)).c_str(),
                    std::string(core::viseme_name(f.sample.b)).c_str());
      (void)sheet->add(frame, label);
    }
  }
  if (sheet && sheet->tile_count() > 0) {
    auto img = sheet->compose();
    if (!img || !platform::video::write_png(a.contact_sheet, img.value())) {
      std::fprintf(stderr, "talkface run: %s: contact sheet not written\n",
                   a.contact_sheet.c_str());
      return kExitOutput;
    }
  }
  if (auto st = video.value().close(); !st) {
    std::fprintf(stderr, "talkface run: %s\n", st.error().message.c_str());
    return kExitOutput;
  }
  if (stats_step > 0) print_stats(i, double(i) / double(a.fps), a.renderer == "gles2");
  std::fprintf(
      stderr,
      "run: %ld frames, %zu utterances said, %zu dropped, %llu input events dropped -> %s\n", i,
      k.state->spoken_count(), k.state->dropped(),
      static_cast<unsigned long long>(k.hub->dropped()), a.out.c_str());
  return kExitOk;
}

int run_kms(Kiosk& k, const RunArgs& a) {
  platform::display::KmsOptions ko;
  ko.device = k.config.drm_device;
  if (!k.config.mode.empty()) {
    auto m = platform::display::parse_mode_request(k.config.mode);
    if (!m) {
      std::fprintf(stderr, "talkface run: mode '%s': %s\n", k.config.mode.c_str(),
                   m.error().message.c_str());
      return kExitUsage;
    }
    ko.mode = m.value();
  }
  auto display = platform::display::KmsDisplay::open(ko);
  if (!display) {
    std::fprintf(stderr, "talkface run: %s\n", display.error().message.c_str());
    return kExitDisplay;
  }
  platform::gl::RendererOptions ro;
  ro.fit = k.config.fit == FitMode::Fill ? platform::gl::FitMode::Fill : platform::gl::FitMode::Fit;
  auto renderer =
      platform::gl::Gles2Renderer::create(k.face.face.face, k.face.face.mesh, k.face.face.bank, ro);
  if (!renderer) {
    std::fprintf(stderr, "talkface run: %s\n", renderer.error().message.c_str());
    return kExitDisplay;
  }
  auto overlay = platform::gl::OverlayRenderer::create();
  if (!overlay) {
    std::fprintf(stderr, "talkface run: %s\n", overlay.error().message.c_str());
    return kExitDisplay;
  }
  const int w = display.value().width(), h = display.value().height();
  auto caption = platform::caption::CaptionPainter::create(k.config.font, k.config.font_px, w, h);
  if (!caption) {
    std::fprintf(stderr, "talkface run: %s\n", caption.error().message.c_str());
    return kExitData;
  }
  std::optional<FrameDump> dump;
  if (!a.dump_frames.empty()) {
    auto d = FrameDump::open(a.dump_frames, a.dump_every);
    if (!d) {
      std::fprintf(stderr, "talkface run: %s\n", d.error().message.c_str());
      return kExitOutput;
    }
    dump.emplace(std::move(d.value()));
    std::fprintf(stderr, "run: dumping every %d. frame into %s\n", a.dump_every,
                 a.dump_frames.c_str());
  }
  core::FrameSampler sampler(k.face.face.bank);
  core::FrameDescription desc;
  std::uint64_t refused = 0;
  auto st = display.value().run([&](const platform::display::FrameTiming& ft) {
    // Sample at the predicted flip: what is drawn now is seen then, so speech never drifts.
    const double t = double(ft.predicted_flip_ns) * 1e-9;
    k.pump(monotonic_s());
    const KioskFrame f = k.state->frame(t);
    if (!sampler.describe(k.face.state(f.sample, f.blink), desc)) {
      ++refused;  // counted, not logged per frame; the face is drawn at rest instead
      sampler.describe(
          core::FrameState{std::uint16_t(k.face.key_of_viseme[std::size_t(core::Viseme::CM)]),
                           std::uint16_t(k.face.key_of_viseme[std::size_t(core::Viseme::CM)]), 0},
          desc);
    }
    renderer.value().draw(desc, ft.width, ft.height);
    if (caption.value().paint(caption_of(f))) overlay.value().upload(caption.value().image());
    if (!caption.value().empty())
      overlay.value().draw(0, caption.value().top(), ft.width, ft.height);
    if (dump) dump->frame(ft.index, t, f, ft.width, ft.height);
    k.frame_made(monotonic_s(), f.mode);
    // The callback of frame 1 runs after frame 0's flip: the face is on the screen.
    if (ft.index == 1)
      k.ready("showing the face at " + std::to_string(w) + "x" + std::to_string(h));
    return true;
  });
  const auto stats = display.value().stats();
  // The CRTC is put back when `display` goes out of scope, right after this.
  if (platform::display::KmsDisplay::stop_requested()) {
    k.service.stopping();
    std::fprintf(stderr, "run: stopped by a signal; restoring the display\n");
  }
  std::fprintf(stderr,
               "run: %llu frames, %llu missed vblanks, %zu utterances said, %llu refused frames, "
               "%llu input events "
               "dropped\n",
               static_cast<unsigned long long>(stats.frames),
               static_cast<unsigned long long>(stats.missed_vblanks), k.state->spoken_count(),
               static_cast<unsigned long long>(refused),
               static_cast<unsigned long long>(k.hub->dropped()));
  if (dump)
    std::fprintf(stderr, "run: %llu frames dumped, %llu failed\n",
                 static_cast<unsigned long long>(dump->written()),
                 static_cast<unsigned long long>(dump->failed()));
  if (!st) {
    std::fprintf(stderr, "talkface run: %s\n", st.error().message.c_str());
    return kExitDisplay;
  }
  return kExitOk;  // stopped by SIGINT/SIGTERM: the display restored its CRTC on the way out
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
  app.add_option("--input", a.input, "Input sources, comma-separated: hid, gpio, stdin");
  app.add_option("--layout", a.layout, "Keyboard layout (XKB name: us, de, ...)");
  app.add_option("--gpio-chip", a.gpio_chip, "GPIO chip of the button: name, path or label");
  app.add_option("--gpio-line", a.gpio_line, "GPIO line of the button: offset or name");
  app.add_option("--face", a.face, "Face folder (default: the default face)");
  app.add_option("--data-dir", a.data_dir, "Folder with lexicon.bin and lts.bin");
  app.add_option("--wpm", a.wpm, "Speech rate in words per minute")->check(CLI::Range(60.0, 400.0));
  app.add_option("--script", a.script, "Headless: a timed input script to replay (docs/cli.md)");
  app.add_option("--out", a.out, "Headless: the Y4M video to write");
  app.add_option("--size", a.size, "Headless: frame size WxH")->capture_default_str();
  app.add_option("--fps", a.fps, "Headless: frames per second")
      ->check(CLI::Range(1, 240))
      ->capture_default_str();
  app.add_option("--renderer", a.renderer, "Headless: gles2 or cpu")
      ->check(CLI::IsMember({"gles2", "cpu"}))
      ->capture_default_str();
  app.add_option("--contact-sheet", a.contact_sheet,
                 "Headless: also write a PNG of frames every --sheet-every seconds");
  app.add_option("--sheet-every", a.sheet_every, "Headless: seconds between contact-sheet tiles")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  app.add_option("--max-seconds", a.max_seconds, "Headless: stop after this long at the latest")
      ->check(CLI::Range(0.1, 1e7))
      ->capture_default_str();
  app.add_option("--dump-frames", a.dump_frames,
                 "KMS: write the frames drawn as PPMs (and frames.tsv) into DIR");
  app.add_option("--dump-every", a.dump_every, "KMS: dump every Nth frame")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--stats", a.stats_every,
                 "Headless: print resident memory, GL errors and GL objects every SECONDS")
      ->check(CLI::Range(0.0, 1e6));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  auto config = load_config(a);
  if (!config) {
    std::fprintf(stderr, "talkface run: %s\n", config.error().message.c_str());
    return kExitUsage;
  }
  Kiosk k;
  k.config = std::move(config.value());
  auto speech = SpeechPipeline::load(data_dir(a.data_dir));
  if (!speech) {
    std::fprintf(stderr, "talkface run: %s\n", speech.error().message.c_str());
    return kExitData;
  }
  k.speech = std::move(speech.value());
  auto face = load_playable_face(k.config.face_dir);
  if (!face) {
    std::fprintf(stderr, "talkface run: %s\n", face.error().message.c_str());
    return kExitData;
  }
  k.face = std::move(face.value());
  std::fprintf(stderr, "run: face %s (%zu keys%s), %zu-word lexicon\n", k.face.dir.c_str(),
               k.face.face.face.keys.size(), k.face.blink_key >= 0 ? ", blinks" : "",
               k.speech.lexicon().word_count());

  core::NormalizeOptions norm;
  norm.max_chars = std::size_t(k.config.max_chars);
  core::TimingOptions timing;
  timing.words_per_minute = k.config.wpm;
  k.state = std::make_unique<KioskState>(kiosk_options(k.config, k.face.blink_key >= 0),
                                         [&k, norm, timing](std::string_view text) {
                                           return k.speech.speak(text, norm, timing).track;
                                         });
  auto hub = platform::input::InputHub::create(input_config(k.config));
  if (!hub) {
    std::fprintf(stderr, "talkface run: %s\n", hub.error().message.c_str());
    return kExitUsage;
  }
  k.hub.emplace(std::move(hub.value()));
  if (!a.script.empty()) {
    auto text = platform::read_text_file(a.script);
    if (!text) {
      std::fprintf(stderr, "talkface run: script: %s\n", text.error().message.c_str());
      return kExitData;
    }
    auto script = platform::input::parse_input_script(text.value(), a.script);
    if (!script) {
      std::fprintf(stderr, "talkface run: %s\n", script.error().message.c_str());
      return kExitData;
    }
    k.script_end = script.value().end;
    auto src = std::make_unique<platform::input::ScriptSource>(std::move(script.value()));
    k.script = src.get();
    k.hub->add_source(std::move(src));
  }
  if (k.config.display == DisplayBackend::Headless) return run_headless(k, a);
  const int code = run_kms(k, a);
  if (code == kExitDisplay && k.config.headless_fallback && !a.out.empty()) {
    std::fprintf(stderr, "run: no KMS display; headless_fallback is on: rendering into %s\n",
                 a.out.c_str());
    return run_headless(k, a);
  }
  return code;
}

}  // namespace talkface::app
