// kms_smoke: opens the KMS display, draws a bar sweeping with the predicted flip time for a
// number of frames, and prints what was measured: flip intervals against the mode's period,
// missed vblanks, and how far each frame's real flip was from its prediction. For a real
// display or vkms in the virtual board (there is no DRM device in CI's container); exit
// status 0 when the display ran, 4 when it could not be opened, 1 when the loop failed.
//
//   kms_smoke [--device /dev/dri/card0] [--connector HDMI-A-1] [--mode 1280x720@60]
//             [--api auto|atomic|legacy] [--frames 300] [--slow-every N]

#include <GLES2/gl2.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "display/kms_display.hpp"

using namespace talkface::platform::display;

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: kms_smoke [--device PATH] [--connector NAME] [--mode WxH[@Hz]] "
               "[--api auto|atomic|legacy] [--frames N] [--slow-every N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  KmsOptions o;
  long frames = 300, slow_every = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    const char* v = argv[++i];
    if (a == "--device") o.device = v;
    else if (a == "--connector") o.connector = v;
    else if (a == "--mode") {
      auto r = parse_mode_request(v);
      if (!r) {
        std::fprintf(stderr, "%s\n", r.error().message.c_str());
        return 2;
      }
      o.mode = r.value();
    } else if (a == "--api") {
      if (std::strcmp(v, "auto") == 0) o.api = KmsApi::Automatic;
      else if (std::strcmp(v, "atomic") == 0) o.api = KmsApi::Atomic;
      else if (std::strcmp(v, "legacy") == 0) o.api = KmsApi::Legacy;
      else return usage();
    } else if (a == "--frames") frames = std::strtol(v, nullptr, 10);
    else if (a == "--slow-every") slow_every = std::strtol(v, nullptr, 10);
    else return usage();
  }
  if (frames <= 0) return usage();

  auto opened = KmsDisplay::open(o);
  if (!opened) {
    std::fprintf(stderr, "%s\n", opened.error().message.c_str());
    return 4;
  }
  KmsDisplay& display = opened.value();

  std::int64_t first_flip = 0, prev_predicted = 0, prev_last = 0;
  double err_sum_ms = 0, err_max_ms = 0;
  long on_time = 0, late = 0;
  auto draw = [&](const FrameTiming& t) {
    if (t.index >= 2) {
      // Frame index-1 was predicted for prev_predicted and landed at t.last_flip_ns. (Frame 0
      // goes out with the modeset, whose time is not predicted.)
      const double err_ms = static_cast<double>(t.last_flip_ns - prev_predicted) / 1e6;
      if (std::fabs(err_ms) < static_cast<double>(t.period_ns) / 2e6) {
        ++on_time;
        err_sum_ms += std::fabs(err_ms);
        if (std::fabs(err_ms) > err_max_ms) err_max_ms = std::fabs(err_ms);
      } else {
        ++late;
      }
    }
    if (t.index == 1) first_flip = t.last_flip_ns;
    prev_predicted = t.predicted_flip_ns;
    prev_last = t.last_flip_ns;
    // A bar that crosses the screen once a second at the predicted time: smooth when the
    // prediction is right, even across missed vblanks.
    const double phase = std::fmod(static_cast<double>(t.predicted_flip_ns) / 1e9, 1.0);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST);
    const int bar = t.width / 16 > 0 ? t.width / 16 : 1;
    glScissor(static_cast<int>(phase * (t.width - bar)), 0, bar, t.height);
    glClearColor(0.9f, 0.8f, 0.2f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    if (slow_every > 0 && t.index % static_cast<std::uint64_t>(slow_every) == static_cast<std::uint64_t>(slow_every) - 1)
      std::this_thread::sleep_for(std::chrono::nanoseconds(t.period_ns));  // a slow frame, to see misses
    return true;
  };
  const auto st = display.run(draw, static_cast<std::uint64_t>(frames));
  const KmsStats s = display.stats();
  const double span_s = static_cast<double>(prev_last - first_flip) / 1e9;
  const long intervals = static_cast<long>(s.frames) - 2;
  std::printf("kms_smoke: %s\n", display.description().c_str());
  std::printf("kms_smoke: %llu frames, %s; mean flip interval %.3f ms (mode period %.3f ms); missed vblanks %llu; "
              "prediction error on %ld on-time frames: mean %.3f ms, max %.3f ms; %ld frames late\n",
              static_cast<unsigned long long>(s.frames), display.atomic() ? "atomic" : "legacy",
              intervals > 0 ? span_s * 1e3 / static_cast<double>(intervals) : 0.0,
              static_cast<double>(display.period_ns()) / 1e6, static_cast<unsigned long long>(s.missed_vblanks),
              on_time, on_time > 0 ? err_sum_ms / static_cast<double>(on_time) : 0.0, err_max_ms, late);
  if (!st) {
    std::fprintf(stderr, "%s\n", st.error().message.c_str());
    return 1;
  }
  return 0;
}
