/// \file media_encoder.cpp
/// H.264 + AAC into MP4 or Matroska with libavformat/libavcodec; the voice resampled to 48 kHz
/// with libswresample (AAC at 16 kHz plays, but 48 kHz is what every browser and phone is made
/// for, and the cost is small next to the video).

#include "encode/media_encoder.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "io/output_file.hpp"
#include "video/y4m_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
}

namespace talkface::platform::encode {

namespace {

constexpr int kAudioRate = 48000;

std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

struct MediaEncoder::State {
  EncoderOptions opt;
  std::string path;     ///< what the user named
  StagedOutput staged;  ///< PATH.tmp until finish, removed if it never comes
  AVFormatContext* oc = nullptr;
  AVCodecContext* venc = nullptr;
  AVCodecContext* aenc = nullptr;
  AVStream* vst = nullptr;
  AVStream* ast = nullptr;
  AVFrame* vframe = nullptr;
  AVFrame* aframe = nullptr;
  AVPacket* pkt = nullptr;
  SwrContext* swr = nullptr;
  std::vector<float> pcm;       ///< resampled sound not yet encoded
  std::vector<float> resample;  ///< swr_convert's output buffer, reused
  std::int64_t audio_pts = 0;   ///< 48 kHz samples sent to the encoder
  std::int64_t audio_in = 0;    ///< samples given to write_audio, at the voice's rate
  int frames = 0;
  std::vector<std::uint8_t> yuv;
  bool finished = false;

  ~State() {
    // Without a trailer: avformat_free_context frees the muxer's queued packets and state.
    if (oc && oc->pb) avio_closep(&oc->pb);
    avformat_free_context(oc);
    avcodec_free_context(&venc);
    avcodec_free_context(&aenc);
    av_frame_free(&vframe);
    av_frame_free(&aframe);
    av_packet_free(&pkt);
    swr_free(&swr);
  }

  core::Error fail(const std::string& what, int code) const {
    return core::Error{path + ": " + what + ": " + av_error(code)};
  }

  /// Drains `enc` into the muxer. `flushing`: the encoder was sent the end of its stream.
  core::Status drain(AVCodecContext* enc, AVStream* st, bool flushing) {
    for (;;) {
      const int r = avcodec_receive_packet(enc, pkt);
      if (r == AVERROR(EAGAIN) || (flushing && r == AVERROR_EOF)) return {};
      if (r < 0) return fail("cannot encode", r);
      // libx264's packets carry no duration; the last frame's gives the stream its length.
      if (pkt->duration == 0 && enc == venc) pkt->duration = 1;
      av_packet_rescale_ts(pkt, enc->time_base, st->time_base);
      pkt->stream_index = st->index;
      const int w = av_interleaved_write_frame(oc, pkt);
      if (w < 0) return fail("write failed", w);
      if (oc->pb && oc->pb->error < 0) return fail("write failed", oc->pb->error);
    }
  }

  core::Status send(AVCodecContext* enc, AVStream* st, const AVFrame* frame) {
    const int r = avcodec_send_frame(enc, frame);
    if (r < 0) return fail("cannot encode", r);
    return drain(enc, st, frame == nullptr);
  }

  /// Encodes whole AAC frames of `pcm`; with `last`, the rest too (a shorter last frame).
  core::Status encode_pcm(bool last) {
    const std::size_t n = std::size_t(aenc->frame_size);
    std::size_t done = 0;
    while (pcm.size() - done >= n || (last && done < pcm.size())) {
      const std::size_t take = std::min(n, pcm.size() - done);
      if (const int r = av_frame_make_writable(aframe); r < 0) return fail("cannot encode", r);
      aframe->nb_samples = int(take);
      std::memcpy(aframe->data[0], pcm.data() + done, take * sizeof(float));
      aframe->pts = audio_pts;
      audio_pts += std::int64_t(take);
      done += take;
      if (auto st = send(aenc, ast, aframe); !st) return st;
    }
    pcm.erase(pcm.begin(), pcm.begin() + std::ptrdiff_t(done));
    return {};
  }

  /// Runs `in` (or, with nullptr, swr's buffered tail) through the resampler into `pcm`.
  core::Status resample_into_pcm(const std::int16_t* in, int count) {
    const int room = swr_get_out_samples(swr, count);
    if (room < 0) return fail("cannot resample the voice", room);
    resample.resize(std::size_t(room));
    std::uint8_t* out[] = {reinterpret_cast<std::uint8_t*>(resample.data())};
    const std::uint8_t* src[] = {reinterpret_cast<const std::uint8_t*>(in)};
    const int got = swr_convert(swr, out, room, in ? src : nullptr, count);
    if (got < 0) return fail("cannot resample the voice", got);
    pcm.insert(pcm.end(), resample.begin(), resample.begin() + got);
    return {};
  }
};

MediaEncoder::MediaEncoder(std::unique_ptr<State> state) : s_(std::move(state)) {}
MediaEncoder::~MediaEncoder() = default;

int MediaEncoder::frames_written() const { return s_->frames; }
double MediaEncoder::audio_seconds() const {
  return s_->opt.audio_rate > 0 ? double(s_->audio_in) / s_->opt.audio_rate : 0.0;
}

core::Result<std::unique_ptr<MediaEncoder>> MediaEncoder::open(const std::string& path,
                                                               const EncoderOptions& o) {
  using video::VideoContainer;
  if (o.container == VideoContainer::Y4m)
    return core::Error{path + ": the encoder writes MP4 or Matroska, not Y4M"};
  if (o.width <= 0 || o.height <= 0 || o.width % 2 || o.height % 2 || o.fps <= 0 ||
      o.audio_rate < 0)
    return core::Error{path + ": bad encoder parameters " + std::to_string(o.width) + "x" +
                       std::to_string(o.height) + " at " + std::to_string(o.fps) +
                       " fps (H.264 in 4:2:0 needs an even width and height)"};
  // FFmpeg's log is process-wide: keep libx264's banner and statistics (info level) off the
  // command's stderr, warnings and errors on it.
  av_log_set_level(AV_LOG_WARNING);
  auto s = std::make_unique<State>();
  s->opt = o;
  s->path = path;
  s->staged = StagedOutput(path);
  if (s->staged.straight() && o.container == VideoContainer::Mp4)
    return core::Error{path +
                       ": not a regular file: an MP4 is finished by moving its index to the front "
                       "(faststart), which needs a file it can read back; write a .mkv, which "
                       "streams, or a regular file"};

  const char* format = o.container == VideoContainer::Mp4 ? "mp4" : "matroska";
  if (const int r =
          avformat_alloc_output_context2(&s->oc, nullptr, format, s->staged.write_path().c_str());
      r < 0)
    return s->fail(std::string("cannot make a ") + format + " muxer", r);

  // Video: libx264, yuv420p from the Y4M writer's integer BT.601 conversion, tagged so that
  // players use that matrix (untagged HD is taken as BT.709) and JPEG-style chroma siting.
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (!h264)
    return core::Error{path + ": this FFmpeg has no libx264 encoder (Debian's libavcodec has it)"};
  s->venc = avcodec_alloc_context3(h264);
  s->pkt = av_packet_alloc();
  s->vframe = av_frame_alloc();
  s->aframe = av_frame_alloc();
  if (!s->venc || !s->pkt || !s->vframe || !s->aframe) return s->fail("cannot allocate", ENOMEM);
  AVCodecContext* v = s->venc;
  v->width = o.width;
  v->height = o.height;
  v->time_base = AVRational{1, o.fps};
  v->framerate = AVRational{o.fps, 1};
  v->pix_fmt = AV_PIX_FMT_YUV420P;
  v->gop_size = 2 * o.fps;  // a key frame every 2 s: seeking in a browser stays quick
  v->color_range = AVCOL_RANGE_MPEG;
  v->colorspace = AVCOL_SPC_SMPTE170M;
  v->color_primaries = AVCOL_PRI_BT709;  // the renderer's RGB is sRGB
  v->color_trc = AVCOL_TRC_IEC61966_2_1;
  v->chroma_sample_location = AVCHROMA_LOC_CENTER;
  if (s->oc->oformat->flags & AVFMT_GLOBALHEADER) v->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(v->priv_data, "preset", o.preset.c_str(), 0);
  av_opt_set(v->priv_data, "crf", std::to_string(o.crf).c_str(), 0);
  av_opt_set(v->priv_data, "profile", "high", 0);
  if (const int r = avcodec_open2(v, h264, nullptr); r < 0)
    return s->fail("cannot open the H.264 encoder", r);
  s->vst = avformat_new_stream(s->oc, nullptr);
  if (!s->vst) return s->fail("cannot add the video stream", ENOMEM);
  s->vst->time_base = v->time_base;
  s->vst->avg_frame_rate = v->framerate;
  if (const int r = avcodec_parameters_from_context(s->vst->codecpar, v); r < 0)
    return s->fail("cannot describe the video stream", r);
  s->vframe->format = v->pix_fmt;
  s->vframe->width = v->width;
  s->vframe->height = v->height;
  if (const int r = av_frame_get_buffer(s->vframe, 0); r < 0)
    return s->fail("cannot allocate a frame", r);

  // Sound: FFmpeg's own AAC-LC encoder (LGPL), mono, 48 kHz.
  if (o.audio_rate > 0) {
    const AVCodec* aac = avcodec_find_encoder(AV_CODEC_ID_AAC);
    if (!aac) return core::Error{path + ": this FFmpeg has no AAC encoder"};
    s->aenc = avcodec_alloc_context3(aac);
    if (!s->aenc) return s->fail("cannot allocate", ENOMEM);
    AVCodecContext* a = s->aenc;
    a->sample_fmt = AV_SAMPLE_FMT_FLTP;
    a->sample_rate = kAudioRate;
    av_channel_layout_default(&a->ch_layout, 1);
    a->bit_rate = 96000;
    a->time_base = AVRational{1, kAudioRate};
    if (s->oc->oformat->flags & AVFMT_GLOBALHEADER) a->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (const int r = avcodec_open2(a, aac, nullptr); r < 0)
      return s->fail("cannot open the AAC encoder", r);
    s->ast = avformat_new_stream(s->oc, nullptr);
    if (!s->ast) return s->fail("cannot add the audio stream", ENOMEM);
    s->ast->time_base = a->time_base;
    if (const int r = avcodec_parameters_from_context(s->ast->codecpar, a); r < 0)
      return s->fail("cannot describe the audio stream", r);
    s->aframe->format = a->sample_fmt;
    s->aframe->sample_rate = a->sample_rate;
    s->aframe->nb_samples = a->frame_size;
    if (const int r = av_channel_layout_copy(&s->aframe->ch_layout, &a->ch_layout); r < 0)
      return s->fail("cannot allocate", r);
    if (const int r = av_frame_get_buffer(s->aframe, 0); r < 0)
      return s->fail("cannot allocate a sound frame", r);
    AVChannelLayout mono;
    av_channel_layout_default(&mono, 1);
    if (const int r = swr_alloc_set_opts2(&s->swr, &mono, AV_SAMPLE_FMT_FLT, kAudioRate, &mono,
                                          AV_SAMPLE_FMT_S16, o.audio_rate, 0, nullptr);
        r < 0)
      return s->fail("cannot resample the voice", r);
    if (const int r = swr_init(s->swr); r < 0) return s->fail("cannot resample the voice", r);
  }

  if (const int r = avio_open(&s->oc->pb, s->staged.write_path().c_str(), AVIO_FLAG_WRITE); r < 0)
    return core::Error{s->staged.write_path() + ": cannot create: " + av_error(r)};
  AVDictionary* mux = nullptr;
  if (o.container == VideoContainer::Mp4) av_dict_set(&mux, "movflags", "+faststart", 0);
  const int r = avformat_write_header(s->oc, &mux);
  av_dict_free(&mux);
  if (r < 0) return s->fail("cannot write the header", r);
  return std::unique_ptr<MediaEncoder>(new MediaEncoder(std::move(s)));
}

core::Status MediaEncoder::write_audio(std::span<const std::int16_t> samples) {
  State& s = *s_;
  if (s.finished) return core::Error{s.path + ": write after finish"};
  if (!s.aenc) return core::Error{s.path + ": the file was opened without sound"};
  if (samples.empty()) return {};
  s.audio_in += std::int64_t(samples.size());
  if (auto st = s.resample_into_pcm(samples.data(), int(samples.size())); !st) return st;
  return s.encode_pcm(false);
}

core::Status MediaEncoder::write_frame(const core::ImageRgba8& frame) {
  State& s = *s_;
  if (s.finished) return core::Error{s.path + ": write after finish"};
  if (frame.width != s.opt.width || frame.height != s.opt.height)
    return core::Error{s.path + ": frame is " + std::to_string(frame.width) + "x" +
                       std::to_string(frame.height) + ", stream is " + std::to_string(s.opt.width) +
                       "x" + std::to_string(s.opt.height)};
  video::rgba_to_yuv420(frame, s.yuv);
  if (const int r = av_frame_make_writable(s.vframe); r < 0) return s.fail("cannot encode", r);
  const int w = s.opt.width, h = s.opt.height, cw = w / 2, ch = h / 2;
  const std::uint8_t* plane = s.yuv.data();
  for (int p = 0; p < 3; ++p) {
    const int pw = p == 0 ? w : cw, ph = p == 0 ? h : ch;
    for (int y = 0; y < ph; ++y)
      std::memcpy(s.vframe->data[p] + std::ptrdiff_t(y) * s.vframe->linesize[p],
                  plane + std::size_t(y) * std::size_t(pw), std::size_t(pw));
    plane += std::size_t(pw) * std::size_t(ph);
  }
  s.vframe->pts = s.frames;
  if (auto st = s.send(s.venc, s.vst, s.vframe); !st) return st;
  ++s.frames;
  return {};
}

core::Status MediaEncoder::finish() {
  State& s = *s_;
  if (s.finished) return {};
  if (s.aenc) {
    if (auto st = s.resample_into_pcm(nullptr, 0); !st) return st;
    // The sound lasts as long as the pictures: silence after the voice to the last frame's end.
    const std::int64_t video_end = std::int64_t(s.frames) * kAudioRate / s.opt.fps;
    const std::int64_t have = s.audio_pts + std::int64_t(s.pcm.size());
    if (have < video_end) s.pcm.resize(s.pcm.size() + std::size_t(video_end - have), 0.0f);
    if (auto st = s.encode_pcm(true); !st) return st;
    if (auto st = s.send(s.aenc, s.ast, nullptr); !st) return st;
  }
  if (auto st = s.send(s.venc, s.vst, nullptr); !st) return st;
  // With faststart the trailer reads the file back and moves the index before the data.
  if (const int r = av_write_trailer(s.oc); r < 0) return s.fail("cannot finish the file", r);
  if (s.oc->pb->error < 0) return s.fail("write failed", s.oc->pb->error);
  if (const int r = avio_closep(&s.oc->pb); r < 0) return s.fail("cannot finish writing", r);
  if (auto st = s.staged.commit(); !st) return st;
  s.finished = true;
  return {};
}

}  // namespace talkface::platform::encode
