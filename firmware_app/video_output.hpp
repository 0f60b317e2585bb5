#pragma once
/// \file video_output.hpp
/// The video file `render` writes, whichever container its --out names (video_container.hpp):
/// YUV4MPEG2 through Y4mWriter (the voice then goes beside it as F.wav), or MP4/Matroska with
/// the voice inside through platform/encode's MediaEncoder, in builds that have it
/// (TALKFACE_HAS_ENCODER).

#include <memory>
#include <string>

#include "speech/speech_audio.hpp"
#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "video/video_container.hpp"

namespace talkface::app {

/// Whether this build has the MP4/MKV encoder.
bool encoder_built();

class VideoOutput {
 public:
  virtual ~VideoOutput() = default;
  virtual core::Status write_frame(const core::ImageRgba8& frame) = 0;
  /// Completes the file. A VideoOutput destroyed without it leaves no half-written encoded
  /// file (the Y4M writer writes straight, as before).
  virtual core::Status finish() = 0;
};

/// Opens `path` as `container`, `width` x `height` at `fps`; an encoded container carries
/// `voice` (none when it has no samples). The container must be one this build can write
/// (choose_container). `crf` is libx264's constant rate factor (encoded containers only).
core::Result<std::unique_ptr<VideoOutput>> open_video_output(
    platform::video::VideoContainer container, const std::string& path, int width, int height,
    int fps, const platform::SpeechAudio& voice, int crf = 18);

}  // namespace talkface::app
