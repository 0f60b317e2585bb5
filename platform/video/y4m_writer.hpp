#pragma once
/// \file y4m_writer.hpp
/// Y4mWriter: RGBA frames to a YUV4MPEG2 file (4:2:0, chroma sited as JPEG/MPEG-1 between the
/// four luma samples it covers, BT.601 limited range), which mpv, ffplay and ffmpeg play and
/// convert as they are. read_y4m parses such a file back, for tests and tools.
///
/// The conversion is integer-only, so the same frames give the same bytes on every machine.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "io/output_file.hpp"
#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::video {

/// Converts RGBA (alpha ignored) to planar Y, U, V of 4:2:0: Y is width x height, U and V are
/// ceil(width/2) x ceil(height/2), each chroma sample the mean of up to four pixels. `yuv` is
/// resized to the three planes one after another.
void rgba_to_yuv420(const core::ImageRgba8& rgba, std::vector<std::uint8_t>& yuv);

/// Writes one Y4M stream. Not thread-safe; one writer per file.
class Y4mWriter {
 public:
  /// Writes the stream header to `path`, under PATH.tmp until close() (platform/io's
  /// StagedOutput: a writer dropped unclosed, or one whose close fails, leaves PATH as it was;
  /// a FIFO or device is written straight). Width, height and the frame rate fps_num/fps_den
  /// must be positive.
  static core::Result<Y4mWriter> open(const std::string& path, int width, int height, int fps_num,
                                      int fps_den = 1);

  /// Appends a frame of exactly the stream's size. Reuses an internal buffer: no allocation after
  /// the first frame.
  core::Status write_frame(const core::ImageRgba8& frame);

  /// Flushes, closes and renames the file into place; reports a write error the OS noticed late
  /// (full disk). Idempotent. The destructor of an unclosed writer removes what it wrote.
  core::Status close();

  int frames_written() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  StagedOutput staged_;  // before file_, so it is destroyed after the file is closed
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string path_;
  int width_ = 0;
  int height_ = 0;
  int frames_ = 0;
  std::vector<std::uint8_t> yuv_;
};

/// A parsed Y4M file: header fields and the raw 4:2:0 planes of every frame.
struct Y4mVideo {
  int width = 0;
  int height = 0;
  int fps_num = 0;
  int fps_den = 0;
  std::string colorspace;                         ///< the C parameter, e.g. "420jpeg"
  std::vector<std::vector<std::uint8_t>> frames;  ///< each Y then U then V
};

/// Parses a 4:2:0 Y4M file, checking the header and that every frame is complete.
core::Result<Y4mVideo> read_y4m(const std::string& path);

}  // namespace talkface::platform::video
