/// \file video_output.cpp
/// Y4M or, with the encoder built, MP4/Matroska behind one interface for `render`.

#include "video_output.hpp"

#include <utility>

#include "video/y4m_writer.hpp"
#ifdef TALKFACE_HAS_ENCODER
#include "encode/media_encoder.hpp"
#endif

namespace talkface::app {

namespace {

class Y4mOutput final : public VideoOutput {
 public:
  explicit Y4mOutput(platform::video::Y4mWriter w) : w_(std::move(w)) {}
  core::Status write_frame(const core::ImageRgba8& frame) override { return w_.write_frame(frame); }
  core::Status finish() override { return w_.close(); }

 private:
  platform::video::Y4mWriter w_;
};

#ifdef TALKFACE_HAS_ENCODER
class EncodedOutput final : public VideoOutput {
 public:
  explicit EncodedOutput(std::unique_ptr<platform::encode::MediaEncoder> e) : e_(std::move(e)) {}
  core::Status write_frame(const core::ImageRgba8& frame) override {
    return e_->write_frame(frame);
  }
  core::Status finish() override { return e_->finish(); }

 private:
  std::unique_ptr<platform::encode::MediaEncoder> e_;
};
#endif

}  // namespace

bool encoder_built() {
#ifdef TALKFACE_HAS_ENCODER
  return true;
#else
  return false;
#endif
}

core::Result<std::unique_ptr<VideoOutput>> open_video_output(
    platform::video::VideoContainer container, const std::string& path, int width, int height,
    int fps, const platform::SpeechAudio& voice, int crf) {
  if (container == platform::video::VideoContainer::Y4m) {
    auto w = platform::video::Y4mWriter::open(path, width, height, fps);
    if (!w) return w.error();
    return std::unique_ptr<VideoOutput>(new Y4mOutput(std::move(w.value())));
  }
#ifdef TALKFACE_HAS_ENCODER
  platform::encode::EncoderOptions o;
  o.container = container;
  o.width = width;
  o.height = height;
  o.fps = fps;
  o.crf = crf;
  o.audio_rate = voice.samples.empty() ? 0 : voice.sample_rate;
  auto e = platform::encode::MediaEncoder::open(path, o);
  if (!e) return e.error();
  // The whole voice is known before the first frame; the muxer interleaves it by time.
  if (o.audio_rate > 0)
    if (auto st = e.value()->write_audio(voice.samples); !st) return st.error();
  return std::unique_ptr<VideoOutput>(new EncodedOutput(std::move(e.value())));
#else
  (void)voice;
  (void)crf;
  return core::Error{path + ": this build has no encoder for " +
                     std::string(platform::video::container_name(container))};
#endif
}

}  // namespace talkface::app
