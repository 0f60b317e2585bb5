// decode_bench: how fast make-face reads a one-minute 720p recording (docs/make-face.md,
// Decoding). Writes a 60 s 1280x720 30 fps H.264 + AAC MP4 with the project's MediaEncoder
// (moving, textured pictures and a tone; kept in the temporary folder and reused), then times
// MediaDecoder: open, every frame to RGBA, the sound to 16 kHz mono, frame_at in the middle and
// near the end, and the quarter turn of a phone's portrait frame. Prints wall and CPU time.
//
//   decode_bench [FILE.mp4]   (default: $TMPDIR/talkface_decode_bench_720p60s.mp4)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "decode/frame_rotation.hpp"
#include "decode/media_decoder.hpp"
#include "encode/media_encoder.hpp"

namespace {

using namespace talkface;
namespace decode = platform::decode;

constexpr int kW = 1280, kH = 720, kFps = 30, kSeconds = 60;

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  double wall_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  }
  double cpu_s() const { return double(std::clock() - cpu) / CLOCKS_PER_SEC; }
};

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "decode_bench: %s\n", message.c_str());
  std::exit(1);
}

// A picture with something for the encoder to spend bits on: a fixed noise texture (like
// skin and hair under a camera's grain), moving ramps and a moving disc.
core::ImageRgba8 picture(int i, const std::vector<std::uint8_t>& noise) {
  core::ImageRgba8 img(kW, kH);
  const double cx = kW / 2 + 300 * std::sin(i * 0.05), cy = kH / 2 + 150 * std::cos(i * 0.07);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      std::uint8_t* p = img.at(x, y);
      const int n = noise[std::size_t((y * kW + x + i * 3) % int(noise.size()))];
      const bool disc = (x - cx) * (x - cx) + (y - cy) * (y - cy) < 120 * 120;
      p[0] = std::uint8_t(disc ? 200 : (x + i * 4) % 256 / 2 + n / 4);
      p[1] = std::uint8_t(disc ? 150 : y * 255 / kH / 2 + n / 4);
      p[2] = std::uint8_t(disc ? 120 : 90 + n / 3);
      p[3] = 255;
    }
  return img;
}

void write_recording(const std::string& path) {
  std::printf("writing %s: %d s of %dx%d at %d fps with MediaEncoder ...\n", path.c_str(), kSeconds,
              kW, kH, kFps);
  std::fflush(stdout);
  const Clock c;
  platform::encode::EncoderOptions o;
  o.width = kW, o.height = kH, o.fps = kFps, o.audio_rate = 48000;
  auto e = platform::encode::MediaEncoder::open(path, o);
  if (!e) die(e.error().message);
  std::vector<std::uint8_t> noise(std::size_t(kW) * 61);
  std::uint32_t seed = 1;
  for (auto& v : noise) v = std::uint8_t((seed = seed * 1664525u + 1013904223u) >> 24);
  std::vector<std::int16_t> pcm(48000 / kFps);
  for (int i = 0; i < kSeconds * kFps; ++i) {
    for (std::size_t k = 0; k < pcm.size(); ++k)
      pcm[k] = std::int16_t(8000 * std::sin(2 * M_PI * 440 * double(i * 1600 + int(k)) / 48000));
    if (auto st = e.value()->write_audio(pcm); !st) die(st.error().message);
    if (auto st = e.value()->write_frame(picture(i, noise)); !st) die(st.error().message);
  }
  if (auto st = e.value()->finish(); !st) die(st.error().message);
  std::printf("  written in %.1f s wall, %.1f s CPU, %.1f MB\n", c.wall_s(), c.cpu_s(),
              double(std::filesystem::file_size(path)) / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path =
      argc > 1
          ? argv[1]
          : (std::filesystem::temp_directory_path() / "talkface_decode_bench_720p60s.mp4").string();
  if (!std::filesystem::exists(path)) write_recording(path);

  Clock c;
  auto d = decode::MediaDecoder::open(path);
  if (!d) die(d.error().message);
  const decode::VideoInfo& info = d.value()->info();
  std::printf("%s: %dx%d %s, %.3f s at %.2f fps, sound %s at %d Hz\n", path.c_str(), info.width,
              info.height, info.video_codec.c_str(), info.duration_s, info.frame_rate,
              info.audio_codec.c_str(), info.audio_rate);
  std::printf("open (with the first frame):   %8.1f ms wall %8.1f ms CPU\n", 1e3 * c.wall_s(),
              1e3 * c.cpu_s());

  c = Clock{};
  int frames = 0;
  for (;;) {
    auto f = d.value()->next_frame();
    if (!f) die(f.error().message);
    if (!f.value()) break;
    ++frames;
  }
  const double all_wall = c.wall_s(), all_cpu = c.cpu_s();
  std::printf(
      "every frame to RGBA (%d):    %8.2f s wall %8.2f s CPU: %.0f frames/s wall, %.2f ms CPU a "
      "frame, %.1fx real time\n",
      frames, all_wall, all_cpu, frames / all_wall, 1e3 * all_cpu / frames,
      info.duration_s / all_wall);

  c = Clock{};
  auto a = d.value()->read_audio(16000);
  if (!a) die(a.error().message);
  std::printf("the sound to 16 kHz mono:      %8.1f ms wall %8.1f ms CPU (%.3f s of sound)\n",
              1e3 * c.wall_s(), 1e3 * c.cpu_s(), a.value().duration());

  for (const double t : {30.0, 59.5}) {
    c = Clock{};
    auto f = decode::frame_at(path, t);
    if (!f) die(f.error().message);
    std::printf("frame_at(%.1f) (open + seek): %8.1f ms wall %8.1f ms CPU (frame at %.3f s)\n", t,
                1e3 * c.wall_s(), 1e3 * c.cpu_s(), f.value().time_s);
  }

  const core::ImageRgba8 frame(kW, kH);
  c = Clock{};
  constexpr int kTurns = 50;
  for (int i = 0; i < kTurns; ++i) {
    const auto turned = decode::rotate_clockwise(frame, 90);
    if (turned.width != kH) die("bad turn");
  }
  std::printf("a quarter turn of a 1280x720 frame: %.2f ms CPU\n", 1e3 * c.cpu_s() / kTurns);
  return 0;
}
