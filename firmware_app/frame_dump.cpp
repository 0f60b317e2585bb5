#include "frame_dump.hpp"

#include <GLES2/gl2.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "talkface/core/viseme.hpp"
#include "video/png_writer.hpp"

namespace talkface::app {

core::Result<FrameDump> FrameDump::open(const std::string& dir, int every) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return core::Error{"--dump-frames " + dir + ": " + ec.message()};
  FrameDump d;
  d.dir_ = dir;
  d.every_ = std::max(1, every);
  d.tsv_.reset(std::fopen((dir + "/frames.tsv").c_str(), "w"));
  if (!d.tsv_) return core::Error{"--dump-frames " + dir + "/frames.tsv: cannot create"};
  std::fprintf(d.tsv_.get(), "frame\tt_s\tmode\tviseme_a\tviseme_b\tc\ttyped\tspoken\n");
  std::fflush(d.tsv_.get());
  return d;
}

void FrameDump::frame(std::uint64_t index, double t_s, const KioskFrame& f, int width, int height) {
  if (index % std::uint64_t(every_) != 0) return;
  if (image_.width != width || image_.height != height) image_ = core::ImageRgba8(width, height);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image_.pixels.data());
  // GL's rows run bottom-up; PNG's top-down.
  const std::size_t row = std::size_t(width) * 4;
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = image_.pixels.data() + std::size_t(y) * row;
    std::uint8_t* b = image_.pixels.data() + std::size_t(height - 1 - y) * row;
    std::swap_ranges(a, a + row, b);
  }
  for (std::size_t i = 3; i < image_.pixels.size(); i += 4) image_.pixels[i] = 255;  // XRGB: no alpha
  char name[32];
  std::snprintf(name, sizeof name, "/frame-%06llu.png", static_cast<unsigned long long>(index));
  if (!platform::video::write_png(dir_ + name, image_)) {
    ++failed_;
    return;
  }
  ++written_;
  static constexpr const char* kModes[] = {"idle", "typing", "speaking"};
  std::fprintf(tsv_.get(), "%llu\t%.4f\t%s\t%s\t%s\t%.3f\t%.*s\t%.*s\n", static_cast<unsigned long long>(index), t_s,
               kModes[int(f.mode)], std::string(core::viseme_name(f.sample.a)).c_str(),
               std::string(core::viseme_name(f.sample.b)).c_str(), double(f.sample.c), int(f.typed.size()),
               f.typed.data(), int(f.spoken.size()), f.spoken.data());
  std::fflush(tsv_.get());
}

}  // namespace talkface::app
