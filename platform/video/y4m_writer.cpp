/// \file y4m_writer.cpp
/// YUV4MPEG2 writing and parsing, integer RGB to BT.601 YUV 4:2:0.

#include "video/y4m_writer.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

namespace talkface::platform::video {

namespace {

// BT.601 limited range in 8.8 fixed point (the classic integer form of the matrix); the
// rounding term keeps the error within half a code value.
inline std::uint8_t luma(int r, int g, int b) {
  return std::uint8_t(((66 * r + 129 * g + 25 * b + 128) >> 8) + 16);
}
inline std::uint8_t chroma_u(int r, int g, int b) {
  return std::uint8_t(((-38 * r - 74 * g + 112 * b + 128) >> 8) + 128);
}
inline std::uint8_t chroma_v(int r, int g, int b) {
  return std::uint8_t(((112 * r - 94 * g - 18 * b + 128) >> 8) + 128);
}

std::string os_error() { return std::strerror(errno); }

}  // namespace

void rgba_to_yuv420(const core::ImageRgba8& rgba, std::vector<std::uint8_t>& yuv) {
  const int w = rgba.width, h = rgba.height;
  const int cw = (w + 1) / 2, ch = (h + 1) / 2;
  yuv.resize(std::size_t(w) * std::size_t(h) + 2 * std::size_t(cw) * std::size_t(ch));
  std::uint8_t* y_plane = yuv.data();
  std::uint8_t* u_plane = y_plane + std::size_t(w) * std::size_t(h);
  std::uint8_t* v_plane = u_plane + std::size_t(cw) * std::size_t(ch);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* p = rgba.at(0, y);
    std::uint8_t* out = y_plane + std::size_t(y) * std::size_t(w);
    for (int x = 0; x < w; ++x, p += 4) out[x] = luma(p[0], p[1], p[2]);
  }
  for (int cy = 0; cy < ch; ++cy) {
    for (int cx = 0; cx < cw; ++cx) {
      int r = 0, g = 0, b = 0, n = 0;
      for (int dy = 0; dy < 2; ++dy) {
        const int y = 2 * cy + dy;
        if (y >= h) break;
        for (int dx = 0; dx < 2; ++dx) {
          const int x = 2 * cx + dx;
          if (x >= w) break;
          const std::uint8_t* p = rgba.at(x, y);
          r += p[0], g += p[1], b += p[2], ++n;
        }
      }
      // Round the mean of the block, then convert: the JPEG siting puts the chroma sample at the
      // centre of the 2x2 block, which is what the plain mean gives.
      r = (r + n / 2) / n, g = (g + n / 2) / n, b = (b + n / 2) / n;
      u_plane[std::size_t(cy) * std::size_t(cw) + std::size_t(cx)] = chroma_u(r, g, b);
      v_plane[std::size_t(cy) * std::size_t(cw) + std::size_t(cx)] = chroma_v(r, g, b);
    }
  }
}

core::Result<Y4mWriter> Y4mWriter::open(const std::string& path, int width, int height, int fps_num,
                                        int fps_den) {
  if (width <= 0 || height <= 0 || fps_num <= 0 || fps_den <= 0)
    return core::Error{path + ": bad Y4M parameters " + std::to_string(width) + "x" +
                       std::to_string(height) + " at " + std::to_string(fps_num) + "/" +
                       std::to_string(fps_den) + " fps"};
  Y4mWriter w;
  StagedOutput staged(path);
  w.file_.reset(std::fopen(staged.write_path().c_str(), "wb"));
  if (!w.file_) return core::Error{staged.write_path() + ": cannot create: " + os_error()};
  w.staged_ = std::move(staged);
  w.path_ = path;
  w.width_ = width;
  w.height_ = height;
  // XYSCSS and XCOLORRANGE are the extensions ffmpeg writes and reads; Ip = progressive,
  // A1:1 = square pixels.
  if (std::fprintf(w.file_.get(),
                   "YUV4MPEG2 W%d H%d F%d:%d Ip A1:1 C420jpeg XYSCSS=420JPEG XCOLORRANGE=LIMITED\n",
                   width, height, fps_num, fps_den) < 0)
    return core::Error{path + ": cannot write header: " + os_error()};
  return w;
}

core::Status Y4mWriter::write_frame(const core::ImageRgba8& frame) {
  if (!file_) return core::Error{path_ + ": write after close"};
  if (frame.width != width_ || frame.height != height_)
    return core::Error{path_ + ": frame is " + std::to_string(frame.width) + "x" +
                       std::to_string(frame.height) + ", stream is " + std::to_string(width_) +
                       "x" + std::to_string(height_)};
  rgba_to_yuv420(frame, yuv_);
  if (std::fputs("FRAME\n", file_.get()) < 0 ||
      std::fwrite(yuv_.data(), 1, yuv_.size(), file_.get()) != yuv_.size())
    return core::Error{path_ + ": write failed at frame " + std::to_string(frames_) + ": " +
                       os_error()};
  ++frames_;
  return {};
}

core::Status Y4mWriter::close() {
  if (!file_) return {};
  std::FILE* f = file_.release();
  const bool flushed = std::fflush(f) == 0;
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (!flushed || !closed) {
    errno = flushed ? errno : saved;
    return core::Error{path_ + ": cannot finish writing: " + os_error()};
  }
  return staged_.commit();
}

core::Result<Y4mVideo> read_y4m(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Error{path + ": cannot open"};
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t eol = data.find('\n');
  if (data.compare(0, 10, "YUV4MPEG2 ") != 0 || eol == std::string::npos)
    return core::Error{path + ": not a YUV4MPEG2 file"};
  Y4mVideo v;
  std::istringstream header(data.substr(10, eol - 10));
  std::string field;
  while (header >> field) {
    const char tag = field[0];
    const std::string value = field.substr(1);
    if (tag == 'W')
      v.width = std::atoi(value.c_str());
    else if (tag == 'H')
      v.height = std::atoi(value.c_str());
    else if (tag == 'C')
      v.colorspace = value;
    else if (tag == 'F') {
      const auto colon = value.find(':');
      if (colon == std::string::npos) return core::Error{path + ": bad frame rate field " + field};
      v.fps_num = std::atoi(value.substr(0, colon).c_str());
      v.fps_den = std::atoi(value.substr(colon + 1).c_str());
    }
  }
  if (v.width <= 0 || v.height <= 0 || v.fps_num <= 0 || v.fps_den <= 0)
    return core::Error{path + ": header lacks a size or frame rate"};
  if (!v.colorspace.empty() && v.colorspace.rfind("420", 0) != 0)
    return core::Error{path + ": colour space C" + v.colorspace + " is not 4:2:0"};
  const std::size_t cw = std::size_t(v.width + 1) / 2, ch = std::size_t(v.height + 1) / 2;
  const std::size_t frame_bytes = std::size_t(v.width) * std::size_t(v.height) + 2 * cw * ch;
  std::size_t pos = eol + 1;
  while (pos < data.size()) {
    const std::size_t line_end = data.find('\n', pos);
    if (data.compare(pos, 5, "FRAME") != 0 || line_end == std::string::npos)
      return core::Error{path + ": frame " + std::to_string(v.frames.size()) +
                         " lacks its FRAME header"};
    pos = line_end + 1;
    if (data.size() - pos < frame_bytes)
      return core::Error{path + ": frame " + std::to_string(v.frames.size()) + " is truncated"};
    v.frames.emplace_back(data.begin() + std::ptrdiff_t(pos),
                          data.begin() + std::ptrdiff_t(pos + frame_bytes));
    pos += frame_bytes;
  }
  return v;
}

}  // namespace talkface::platform::video
