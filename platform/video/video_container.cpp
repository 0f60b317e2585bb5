/// \file video_container.cpp
/// The output container by extension, and the refusals that go with it.

#include "video/video_container.hpp"

#include <cctype>

namespace talkface::platform::video {

namespace {

bool ends_with_nocase(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  const std::string_view tail = s.substr(s.size() - suffix.size());
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(tail[i])) != suffix[i]) return false;
  return true;
}

}  // namespace

VideoContainer container_for_path(std::string_view path) {
  if (ends_with_nocase(path, ".mp4")) return VideoContainer::Mp4;
  if (ends_with_nocase(path, ".mkv")) return VideoContainer::Mkv;
  return VideoContainer::Y4m;
}

std::string_view container_name(VideoContainer c) {
  switch (c) {
    case VideoContainer::Mp4: return "MP4";
    case VideoContainer::Mkv: return "Matroska";
    case VideoContainer::Y4m: break;
  }
  return "Y4M";
}

core::Result<VideoContainer> choose_container(const std::string& path, bool encoder_built) {
  const VideoContainer c = container_for_path(path);
  if (!needs_encoder(c) || encoder_built) return c;
  // The suggestion keeps the user's name, with the extension a build without FFmpeg writes.
  const std::string y4m = path.substr(0, path.size() - 4) + ".y4m";
  return core::Error{path +
                     ": this talkface was built without the video encoder (FFmpeg; "
                     "configured with TALKFACE_ENCODER=off or without libavcodec), so it "
                     "cannot write " +
                     std::string(container_name(c)) + "; write YUV4MPEG2 instead: --out " + y4m +
                     " (the voice goes beside it as a .wav)"};
}

core::Status check_container_size(VideoContainer c, int width, int height) {
  if (!needs_encoder(c) || (width % 2 == 0 && height % 2 == 0)) return {};
  return core::Error{"--size " + std::to_string(width) + "x" + std::to_string(height) + ": " +
                     std::string(container_name(c)) +
                     " video is H.264 in 4:2:0, which needs an even width and height (e.g. " +
                     std::to_string(width + width % 2) + "x" + std::to_string(height + height % 2) +
                     "; a .y4m takes any size)"};
}

}  // namespace talkface::platform::video
