#include "frame_dump.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "gl/offscreen_target.hpp"
#include "talkface/core/viseme.hpp"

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
  std::fprintf(d.tsv_.get(),
               "frame\tt_s\tmode\tviseme_a\tviseme_b\tc\ttyped\tspoken\ttrack_s\tlast_flip_s\n");
  std::fflush(d.tsv_.get());
  return d;
}

void FrameDump::frame(const platform::display::FrameTiming& t, const KioskFrame& f) {
  const std::uint64_t index = t.index;
  const int width = t.width, height = t.height;
  if (index % std::uint64_t(every_) != 0) return;
  platform::gl::read_bound_framebuffer(width, height, image_);  // the back buffer, top row first
  // Binary PPM, not PNG: no deflate on the frame path, which under qemu's TCG costs a large
  // part of a frame; the host converts what it wants to look at.
  char name[32];
  std::snprintf(name, sizeof name, "/frame-%06llu.ppm", static_cast<unsigned long long>(index));
  std::unique_ptr<std::FILE, FileCloser> f_out(std::fopen((dir_ + name).c_str(), "wb"));
  if (!f_out) {
    ++failed_;
    return;
  }
  std::fprintf(f_out.get(), "P6\n%d %d\n255\n", width, height);
  rgb_.resize(std::size_t(width) * std::size_t(height) * 3);
  for (std::size_t i = 0, j = 0; i < image_.pixels.size(); i += 4, j += 3) {
    rgb_[j] = image_.pixels[i];
    rgb_[j + 1] = image_.pixels[i + 1];
    rgb_[j + 2] = image_.pixels[i + 2];
  }
  if (std::fwrite(rgb_.data(), 1, rgb_.size(), f_out.get()) != rgb_.size() ||
      std::fclose(f_out.release()) != 0) {
    ++failed_;
    return;
  }
  ++written_;
  // Not speaking: no track time ("-"); before the first flip: none either.
  char track[24] = "-", flip[24] = "-";
  if (f.mode == KioskMode::Speaking) std::snprintf(track, sizeof track, "%.4f", f.track_s);
  if (t.last_flip_ns > 0) std::snprintf(flip, sizeof flip, "%.4f", double(t.last_flip_ns) * 1e-9);
  std::fprintf(tsv_.get(), "%llu\t%.4f\t%s\t%s\t%s\t%.3f\t%.*s\t%.*s\t%s\t%s\n",
               static_cast<unsigned long long>(index), t.clock_s, mode_name(f.mode),
               std::string(core::viseme_name(f.sample.keys[0].viseme)).c_str(),
               std::string(core::viseme_name(second_key(f.sample).viseme)).c_str(),
               double(second_key(f.sample).weight), int(f.typed.size()), f.typed.data(),
               int(f.spoken.size()), f.spoken.data(), track, flip);
  std::fflush(tsv_.get());
}

}  // namespace talkface::app
