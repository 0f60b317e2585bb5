#pragma once
/// \file media_encoder.hpp
/// MediaEncoder: RGBA frames and the voice to one MP4 or Matroska file, H.264 (libx264, yuv420p,
/// BT.601 limited range, the Y4M writer's integer conversion) and AAC (FFmpeg's own encoder, at
/// 48 kHz), through FFmpeg's libraries. MP4 is written with `movflags +faststart`: the index is
/// moved to the front when the file is complete, so a browser plays it as it downloads.
///
/// A regular output (or a new one) is written as PATH.tmp beside it and renamed over PATH by
/// finish(); an encoder destroyed before finish(), or a finish() that fails, removes PATH.tmp,
/// so a failed encode leaves nothing half-written and an existing PATH as it was. An output
/// that is not a regular file (a pipe, a terminal) is written straight, never renamed over:
/// Matroska streams there; MP4 cannot (faststart reads the file back and moves its data), so
/// open() refuses it and says to use .mkv.
///
/// This header includes no FFmpeg header. Not thread-safe; one encoder per file. Linking it
/// links x264, which is GPL (packaging/copyright, docs/packaging.md).

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"
#include "video/video_container.hpp"

namespace talkface::platform::encode {

struct EncoderOptions {
  video::VideoContainer container = video::VideoContainer::Mp4;  ///< Mp4 or Mkv
  int width = 0;                                                 ///< even, > 0
  int height = 0;                                                ///< even, > 0
  int fps = 30;                                                  ///< frames per second, > 0
  /// The voice's rate in samples per second (mono 16-bit); 0 for a file without sound.
  int audio_rate = 0;
  /// libx264's constant rate factor: 18 is visually lossless for the face's flat shading, and
  /// keeps a decoded frame well above 30 dB PSNR of the Y4M frame.
  int crf = 18;
  /// libx264's speed preset. On the 720p demo (203 frames, ffmpeg's CLI on its Y4M) "veryfast"
  /// took 3.4 s of CPU against "fast"'s 7.8 s, at 51.4 dB PSNR against 52.8 and a smaller file.
  std::string preset = "veryfast";
};

class MediaEncoder {
 public:
  /// Creates the output (PATH.tmp, or PATH itself when it is not a regular file), opens both
  /// encoders and writes the header. Errors name the path and FFmpeg's reason.
  static core::Result<std::unique_ptr<MediaEncoder>> open(const std::string& path,
                                                          const EncoderOptions& options);
  ~MediaEncoder();
  MediaEncoder(const MediaEncoder&) = delete;
  MediaEncoder& operator=(const MediaEncoder&) = delete;

  /// Appends voice samples (mono, at options.audio_rate), which may come before, between or
  /// after frames: sound and pictures are interleaved by time in the file.
  core::Status write_audio(std::span<const std::int16_t> samples);

  /// Encodes the next frame (frame i shows time i / fps); it must have the stream's size.
  core::Status write_frame(const core::ImageRgba8& frame);

  /// Pads the sound with silence to the end of the last frame, drains both encoders, writes the
  /// index (faststart for MP4) and renames PATH.tmp over PATH. After a failure nothing is left.
  core::Status finish();

  int frames_written() const;
  /// Seconds of sound given to write_audio so far.
  double audio_seconds() const;

 private:
  struct State;
  explicit MediaEncoder(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

}  // namespace talkface::platform::encode
