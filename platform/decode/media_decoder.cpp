/// \file media_decoder.cpp
/// The recording through libavformat (demuxing), libavcodec (decoding), libswscale (pictures to
/// RGBA) and libswresample (sound to mono 16-bit at the aligner's rate).

#include "decode/media_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "decode/frame_rotation.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/display.h>
#include <libavutil/pixdesc.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

namespace talkface::platform::decode {

namespace {

std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", s);
  return buf;
}

/// One open demuxer and decoder of one stream; freed in any state of a partial open.
struct Input {
  AVFormatContext* fmt = nullptr;
  AVCodecContext* dec = nullptr;
  AVPacket* pkt = nullptr;
  AVFrame* frame = nullptr;
  int stream = -1;
  bool sent_eof = false;     ///< the decoder was told the stream ended
  double last_packet_s = 0;  ///< the last packet's time read, for a demuxer's error

  Input() = default;
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;
  ~Input() {
    av_frame_free(&frame);
    av_packet_free(&pkt);
    avcodec_free_context(&dec);
    avformat_close_input(&fmt);
  }
  AVStream* st() const { return fmt->streams[stream]; }
  double time_of(std::int64_t pts) const { return double(pts) * av_q2d(st()->time_base); }
};

/// Opens `path`, finds its streams and, unless `type` has none, opens a decoder of the best one.
/// Returns the reason for the error message, or an empty string.
std::string open_input(const std::string& path, AVMediaType type, Input& in) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return "no such file";
  if (std::filesystem::is_directory(status)) return "cannot read: it is a directory";
  if (const int r = avformat_open_input(&in.fmt, path.c_str(), nullptr, nullptr); r < 0) {
    if (r == AVERROR(EACCES)) return "cannot read: permission denied";
    if (r == AVERROR_INVALIDDATA) {
      // An MP4 or MOV whose writer stopped before its index (the moov box, written last
      // unless moved to the front) starts like one and is unreadable without it.
      char head[8] = {};
      std::ifstream(path, std::ios::binary).read(head, sizeof head);
      if (std::memcmp(head + 4, "ftyp", 4) == 0)
        return "an MP4/MOV file without its index (no moov box): cut short before its writer "
               "finished it?";
      return "not a media file FFmpeg's libraries read";
    }
    return "cannot open: " + av_error(r);
  }
  if (const int r = avformat_find_stream_info(in.fmt, nullptr); r < 0)
    return "not a media file FFmpeg's libraries read (" + av_error(r) + ")";
  in.stream = av_find_best_stream(in.fmt, type, -1, -1, nullptr, 0);
  if (in.stream < 0) return type == AVMEDIA_TYPE_VIDEO ? "no video stream" : "no sound track";
  // A song's cover art is a video stream of one picture: not a recording of a speaker.
  if (in.st()->disposition & AV_DISPOSITION_ATTACHED_PIC) {
    in.stream = -1;
    for (unsigned i = 0; i < in.fmt->nb_streams; ++i) {
      const AVStream* s = in.fmt->streams[i];
      if (s->codecpar->codec_type == type && !(s->disposition & AV_DISPOSITION_ATTACHED_PIC)) {
        in.stream = int(i);
        break;
      }
    }
    if (in.stream < 0) return "no video stream (only an attached picture, as cover art)";
  }
  // Only this stream's packets are wanted: the demuxer skips the others' data where it can.
  for (unsigned i = 0; i < in.fmt->nb_streams; ++i)
    if (int(i) != in.stream) in.fmt->streams[i]->discard = AVDISCARD_ALL;
  const AVCodecParameters* par = in.st()->codecpar;
  const char* kind = type == AVMEDIA_TYPE_VIDEO ? "video" : "sound";
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  if (!codec)
    return std::string("the ") + kind + " codec '" + avcodec_get_name(par->codec_id) +
           "' has no decoder in this FFmpeg";
  in.dec = avcodec_alloc_context3(codec);
  in.pkt = av_packet_alloc();
  in.frame = av_frame_alloc();
  if (!in.dec || !in.pkt || !in.frame) return "out of memory";
  if (const int r = avcodec_parameters_to_context(in.dec, par); r < 0)
    return std::string("cannot set up the ") + kind + " decoder: " + av_error(r);
  in.dec->pkt_timebase = in.st()->time_base;
  // A damaged packet is an error, not a concealed picture: make-face would track points through
  // the smear and pick keys from it.
  in.dec->err_recognition |= AV_EF_EXPLODE;
  if (const int r = avcodec_open2(in.dec, codec, nullptr); r < 0)
    return std::string("cannot open the ") + kind + " decoder '" + codec->name +
           "': " + av_error(r);
  return {};
}

/// The next decoded frame of `in` into in.frame: 1, 0 at the end, or an error (a negative
/// AVERROR) with `at_s` the time of the packet that failed.
int decode_next(Input& in, double& at_s) {
  for (;;) {
    const int got = avcodec_receive_frame(in.dec, in.frame);
    if (got == 0) {
      if (in.frame->flags & AV_FRAME_FLAG_CORRUPT || in.frame->decode_error_flags) {
        at_s = in.frame->best_effort_timestamp == AV_NOPTS_VALUE
                   ? 0.0
                   : in.time_of(in.frame->best_effort_timestamp);
        return AVERROR_INVALIDDATA;
      }
      return 1;
    }
    if (got == AVERROR_EOF) return 0;
    if (got != AVERROR(EAGAIN)) return got;
    if (in.sent_eof) return 0;
    const int r = av_read_frame(in.fmt, in.pkt);
    if (r == AVERROR_EOF) {
      in.sent_eof = true;
      avcodec_send_packet(in.dec, nullptr);
      continue;
    }
    if (r < 0) {
      at_s = in.last_packet_s;  // the damage is after the last packet read whole
      return r;
    }
    if (in.pkt->stream_index == in.stream) {
      const std::int64_t ts = in.pkt->pts != AV_NOPTS_VALUE ? in.pkt->pts : in.pkt->dts;
      if (ts != AV_NOPTS_VALUE) in.last_packet_s = in.time_of(ts);
      const int sent = avcodec_send_packet(in.dec, in.pkt);
      if (sent < 0 && sent != AVERROR(EAGAIN)) {
        at_s = ts == AV_NOPTS_VALUE ? 0.0 : in.time_of(ts);
        av_packet_unref(in.pkt);
        return sent;
      }
    }
    av_packet_unref(in.pkt);
  }
}

/// The display matrix's turn as degrees clockwise to apply: 0, 90, 180 or 270.
int rotation_of(const AVStream* st) {
  const auto* m = reinterpret_cast<const std::int32_t*>(
      av_stream_get_side_data(st, AV_PKT_DATA_DISPLAYMATRIX, nullptr));
  if (!m) return 0;
  // av_display_rotation_get: counter-clockwise degrees; FFmpeg's own players turn the other way.
  const double ccw = av_display_rotation_get(m);
  if (std::isnan(ccw)) return 0;
  const long quarter = std::lround(-ccw / 90.0);
  return int(((quarter % 4) + 4) % 4) * 90;
}

/// Seconds from the first frame to the end of the video stream. `own`: the stream's own length
/// was stated, not only the container's (which may be the sound track's).
double duration_of(const Input& in, double origin_s, bool& own) {
  const AVStream* st = in.st();
  own = true;
  if (st->duration != AV_NOPTS_VALUE && st->duration > 0) {
    const std::int64_t start = st->start_time != AV_NOPTS_VALUE ? st->start_time : 0;
    return in.time_of(start + st->duration) - origin_s;
  }
  // Matroska keeps where each track ends in a DURATION tag (HH:MM:SS.nnnnnnnnn, from the
  // segment's start: FFmpeg's muxer writes 1.621 s for 1.6 s of pictures after 21 ms of priming).
  if (const AVDictionaryEntry* e = av_dict_get(st->metadata, "DURATION", nullptr, 0)) {
    int h = 0, m = 0;
    double s = 0;
    if (std::sscanf(e->value, "%d:%d:%lf", &h, &m, &s) == 3)
      return h * 3600.0 + m * 60.0 + s - origin_s;
  }
  own = false;
  if (in.fmt->duration != AV_NOPTS_VALUE) {
    const std::int64_t start = in.fmt->start_time != AV_NOPTS_VALUE ? in.fmt->start_time : 0;
    return double(start + in.fmt->duration) / AV_TIME_BASE - origin_s;
  }
  return 0;
}

}  // namespace

struct MediaDecoder::State {
  std::string path;
  VideoInfo info;
  std::unique_ptr<Input> in;
  std::int64_t origin_pts = 0;  ///< the first frame's pts, in the video stream's time base
  double origin_s = 0;          ///< the same in seconds of the container's clock
  double last_time = -1;        ///< the last frame's time, for frames without a pts
  double scan_end = -1;         ///< where the last frame ends, when the last seek read to the end
  double last_end = 0;          ///< where the last frame read ends
  bool stated_length = false;   ///< info.duration_s is the video stream's own, not the file's
  std::deque<DecodedFrame> pending;  ///< decoded ahead: the first frame at open, a seek's result
  SwsContext* sws = nullptr;
  int sws_key[5] = {};      ///< width, height, format, colour space, range the context was made for
  core::ImageRgba8 stored;  ///< the picture as stored, before the turn

  ~State() { sws_freeContext(sws); }

  core::Error fail(const std::string& reason) const { return core::Error{path + ": " + reason}; }

  core::Status reopen() {
    auto fresh = std::make_unique<Input>();
    if (auto reason = open_input(path, AVMEDIA_TYPE_VIDEO, *fresh); !reason.empty())
      return fail(reason);
    in = std::move(fresh);
    pending.clear();
    last_time = -1;
    return {};
  }

  /// The raw next frame into in->frame: 1, 0 at the end, or the error naming the time.
  core::Result<int> raw_next() {
    double at = 0;
    const int r = decode_next(*in, at);
    if (r >= 0) return r;
    if (r == AVERROR_INVALIDDATA || r == AVERROR(EIO) || r == AVERROR_BUG)
      return fail("corrupt video stream at " + seconds(std::max(0.0, at - origin_s)) + " (" +
                  av_error(r) + ")");
    return fail("cannot read the video stream: " + av_error(r));
  }

  /// in->frame's time from the first frame; frames without a pts follow the last at the rate.
  double time_of_frame() {
    const std::int64_t ts = in->frame->best_effort_timestamp;
    double t;
    if (ts != AV_NOPTS_VALUE)
      t = in->time_of(ts) - origin_s;
    else
      t = last_time < 0 ? 0.0 : last_time + 1.0 / (info.frame_rate > 0 ? info.frame_rate : 25.0);
    last_time = t;
    last_end = t + frame_duration(in->frame);
    return t;
  }

  /// A decoded picture as upright RGBA.
  core::Result<DecodedFrame> convert(const AVFrame* f, double time_s) {
    const int cs = f->colorspace == AVCOL_SPC_UNSPECIFIED
                       ? (f->height >= 720 ? SWS_CS_ITU709 : SWS_CS_ITU601)
                       : int(f->colorspace);
    const int full = f->color_range == AVCOL_RANGE_JPEG ? 1 : 0;
    const int key[5] = {f->width, f->height, f->format, cs, full};
    if (!sws || std::memcmp(key, sws_key, sizeof key) != 0) {
      sws_freeContext(sws);
      // Accurate rounding with full chroma interpolation: media_decoder_test's worst frame comes
      // back at 37.6 dB against what was written instead of 35.9 dB (36.4 with the rounding
      // alone), for 6.7 ms of CPU a 720p frame instead of 4.1 (decode_bench): the keys
      // make-face picks are held to 35 dB against the truth (issue 18's round trip).
      sws = sws_getContext(f->width, f->height, AVPixelFormat(f->format), f->width, f->height,
                           AV_PIX_FMT_RGBA, SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT,
                           nullptr, nullptr, nullptr);
      if (!sws)
        return fail(std::string("cannot convert pictures of format ") +
                    (av_get_pix_fmt_name(AVPixelFormat(f->format))
                         ? av_get_pix_fmt_name(AVPixelFormat(f->format))
                         : "unknown") +
                    " to RGBA");
      sws_setColorspaceDetails(sws, sws_getCoefficients(cs), full,
                               sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
      std::memcpy(sws_key, key, sizeof key);
    }
    DecodedFrame out;
    out.time_s = time_s;
    core::ImageRgba8& target = info.rotation == 0 ? out.image : stored;
    if (target.width != f->width || target.height != f->height)
      target = core::ImageRgba8(f->width, f->height);
    std::uint8_t* dst[4] = {target.pixels.data(), nullptr, nullptr, nullptr};
    const int dst_stride[4] = {4 * f->width, 0, 0, 0};
    sws_scale(sws, f->data, f->linesize, 0, f->height, dst, dst_stride);
    if (info.rotation != 0) out.image = rotate_clockwise(stored, info.rotation);
    return out;
  }

  /// The next frame, converted, or std::nullopt at the end.
  core::Result<std::optional<DecodedFrame>> next() {
    if (!pending.empty()) {
      DecodedFrame f = std::move(pending.front());
      pending.pop_front();
      return std::optional<DecodedFrame>(std::move(f));
    }
    auto r = raw_next();
    if (!r) return r.error();
    if (r.value() == 0) {
      // A file cut short (a copy stopped, a phone's battery) ends without a damaged packet;
      // checked against the video stream's own stated length only (a file's may be its sound
      // track's), with half a second of slack.
      if (stated_length && info.duration_s - last_end > 0.5)
        return fail("the video stream ends at " + seconds(last_end) + ", before the " +
                    seconds(info.duration_s) + " the file states: cut short or damaged");
      return std::optional<DecodedFrame>();
    }
    auto f = convert(in->frame, time_of_frame());
    if (!f) return f.error();
    return std::optional<DecodedFrame>(std::move(f).value());
  }

  /// Positions the cursor on the frame shown at `t` (the first frame for t <= 0): it and the
  /// frames after it come next. Seeks to the key frame at or before t and decodes forward; when
  /// the file cannot seek, or the seek lands after t, it reads from the start instead.
  core::Status seek(double t) {
    t = std::max(t, 0.0);
    const std::int64_t target =
        origin_pts + std::int64_t(std::floor(t / av_q2d(in->st()->time_base)));
    if (av_seek_frame(in->fmt, in->stream, target, AVSEEK_FLAG_BACKWARD) >= 0) {
      avcodec_flush_buffers(in->dec);
      in->sent_eof = false;
      pending.clear();
      last_time = -1;
      return scan_to(t, true);
    }
    if (auto st = reopen(); !st) return st;
    return scan_to(t, false);
  }

  /// How long `f` shows: its packet's duration, else one frame at the average rate.
  double frame_duration(const AVFrame* f) const {
#if LIBAVUTIL_VERSION_INT >= AV_VERSION_INT(57, 30, 100)
    const std::int64_t d = f->duration;
#else
    const std::int64_t d = f->pkt_duration;
#endif
    if (d > 0) return in->time_of(d);
    return 1.0 / (info.frame_rate > 0 ? info.frame_rate : 25.0);
  }

  /// Decodes up to the first frame after t and queues it with the one before it.
  core::Status scan_to(double t, bool seeked) {
    scan_end = -1;
    std::unique_ptr<AVFrame, void (*)(AVFrame*)> held(av_frame_alloc(),
                                                      [](AVFrame* f) { av_frame_free(&f); });
    if (!held) return fail("out of memory");
    double held_time = 0;
    bool have = false;
    for (;;) {
      auto r = raw_next();
      if (!r) return r.error();
      if (r.value() == 0) break;
      const double ft = time_of_frame();
      if (ft > t + 1e-9) {
        if (!have && seeked) {
          // The index had no key frame at or before t: read from the start.
          if (auto st = reopen(); !st) return st;
          return scan_to(t, false);
        }
        if (have) {
          auto a = convert(held.get(), held_time);
          if (!a) return a.error();
          pending.push_back(std::move(a).value());
        }
        auto b = convert(in->frame, ft);
        if (!b) return b.error();
        pending.push_back(std::move(b).value());
        return {};
      }
      av_frame_unref(held.get());
      av_frame_move_ref(held.get(), in->frame);
      held_time = ft;
      have = true;
    }
    if (have) {  // the end came first: t is within the last frame, or after it
      // It shows to its own stated end or the stream's, whichever is later: FFmpeg's Matroska
      // demuxer gives a last frame of a variable rate 1 ms, an MP4 states too short a stream.
      scan_end = std::max(info.duration_s, held_time + frame_duration(held.get()));
      auto a = convert(held.get(), held_time);
      if (!a) return a.error();
      pending.push_back(std::move(a).value());
      return {};
    }
    if (!seeked) return fail("no frames in the video stream");
    if (auto st = reopen(); !st) return st;
    return scan_to(t, false);
  }
};

MediaDecoder::MediaDecoder(std::unique_ptr<State> state) : s_(std::move(state)) {}
MediaDecoder::~MediaDecoder() = default;

const VideoInfo& MediaDecoder::info() const { return s_->info; }

core::Result<std::unique_ptr<MediaDecoder>> MediaDecoder::open(const std::string& path) {
  // FFmpeg's log is process-wide. A damaged stream makes the H.264 decoder print a line per
  // macroblock; every failure comes back to the caller in this library's messages instead.
  av_log_set_level(AV_LOG_FATAL);
  auto s = std::make_unique<State>();
  s->path = path;
  if (auto st = s->reopen(); !st) return st.error();
  const AVStream* vst = s->in->st();
  VideoInfo& info = s->info;
  info.video_codec = avcodec_get_name(vst->codecpar->codec_id);
  const AVRational rate = vst->avg_frame_rate.num > 0 ? vst->avg_frame_rate : vst->r_frame_rate;
  info.frame_rate = rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0.0;
  info.rotation = rotation_of(vst);
  const int ai = av_find_best_stream(s->in->fmt, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  if (ai >= 0) {
    const AVCodecParameters* par = s->in->fmt->streams[ai]->codecpar;
    info.has_audio = true;
    info.audio_rate = par->sample_rate;
    info.audio_codec = avcodec_get_name(par->codec_id);
  }
  // The first frame: it sets the clock's origin and proves the stream decodes.
  auto first = s->raw_next();
  if (!first) return first.error();
  if (first.value() == 0) return s->fail("no frames in the video stream");
  const std::int64_t ts = s->in->frame->best_effort_timestamp;
  s->origin_pts = ts != AV_NOPTS_VALUE ? ts : 0;
  s->origin_s = s->in->time_of(s->origin_pts);
  info.duration_s = duration_of(*s->in, s->origin_s, s->stated_length);
  auto f = s->convert(s->in->frame, s->time_of_frame());
  if (!f) return f.error();
  info.width = f.value().image.width;
  info.height = f.value().image.height;
  s->pending.push_back(std::move(f).value());
  return std::unique_ptr<MediaDecoder>(new MediaDecoder(std::move(s)));
}

core::Result<std::optional<DecodedFrame>> MediaDecoder::next_frame() { return s_->next(); }

core::Status MediaDecoder::rewind() { return s_->seek(0); }

core::Status MediaDecoder::seek(double t) { return s_->seek(t); }

core::Result<platform::SpeechAudio> MediaDecoder::read_audio(int rate) {
  const std::string& path = s_->path;
  if (!s_->info.has_audio) return core::Error{path + ": no sound track"};
  if (rate < 8000 || rate > 192000)
    return core::Error{path + ": a sound rate of " + std::to_string(rate) +
                       " Hz was asked for; 8000-192000 are possible"};
  Input in;
  if (auto reason = open_input(path, AVMEDIA_TYPE_AUDIO, in); !reason.empty())
    return core::Error{path + ": " + reason};
  platform::SpeechAudio out;
  out.sample_rate = rate;
  SwrContext* swr = nullptr;
  std::vector<std::int16_t> buf;
  double start_s = 0;  // the first sound frame's time on the container's clock
  bool started = false;
  AVChannelLayout mono;
  av_channel_layout_default(&mono, 1);
  auto run = [&](const AVFrame* f) -> std::string {
    const int room = swr_get_out_samples(swr, f ? f->nb_samples : 0);
    if (room < 0) return "cannot resample the sound: " + av_error(room);
    buf.resize(std::size_t(room));
    std::uint8_t* dst[1] = {reinterpret_cast<std::uint8_t*>(buf.data())};
    const int got = swr_convert(swr, dst, room,
                                f ? const_cast<const std::uint8_t**>(f->extended_data) : nullptr,
                                f ? f->nb_samples : 0);
    if (got < 0) return "cannot resample the sound: " + av_error(got);
    out.samples.insert(out.samples.end(), buf.begin(), buf.begin() + got);
    return {};
  };
  std::string reason;
  for (;;) {
    double at = 0;
    const int r = decode_next(in, at);
    if (r < 0) {
      reason = r == AVERROR_INVALIDDATA || r == AVERROR(EIO)
                   ? "corrupt sound stream at " + seconds(std::max(0.0, at - s_->origin_s)) + " (" +
                         av_error(r) + ")"
                   : "cannot read the sound stream: " + av_error(r);
      break;
    }
    if (r == 0) break;
    const AVFrame* f = in.frame;
    if (!started) {
      started = true;
      if (f->best_effort_timestamp != AV_NOPTS_VALUE)
        start_s = in.time_of(f->best_effort_timestamp);
      // A layout without channel names (some WAVs, raw PCM) downmixes as the default of its count.
      AVChannelLayout layout;
      if (f->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC)
        av_channel_layout_default(&layout, f->ch_layout.nb_channels);
      else if (const int c = av_channel_layout_copy(&layout, &f->ch_layout); c < 0) {
        reason = "cannot resample the sound: " + av_error(c);
        break;
      }
      const int a = swr_alloc_set_opts2(&swr, &mono, AV_SAMPLE_FMT_S16, rate, &layout,
                                        AVSampleFormat(f->format), f->sample_rate, 0, nullptr);
      av_channel_layout_uninit(&layout);
      const int b = a < 0 ? a : swr_init(swr);
      if (b < 0) {
        reason = "cannot resample the sound: " + av_error(b);
        break;
      }
    }
    if (reason = run(f); !reason.empty()) break;
  }
  if (reason.empty() && swr) reason = run(nullptr);
  swr_free(&swr);
  if (!reason.empty()) return core::Error{path + ": " + reason};
  // Onto the frames' clock: sample 0 plays with the first frame.
  const long shift = std::lround((start_s - s_->origin_s) * rate);
  if (shift > 0)
    out.samples.insert(out.samples.begin(), std::size_t(shift), std::int16_t(0));
  else if (shift < 0)
    out.samples.erase(
        out.samples.begin(),
        out.samples.begin() + std::min<std::ptrdiff_t>(-shift, std::ptrdiff_t(out.samples.size())));
  return out;
}

core::Result<DecodedFrame> frame_at(const std::string& path, double t) {
  auto d = MediaDecoder::open(path);
  if (!d) return d.error();
  // Not against info().duration_s: an MP4's stated length follows its decoding times, which
  // with B-frames at a variable rate end before the last picture does. The frames say.
  MediaDecoder::State& s = *d.value()->s_;
  if (auto st = s.seek(t); !st) return st.error();
  if (s.scan_end >= 0 && t >= s.scan_end - 1e-9)
    return core::Error{path + ": no frame at " + seconds(t) + ": the video lasts " +
                       seconds(s.scan_end)};
  auto f = s.next();
  if (!f) return f.error();
  if (!f.value()) return core::Error{path + ": no frame at " + seconds(t)};
  return std::move(*f.value());
}

}  // namespace talkface::platform::decode
