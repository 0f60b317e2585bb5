#pragma once
/// \file media_decoder.hpp
/// MediaDecoder: the speaker's recording read back for make-face (docs/make-face.md, Decoding):
/// any file FFmpeg's libraries open (MP4 from a phone, Matroska, WebM), its pictures one by one
/// as upright RGBA and its whole sound track as mono 16-bit PCM at the aligner's rate.
///
/// Times. A frame's time is its presentation time (the stream's pts) less the first frame's, so
/// the first frame shows at 0 and a variable frame rate keeps its real spacing. The sound is put
/// on the same clock: sample 0 of read_audio() plays with the first frame (sound before it is
/// dropped, a sound track that starts later is preceded by silence), so that a phone's time in
/// the sound is the time of the frame that shows it. Matroska, for one, starts the pictures
/// after the AAC encoder's priming.
///
/// Rotation. A phone records upright or sideways and says which in a display matrix (MP4's and
/// MOV's track matrix, which libavformat gives as the stream's display-matrix side data); frames
/// come out turned by it, as players show them. Angles are rounded to a quarter turn; a mirrored
/// matrix is shown unmirrored.
///
/// Errors name the file and the reason: missing, unreadable, not a media file, no video stream,
/// a codec without a decoder, a corrupt stream mid-file (with the time of the damage). This
/// header includes no FFmpeg header. Not thread-safe; one decoder per thread.

#include <memory>
#include <optional>
#include <string>

#include "speech/speech_audio.hpp"
#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::decode {

/// What the file holds, as open() found it.
struct VideoInfo {
  int width = 0;     ///< upright, after the rotation
  int height = 0;    ///< upright, after the rotation
  int rotation = 0;  ///< degrees clockwise applied to the stored pictures: 0, 90, 180 or 270
  /// From the first frame to the end of the video stream as the container states it, seconds
  /// (an MP4 with B-frames at a variable rate states it by decoding times, a little short).
  double duration_s = 0;
  double frame_rate = 0;  ///< the stream's average frames per second; information only
  bool has_audio = false;
  int audio_rate = 0;       ///< the sound track's own rate, samples per second; 0 without one
  std::string video_codec;  ///< FFmpeg's name: "h264", "hevc", "vp9", ...
  std::string audio_codec;  ///< "aac", "opus", ...; empty without a sound track
};

/// One picture and when it shows.
struct DecodedFrame {
  double time_s = 0;       ///< presentation time from the first frame's, seconds
  core::ImageRgba8 image;  ///< upright, alpha 255
};

class MediaDecoder {
 public:
  /// Opens `path` and its best video stream (and sound track, when there is one) and checks that
  /// both can be decoded. Errors name the path and the reason.
  static core::Result<std::unique_ptr<MediaDecoder>> open(const std::string& path);
  ~MediaDecoder();
  MediaDecoder(const MediaDecoder&) = delete;
  MediaDecoder& operator=(const MediaDecoder&) = delete;

  const VideoInfo& info() const;

  /// The whole sound track, downmixed to mono 16-bit and resampled to `rate` (swresample), on
  /// the frames' clock (sample 0 plays with the first frame). Reads the file through once more,
  /// independently of the frame cursor. Error naming the file when it has no sound track
  /// ("X: no sound track"), for a rate outside 8,000-192,000, and for a corrupt sound stream.
  core::Result<platform::SpeechAudio> read_audio(int rate = 16000);

  /// The next frame in presentation order, upright, RGBA; std::nullopt after the last. Times come
  /// from the stream's pts, so a variable frame rate is read by time, not index. A stream the
  /// decoder reports damaged is an error naming the file and the time.
  core::Result<std::optional<DecodedFrame>> next_frame();

  /// Back to the first frame: the next next_frame() returns it again.
  core::Status rewind();

  /// Positions the cursor so that next_frame() returns the frame shown at `t` seconds (the last
  /// one whose time is <= t; the first frame for t before it), then the frames after it. Seeks
  /// to the key frame before t and decodes forward; reads from the start where the file cannot
  /// seek. A t past the end leaves the last frame next.
  core::Status seek(double t);

 private:
  friend core::Result<DecodedFrame> frame_at(const std::string& path, double t);
  struct State;
  explicit MediaDecoder(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

/// The frame shown at time `t` seconds (the last frame whose time is <= t; the first frame for a
/// t before it), for `make-face VIDEO --still S`. Seeks to the key frame before t, then decodes
/// forward. Error when t is at or past the end (naming the file, t and the duration), and the
/// errors of open() and next_frame().
core::Result<DecodedFrame> frame_at(const std::string& path, double t);

}  // namespace talkface::platform::decode
