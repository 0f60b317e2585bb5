// The test's H.264 writer (h264_writer.hpp): libx264 at a fixed quality, yuv420p through
// libswscale, packets muxed with the frames' own times.

#include "decode/h264_writer.hpp"

#include <algorithm>
#include <cstring>
#include <memory>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/display.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace talkface::test {

namespace {

struct Writer {
  AVFormatContext* oc = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* st = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* pkt = nullptr;
  SwsContext* sws = nullptr;
  ~Writer() {
    if (oc && oc->pb) avio_closep(&oc->pb);
    avformat_free_context(oc);
    avcodec_free_context(&enc);
    av_frame_free(&frame);
    av_packet_free(&pkt);
    sws_freeContext(sws);
  }
  bool drain(bool flushing) {
    for (;;) {
      const int r = avcodec_receive_packet(enc, pkt);
      if (r == AVERROR(EAGAIN) || (flushing && r == AVERROR_EOF)) return true;
      if (r < 0) return false;
      // libx264's packets carry no duration; without one the MP4 muxer's edit list ends at
      // the last frame's start and drops it.
      if (pkt->duration == 0) pkt->duration = 33;
      av_packet_rescale_ts(pkt, enc->time_base, st->time_base);
      pkt->stream_index = st->index;
      if (av_interleaved_write_frame(oc, pkt) < 0) return false;
    }
  }
};

}  // namespace

std::string write_h264(const std::string& path, const H264File& file,
                       const std::vector<core::ImageRgba8>& frames) {
  if (frames.empty() || frames.size() != file.pts_ms.size()) return "frames and times differ";
  const int w = frames[0].width, h = frames[0].height;
  av_log_set_level(AV_LOG_WARNING);  // libx264 prints its settings and statistics at info
  Writer wr;
  if (avformat_alloc_output_context2(&wr.oc, nullptr, file.format.c_str(), path.c_str()) < 0)
    return "no muxer " + file.format;
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  if (!x264) return "no libx264";
  wr.enc = avcodec_alloc_context3(x264);
  wr.frame = av_frame_alloc();
  wr.pkt = av_packet_alloc();
  wr.enc->width = w;
  wr.enc->height = h;
  wr.enc->time_base = AVRational{1, 1000};
  wr.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  wr.enc->gop_size = file.gop;
  wr.enc->colorspace = AVCOL_SPC_SMPTE170M;
  wr.enc->color_range = AVCOL_RANGE_MPEG;
  if (wr.oc->oformat->flags & AVFMT_GLOBALHEADER) wr.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(wr.enc->priv_data, "preset", "veryfast", 0);
  av_opt_set(wr.enc->priv_data, "crf", "18", 0);
  if (avcodec_open2(wr.enc, x264, nullptr) < 0) return "cannot open libx264";
  wr.st = avformat_new_stream(wr.oc, nullptr);
  wr.st->time_base = AVRational{1, 1000};
  avcodec_parameters_from_context(wr.st->codecpar, wr.enc);
  if (file.display_rotation_cw != 0) {
    auto* m = reinterpret_cast<std::int32_t*>(
        av_stream_new_side_data(wr.st, AV_PKT_DATA_DISPLAYMATRIX, 9 * sizeof(std::int32_t)));
    if (!m) return "cannot add the display matrix";
    av_display_rotation_set(m, file.display_rotation_cw);
  }
  AVStream* ast = nullptr;
  if (file.audio_rate > 0) {
    ast = avformat_new_stream(wr.oc, nullptr);
    ast->time_base = AVRational{1, file.audio_rate};
    AVCodecParameters* par = ast->codecpar;
    par->codec_type = AVMEDIA_TYPE_AUDIO;
    par->codec_id = AV_CODEC_ID_PCM_S16LE;
    par->format = AV_SAMPLE_FMT_S16;
    par->sample_rate = file.audio_rate;
    av_channel_layout_default(&par->ch_layout, 2);
    par->bits_per_coded_sample = 16;
    par->block_align = 4;
  }
  wr.frame->format = AV_PIX_FMT_YUV420P;
  wr.frame->width = w;
  wr.frame->height = h;
  if (av_frame_get_buffer(wr.frame, 0) < 0) return "cannot allocate a frame";
  wr.sws = sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, AV_PIX_FMT_YUV420P,
                          SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
  if (avio_open(&wr.oc->pb, path.c_str(), AVIO_FLAG_WRITE) < 0) return "cannot create " + path;
  if (avformat_write_header(wr.oc, nullptr) < 0) return "cannot write the header";
  // The sound first, in packets of 1024 sample pairs: the muxer interleaves them by time.
  for (std::size_t at = 0; ast && at < file.stereo.size() / 2; at += 1024) {
    const std::size_t n = std::min<std::size_t>(1024, file.stereo.size() / 2 - at);
    if (av_new_packet(wr.pkt, int(n * 4)) < 0) return "cannot allocate a packet";
    std::memcpy(wr.pkt->data, file.stereo.data() + 2 * at, n * 4);
    wr.pkt->pts = wr.pkt->dts = std::int64_t(at);
    wr.pkt->duration = std::int64_t(n);
    wr.pkt->stream_index = ast->index;
    av_packet_rescale_ts(wr.pkt, AVRational{1, file.audio_rate}, ast->time_base);
    if (av_interleaved_write_frame(wr.oc, wr.pkt) < 0) return "cannot write the sound";
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (av_frame_make_writable(wr.frame) < 0) return "frame not writable";
    const std::uint8_t* src[4] = {frames[i].pixels.data(), nullptr, nullptr, nullptr};
    const int stride[4] = {4 * w, 0, 0, 0};
    sws_scale(wr.sws, src, stride, 0, h, wr.frame->data, wr.frame->linesize);
    wr.frame->pts = file.pts_ms[i];
    if (avcodec_send_frame(wr.enc, wr.frame) < 0 || !wr.drain(false)) return "cannot encode";
  }
  if (avcodec_send_frame(wr.enc, nullptr) < 0 || !wr.drain(true)) return "cannot flush";
  if (av_write_trailer(wr.oc) < 0) return "cannot write the trailer";
  return {};
}

core::ImageRgba8 test_picture(int width, int height, int index) {
  core::ImageRgba8 img(width, height);
  const int side = height / 4, sx = (index * 7) % (width - side),
            sy = (index * 3) % (height - side);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = img.at(x, y);
      const bool square = x >= sx && x < sx + side && y >= sy && y < sy + side;
      p[0] = square ? 128 : std::uint8_t(40 + 180 * x / width);
      p[1] = square ? 128 : std::uint8_t(40 + 180 * y / height);
      p[2] = square ? 128 : std::uint8_t(60 + (index * 11) % 140);
      p[3] = 255;
    }
  }
  return img;
}

}  // namespace talkface::test
