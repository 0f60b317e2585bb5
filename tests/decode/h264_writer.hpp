#pragma once
// A test's own H.264 writer through libavformat/libavcodec, for what MediaEncoder never writes:
// frames at irregular times (a phone's variable frame rate) and a display matrix (a phone held
// sideways). Errors are test failures (a message, or an empty string when written).

#include <cstdint>
#include <string>
#include <vector>

#include "talkface/core/image.hpp"

namespace talkface::test {

struct H264File {
  std::string format = "mp4";        ///< libavformat's muxer: "mp4", "matroska"
  std::vector<std::int64_t> pts_ms;  ///< each frame's time, milliseconds, increasing
  int gop = 4;                       ///< a key frame every `gop` frames, so that seeks have some
  /// The display matrix, av_display_rotation_set's angle: the degrees clockwise a player turns
  /// the pictures (ffmpeg's command line, checked by hand); 0 for none.
  double display_rotation_cw = 0;
  /// A stereo PCM sound track (16-bit, left and right interleaved) at `audio_rate`, from 0 s;
  /// none when the rate is 0.
  int audio_rate = 0;
  std::vector<std::int16_t> stereo;
};

/// Writes `frames` (all one even size) to `path` at `file.pts_ms`; an error message or "".
std::string write_h264(const std::string& path, const H264File& file,
                       const std::vector<core::ImageRgba8>& frames);

/// A picture whose every frame differs: smooth colour ramps (which H.264 keeps well) and a grey
/// square that moves with `index`, so a frame shown out of place has a low PSNR.
core::ImageRgba8 test_picture(int width, int height, int index);

}  // namespace talkface::test
