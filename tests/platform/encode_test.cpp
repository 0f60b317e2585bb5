// The MP4/MKV encoder (platform/encode): `talkface render --out F.mp4` and `.mkv` end to end,
// read back and decoded with FFmpeg's libraries: one H.264 (yuv420p) and one AAC stream of
// equal length, the frame count of the Y4M of the same render, decoded frames within 30 dB PSNR
// of its frames, the MP4's index at the front; Matroska straight into a pipe; and a failed
// encode (a file size limit hit mid-way, a wrong frame, an encoder dropped unfinished) leaving
// no file and an existing one as it was.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "encode/media_encoder.hpp"
#include "video/y4m_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

namespace {

namespace fs = std::filesystem;
namespace encode = talkface::platform::encode;
namespace video = talkface::platform::video;

const char* kSentence = "Hello there, how are you today?";

std::string bin() {
  const char* env = std::getenv("TALKFACE_TEST_BIN");
  return env && *env ? env : TALKFACE_BIN;
}
std::string assets() { return TALKFACE_BUILD_ASSETS_DIR; }

fs::path scratch() { return talkface::test::scratch_dir("encode_test"); }

// Runs `cmd` through sh, stderr to `err`; returns the exit code.
int sh(const std::string& cmd, const fs::path& err) {
  const std::string full = "( " + cmd + " ) > /dev/null 2> '" + err.string() + "'";
  const int status = std::system(full.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string render_args(const fs::path& out) {
  // The CPU renderer needs no EGL; 320x240 keeps the encode short.
  return "'" + bin() + "' render --renderer cpu --size 320x240 --fps 25 --data-dir '" + assets() +
         "' --text \"" + kSentence + "\" --out '" + out.string() + "'";
}

using talkface::test::slurp;

// What FFmpeg's libraries read back from a file: both streams decoded to the end.
struct Decoded {
  std::string error;  // empty when it was read
  std::string video_codec, audio_codec;
  int width = 0, height = 0;
  AVPixelFormat pix_fmt = AV_PIX_FMT_NONE;
  int frames = 0;
  double video_seconds = 0;  // from the first frame's time to the last one's end
  std::int64_t audio_samples = 0;
  int audio_rate = 0;
  std::vector<std::vector<std::uint8_t>> planes;  // every frame's Y, U, V packed, as read_y4m
};

Decoded decode(const std::string& path) {
  Decoded d;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) {
    d.error = path + ": cannot open";
    return d;
  }
  avformat_find_stream_info(fmt, nullptr);
  const int vi = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const int ai = av_find_best_stream(fmt, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  AVCodecContext* dec[2] = {nullptr, nullptr};
  for (int k = 0; k < 2; ++k) {
    const int i = k == 0 ? vi : ai;
    if (i < 0) continue;
    const AVCodecParameters* par = fmt->streams[i]->codecpar;
    const AVCodec* c = avcodec_find_decoder(par->codec_id);
    dec[k] = avcodec_alloc_context3(c);
    avcodec_parameters_to_context(dec[k], par);
    if (avcodec_open2(dec[k], c, nullptr) < 0) d.error = "cannot open a decoder";
    (k == 0 ? d.video_codec : d.audio_codec) = avcodec_get_name(par->codec_id);
  }
  AVPacket* pkt = av_packet_alloc();
  AVFrame* f = av_frame_alloc();
  std::int64_t first = 0;
  auto receive = [&](int k) {
    while (avcodec_receive_frame(dec[k], f) >= 0) {
      if (k == 1) {
        d.audio_samples += f->nb_samples;
        d.audio_rate = f->sample_rate;
        continue;
      }
      d.width = f->width, d.height = f->height, d.pix_fmt = AVPixelFormat(f->format);
      const AVRational tb = fmt->streams[vi]->time_base, rate = fmt->streams[vi]->avg_frame_rate;
      // From the first frame's time: Matroska starts the pictures after the AAC priming
      // (1024 samples), MP4's edit list starts both at 0.
      if (d.frames == 0) first = f->best_effort_timestamp;
      d.video_seconds = double(f->best_effort_timestamp - first) * av_q2d(tb) + 1.0 / av_q2d(rate);
      ++d.frames;
      std::vector<std::uint8_t> p;
      for (int pl = 0; pl < 3; ++pl) {
        const int w = pl ? f->width / 2 : f->width, h = pl ? f->height / 2 : f->height;
        for (int y = 0; y < h; ++y)
          p.insert(p.end(), f->data[pl] + std::ptrdiff_t(y) * f->linesize[pl],
                   f->data[pl] + std::ptrdiff_t(y) * f->linesize[pl] + w);
      }
      d.planes.push_back(std::move(p));
    }
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    const int k = pkt->stream_index == vi ? 0 : pkt->stream_index == ai ? 1 : -1;
    if (k >= 0 && dec[k] && avcodec_send_packet(dec[k], pkt) >= 0) receive(k);
    av_packet_unref(pkt);
  }
  for (int k = 0; k < 2; ++k)
    if (dec[k] && avcodec_send_packet(dec[k], nullptr) >= 0) receive(k);
  av_frame_free(&f);
  av_packet_free(&pkt);
  avcodec_free_context(&dec[0]);
  avcodec_free_context(&dec[1]);
  avformat_close_input(&fmt);
  return d;
}

// PSNR of two 8-bit buffers of one size.
double psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    se += double(int(a[i]) - int(b[i])) * (int(a[i]) - int(b[i]));
  const double mse = se / double(a.size());
  return mse == 0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

// The order of an MP4's top-level boxes ("ftyp", "moov", "mdat", ...).
std::vector<std::string> top_level_boxes(const std::string& bytes) {
  std::vector<std::string> boxes;
  std::size_t at = 0;
  while (at + 8 <= bytes.size()) {
    std::uint64_t size = (std::uint64_t(std::uint8_t(bytes[at])) << 24) |
                         (std::uint64_t(std::uint8_t(bytes[at + 1])) << 16) |
                         (std::uint64_t(std::uint8_t(bytes[at + 2])) << 8) |
                         std::uint8_t(bytes[at + 3]);
    boxes.push_back(bytes.substr(at + 4, 4));
    if (size == 1 && at + 16 <= bytes.size()) {
      size = 0;
      for (int i = 0; i < 8; ++i) size = (size << 8) | std::uint8_t(bytes[at + 8 + std::size_t(i)]);
    }
    if (size < 8) break;
    at += size;
  }
  return boxes;
}

// The Y4M of the same render, the reference the encoded files are compared with.
const video::Y4mVideo& reference() {
  static const video::Y4mVideo v = [] {
    const fs::path y4m = scratch() / "ref.y4m";
    EXPECT_EQ(sh(render_args(y4m), scratch() / "ref.err"), 0) << slurp(scratch() / "ref.err");
    auto r = video::read_y4m(y4m.string());
    EXPECT_TRUE(r.ok()) << r.error().message;
    return r.ok() ? r.value() : video::Y4mVideo{};
  }();
  return v;
}

void expect_matches_reference(const Decoded& d) {
  const video::Y4mVideo& ref = reference();
  ASSERT_TRUE(d.error.empty()) << d.error;
  ASSERT_FALSE(ref.frames.empty());
  EXPECT_EQ(d.video_codec, "h264");
  EXPECT_EQ(d.audio_codec, "aac");
  EXPECT_EQ(d.pix_fmt, AV_PIX_FMT_YUV420P);
  EXPECT_EQ(d.width, 320);
  EXPECT_EQ(d.height, 240);
  EXPECT_EQ(d.frames, int(ref.frames.size()));
  const double audio = d.audio_rate ? double(d.audio_samples) / d.audio_rate : 0.0;
  EXPECT_NEAR(d.video_seconds, double(ref.frames.size()) / 25.0, 1e-6);
  EXPECT_NEAR(audio, d.video_seconds, 0.1)
      << "audio " << audio << " s, video " << d.video_seconds << " s";
  // The same pictures: first, middle (the mouth open) and last frame, each plane packed.
  for (const std::size_t i : {std::size_t(0), ref.frames.size() / 2, ref.frames.size() - 1}) {
    if (i >= d.planes.size()) break;
    ASSERT_EQ(d.planes[i].size(), ref.frames[i].size());
    EXPECT_GE(psnr(d.planes[i], ref.frames[i]), 30.0) << "frame " << i;
  }
}

TEST(EncodeRender, Mp4HasEqualStreamsTheY4mFramesAndItsIndexFirst) {
  const fs::path mp4 = scratch() / "talk.mp4";
  ASSERT_EQ(sh(render_args(mp4), scratch() / "mp4.err"), 0) << slurp(scratch() / "mp4.err");
  EXPECT_FALSE(fs::exists(mp4.string() + ".tmp"));
  expect_matches_reference(decode(mp4.string()));
  // faststart: the index (moov) before the data (mdat), so a browser plays it as it loads.
  const auto boxes = top_level_boxes(slurp(mp4));
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov, mdat);
}

TEST(EncodeRender, MkvHasEqualStreamsAndTheY4mFrames) {
  const fs::path mkv = scratch() / "talk.mkv";
  ASSERT_EQ(sh(render_args(mkv), scratch() / "mkv.err"), 0) << slurp(scratch() / "mkv.err");
  expect_matches_reference(decode(mkv.string()));
}

TEST(EncodeRender, MkvStreamsStraightIntoAPipe) {
  const fs::path fifo = scratch() / "pipe.mkv", got = scratch() / "from_pipe.mkv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ASSERT_EQ(sh("cat '" + fifo.string() + "' > '" + got.string() + "' & " + render_args(fifo) +
                   "; r=$?; wait; exit $r",
               scratch() / "pipe.err"),
            0)
      << slurp(scratch() / "pipe.err");
  EXPECT_FALSE(fs::exists(fifo.string() + ".tmp"));
  expect_matches_reference(decode(got.string()));
}

TEST(EncodeRender, FailureMidWayLeavesTheOldFileAndNoTemporary) {
  // A file size limit (SIGXFSZ ignored, so the write fails with EFBIG) stops the encode after
  // its first few kilobytes, as a full disk would.
  for (const char* name : {"old.mp4", "old.mkv"}) {
    const fs::path out = scratch() / name;
    { std::ofstream(out, std::ios::binary) << "the previous video"; }
    const fs::path err = scratch() / (std::string(name) + ".err");
    EXPECT_EQ(sh("trap '' XFSZ; ulimit -f 16; exec " + render_args(out), err), 5) << slurp(err);
    EXPECT_EQ(slurp(out), "the previous video") << name;
    EXPECT_FALSE(fs::exists(out.string() + ".tmp")) << name;
    EXPECT_NE(slurp(err).find("File too large"), std::string::npos) << slurp(err);
  }
}

TEST(EncodeRender, OddSizeIsAUsageErrorBeforeAnything) {
  const fs::path out = scratch() / "odd.mp4", err = scratch() / "odd.err";
  EXPECT_EQ(sh("'" + bin() + "' render --renderer cpu --size 321x240 --data-dir '" + assets() +
                   "' --text hi --out '" + out.string() + "'",
               err),
            2);
  EXPECT_NE(slurp(err).find("--size 321x240: MP4 video is H.264 in 4:2:0, which needs an even"),
            std::string::npos)
      << slurp(err);
  EXPECT_FALSE(fs::exists(out));
}

TEST(MediaEncoder, DroppedUnfinishedOrFedABadFrameLeavesNothing) {
  const fs::path out = scratch() / "dropped.mp4";
  {
    encode::EncoderOptions o;
    o.width = 64, o.height = 48, o.fps = 10, o.audio_rate = 16000;
    auto e = encode::MediaEncoder::open(out.string(), o);
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_TRUE(fs::exists(out.string() + ".tmp"));
    talkface::core::ImageRgba8 frame(64, 48);
    ASSERT_TRUE(e.value()->write_frame(frame).ok());
    const talkface::core::ImageRgba8 wrong(32, 48);
    auto st = e.value()->write_frame(wrong);
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("frame is 32x48, stream is 64x48"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
}

TEST(MediaEncoder, SilentFileWithoutAudioAndOddSizeRefused) {
  encode::EncoderOptions o;
  o.width = 63, o.height = 48;
  auto odd = encode::MediaEncoder::open((scratch() / "odd.mkv").string(), o);
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("even width and height"), std::string::npos);

  const fs::path out = scratch() / "silent.mkv";
  o.container = video::VideoContainer::Mkv;
  o.width = 64, o.fps = 10;
  auto e = encode::MediaEncoder::open(out.string(), o);
  ASSERT_TRUE(e.ok()) << e.error().message;
  talkface::core::ImageRgba8 frame(64, 48);
  for (int i = 0; i < 7; ++i) ASSERT_TRUE(e.value()->write_frame(frame).ok());
  auto st = e.value()->finish();
  ASSERT_TRUE(st.ok()) << st.error().message;
  const Decoded d = decode(out.string());
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.frames, 7);
  EXPECT_TRUE(d.audio_codec.empty());
}

}  // namespace
