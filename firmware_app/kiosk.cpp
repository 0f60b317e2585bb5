/// \file kiosk.cpp
/// Kiosk: input pump, script end, service notifications; config to component settings; stats.

#include "kiosk.hpp"

#include <unistd.h>

#include <cstdio>

#include "gl/gl_handles.hpp"

namespace talkface::app {

void Kiosk::pump(double now) {
  platform::InputEvent ev[64];
  for (std::size_t n = hub->poll(now, ev, 64), i = 0; i < n; ++i) state->handle(ev[i], now);
}

bool Kiosk::script_over(double t) const {
  if (script_end) return t >= *script_end;
  return script && script->finished() && t >= script->end_time() + 1.0 &&
         state->mode() == KioskMode::Idle;
}

void Kiosk::frame_made(double now, KioskMode mode) {
  service.alive(now);
  if (said_mode == mode) return;
  said_mode = mode;
  service.status(std::string(mode_name(mode)) + ", " + std::to_string(state->spoken_count()) +
                 " said");
}

void Kiosk::ready(const std::string& what) {
  service.ready(what);
  said_mode.reset();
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
  o.coarticulation = c.coarticulation;
  return o;
}

platform::caption::CaptionContent caption_of(const KioskFrame& f) {
  const bool typing = !f.typed.empty();
  return {f.spoken, f.typed, typing && f.cursor_on, f.notice};
}

void print_stats(std::uint64_t frame, double t, bool gl) {
  long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = -1;
    std::fclose(f);
  }
  const long rss_kb = resident * (sysconf(_SC_PAGESIZE) / 1024);
  const auto n = static_cast<unsigned long long>(frame);
  if (!gl) {
    std::fprintf(stderr, "stats: frame %llu t %.2f rss_kb %ld\n", n, t, rss_kb);
    return;
  }
  const std::string errors = platform::gl::take_gl_errors();
  const auto c = platform::gl::count_gl_objects();
  std::fprintf(stderr,
               "stats: frame %llu t %.2f rss_kb %ld gl_errors %s gl_objects %d (textures %d "
               "buffers %d framebuffers %d renderbuffers %d shaders %d programs %d)\n",
               n, t, rss_kb, errors.empty() ? "none" : errors.c_str(), c.total(), c.textures,
               c.buffers, c.framebuffers, c.renderbuffers, c.shaders, c.programs);
}

}  // namespace talkface::app
