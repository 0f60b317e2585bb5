#pragma once
/// \file video_container.hpp
/// Which kind of video file `render --out PATH` writes, chosen by the name's extension: `.mp4`
/// and `.mkv` are encoded (H.264 + AAC through FFmpeg, platform/encode), anything else is
/// YUV4MPEG2. Pure, and built in every configuration, so that a build without the encoder can
/// still say why it refuses an `.mp4` (docs/cli.md).

#include <string>
#include <string_view>

#include "talkface/core/result.hpp"

namespace talkface::platform::video {

enum class VideoContainer {
  Y4m,  ///< YUV4MPEG2, raw 4:2:0 frames (the voice goes beside it as a .wav)
  Mp4,  ///< MPEG-4 part 14, H.264 + AAC, index at the front (faststart)
  Mkv,  ///< Matroska, H.264 + AAC
};

/// The container a path's extension names (case-insensitive `.mp4`, `.mkv`); Y4m otherwise,
/// which covers `.y4m` and outputs without an extension such as /dev/null.
VideoContainer container_for_path(std::string_view path);

/// "MP4", "Matroska", "Y4M": for messages.
std::string_view container_name(VideoContainer c);

/// Whether the container needs the encoder (MP4 and Matroska do).
inline bool needs_encoder(VideoContainer c) { return c != VideoContainer::Y4m; }

/// The container for `path`, or, when it needs the encoder and `encoder_built` is false, an
/// error that says the build has none and suggests the `.y4m` beside the path.
core::Result<VideoContainer> choose_container(const std::string& path, bool encoder_built);

/// H.264 in 4:2:0 needs an even width and height: an error naming the size and an even one
/// near it for an encoded container; nothing for Y4M, which takes any size.
core::Status check_container_size(VideoContainer c, int width, int height);

}  // namespace talkface::platform::video
