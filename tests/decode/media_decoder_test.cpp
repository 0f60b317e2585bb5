// make-face's decoding (platform/decode): files written by the project's own MediaEncoder (MP4
// and Matroska with sound) and by the test's libavformat writer (variable frame rate, a display
// matrix) read back: frames, their times and pixels, the sound's length, pitch, loudness and
// place on the frames' clock, frame_at, and every error with its message.

#include "decode/media_decoder.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "cli_support.hpp"
#include "decode/frame_rotation.hpp"
#include "decode/h264_writer.hpp"
#include "encode/media_encoder.hpp"
#include "platform/image_compare.hpp"
#include "speech/wav_writer.hpp"

namespace {

namespace fs = std::filesystem;
namespace decode = talkface::platform::decode;
namespace encode = talkface::platform::encode;
using talkface::core::ImageRgba8;
using talkface::test::psnr;
using talkface::test::test_picture;

constexpr int kW = 160, kH = 96, kFps = 25, kFrames = 40;  // 1.6 s
constexpr double kToneHz = 440, kToneAmp = 8000, kSilentS = 0.4;

fs::path scratch() { return talkface::test::scratch_dir("decode_test"); }

using talkface::test::slurp;

// kFrames test pictures at kFps and 48 kHz sound: kSilentS of silence, then a 440 Hz tone.
std::string encoded(talkface::platform::video::VideoContainer c, const char* name) {
  const fs::path out = scratch() / name;
  if (fs::exists(out)) return out.string();
  encode::EncoderOptions o;
  o.container = c;
  o.width = kW, o.height = kH, o.fps = kFps, o.audio_rate = 48000;
  auto e = encode::MediaEncoder::open(out.string(), o);
  EXPECT_TRUE(e.ok()) << e.error().message;
  const int samples = kFrames * 48000 / kFps;
  std::vector<std::int16_t> pcm(std::size_t(samples), 0);
  for (int i = int(kSilentS * 48000); i < samples; ++i)
    pcm[std::size_t(i)] =
        std::int16_t(std::lround(kToneAmp * std::sin(2 * M_PI * kToneHz * i / 48000.0)));
  EXPECT_TRUE(e.value()->write_audio(pcm).ok());
  for (int i = 0; i < kFrames; ++i)
    EXPECT_TRUE(e.value()->write_frame(test_picture(kW, kH, i)).ok());
  auto st = e.value()->finish();
  EXPECT_TRUE(st.ok()) << st.error().message;
  return out.string();
}
std::string mp4() { return encoded(talkface::platform::video::VideoContainer::Mp4, "tone.mp4"); }
std::string mkv() { return encoded(talkface::platform::video::VideoContainer::Mkv, "tone.mkv"); }

std::vector<decode::DecodedFrame> all_frames(decode::MediaDecoder& d) {
  std::vector<decode::DecodedFrame> out;
  for (;;) {
    auto f = d.next_frame();
    EXPECT_TRUE(f.ok()) << f.error().message;
    if (!f.ok() || !f.value()) return out;
    out.push_back(std::move(*f.value()));
  }
}

// Frames read until the end or an error, and the error ("" at a clean end).
std::pair<int, std::string> read_to_the_end(decode::MediaDecoder& d) {
  for (int good = 0;; ++good) {
    auto f = d.next_frame();
    if (!f.ok()) return {good, f.error().message};
    if (!f.value()) return {good, ""};
  }
}

std::string open_error(const std::string& path) {
  auto d = decode::MediaDecoder::open(path);
  EXPECT_FALSE(d.ok()) << path << " opened";
  return d.ok() ? std::string() : d.error().message;
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

class EncodedFile : public ::testing::TestWithParam<const char*> {
 protected:
  std::string path() const { return std::string(GetParam()) == "mp4" ? mp4() : mkv(); }
};

TEST_P(EncodedFile, EveryFrameAtItsTimeWithItsPixels) {
  auto d = decode::MediaDecoder::open(path());
  ASSERT_TRUE(d.ok()) << d.error().message;
  const decode::VideoInfo& info = d.value()->info();
  EXPECT_EQ(info.width, kW);
  EXPECT_EQ(info.height, kH);
  EXPECT_EQ(info.rotation, 0);
  EXPECT_EQ(info.video_codec, "h264");
  EXPECT_EQ(info.audio_codec, "aac");
  EXPECT_TRUE(info.has_audio);
  EXPECT_EQ(info.audio_rate, 48000);
  EXPECT_NEAR(info.frame_rate, kFps, 0.01);
  EXPECT_NEAR(info.duration_s, double(kFrames) / kFps, 0.002);
  const auto frames = all_frames(*d.value());
  ASSERT_EQ(frames.size(), std::size_t(kFrames));
  double worst = 1e9;
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_NEAR(frames[std::size_t(i)].time_s, double(i) / kFps, 0.0011) << "frame " << i;
    worst = std::min(worst, psnr(frames[std::size_t(i)].image, test_picture(kW, kH, i)));
    EXPECT_EQ(frames[std::size_t(i)].image.at(5, 5)[3], 255);
  }
  EXPECT_GE(worst, 35.0);
  std::printf("%s: the worst frame's PSNR against what was written: %.2f dB\n", GetParam(), worst);
  // Rewound, the same frames again.
  ASSERT_TRUE(d.value()->rewind().ok());
  const auto again = all_frames(*d.value());
  ASSERT_EQ(again.size(), frames.size());
  EXPECT_EQ(again[0].time_s, frames[0].time_s);
  EXPECT_EQ(again.back().image.pixels, frames.back().image.pixels);
}

// The tone's frequency from its zero crossings, its RMS, and where it starts.
TEST_P(EncodedFile, SoundResampledToMonoOnTheFramesClock) {
  auto d = decode::MediaDecoder::open(path());
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_TRUE(d.value()->next_frame().ok());  // the cursor does not matter
  auto a = d.value()->read_audio(16000);
  ASSERT_TRUE(a.ok()) << a.error().message;
  const auto& s = a.value().samples;
  EXPECT_EQ(a.value().sample_rate, 16000);
  EXPECT_NEAR(double(s.size()) / 16000, double(kFrames) / kFps, 0.03);
  // Onset: the first sample above a quarter of the amplitude, within 5 ms of kSilentS.
  std::size_t onset = 0;
  while (onset < s.size() && std::abs(int(s[onset])) < kToneAmp / 4) ++onset;
  EXPECT_NEAR(double(onset) / 16000, kSilentS, 0.005);
  // The tone's middle: 0.5 s from 0.7 s.
  const std::size_t from = 11200, to = 19200;
  ASSERT_LE(to, s.size());
  int crossings = 0;
  double se = 0;
  for (std::size_t i = from; i < to; ++i) {
    se += double(s[i]) * s[i];
    if (i > from && (s[i - 1] < 0) != (s[i] < 0)) ++crossings;
  }
  EXPECT_NEAR(crossings / 2.0 / 0.5, kToneHz, 2.0);
  EXPECT_NEAR(std::sqrt(se / double(to - from)), kToneAmp / std::sqrt(2.0), kToneAmp * 0.03);
  // Silence before the tone: AAC's pre-echo stays small.
  double early = 0;
  for (std::size_t i = 0; i < 4800; ++i) early = std::max(early, std::abs(double(s[i])));
  EXPECT_LT(early, kToneAmp * 0.02);
}

// Stereo downmixed: a tone on the left and silence on the right comes out at half its level
// (libswresample's matrix for stereo to mono, 1/2 each), resampled 44.1 kHz -> 16 kHz.
TEST(Sound, StereoIsDownmixedAndResampled) {
  const fs::path out = scratch() / "stereo.mkv";
  talkface::test::H264File file;
  file.format = "matroska";
  file.pts_ms = {0, 500};
  file.audio_rate = 44100;
  for (int i = 0; i < 44100; ++i) {
    file.stereo.push_back(
        std::int16_t(std::lround(kToneAmp * std::sin(2 * M_PI * kToneHz * i / 44100.0))));
    file.stereo.push_back(0);
  }
  ASSERT_EQ(talkface::test::write_h264(out.string(), file,
                                       {test_picture(64, 48, 0), test_picture(64, 48, 1)}),
            "");
  auto d = decode::MediaDecoder::open(out.string());
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d.value()->info().audio_codec, "pcm_s16le");
  EXPECT_EQ(d.value()->info().audio_rate, 44100);
  auto a = d.value()->read_audio(16000);
  ASSERT_TRUE(a.ok()) << a.error().message;
  const auto& s = a.value().samples;
  EXPECT_NEAR(double(s.size()), 16000, 16);
  double se = 0;
  int crossings = 0;
  for (std::size_t i = 1600; i < 14400; ++i) {
    se += double(s[i]) * s[i];
    if ((s[i - 1] < 0) != (s[i] < 0)) ++crossings;
  }
  EXPECT_NEAR(std::sqrt(se / 12800), kToneAmp / 2 / std::sqrt(2.0), kToneAmp * 0.02);
  EXPECT_NEAR(crossings / 2.0 / 0.8, kToneHz, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Mp4AndMkv, EncodedFile, ::testing::Values("mp4", "mkv"));

TEST(FrameAt, BeforeAtBetweenAndAfterFrames) {
  struct Case {
    double t;
    int frame;
  };
  for (const Case c : {Case{-1.0, 0}, Case{0.0, 0}, Case{0.4, 10}, Case{0.41, 10}, Case{0.439, 10},
                       Case{1.0, 25}, Case{1.59, 39}}) {
    auto f = decode::frame_at(mkv(), c.t);
    ASSERT_TRUE(f.ok()) << f.error().message;
    EXPECT_NEAR(f.value().time_s, double(c.frame) / kFps, 0.0011) << "t " << c.t;
    EXPECT_GE(psnr(f.value().image, test_picture(kW, kH, c.frame)), 35.0) << "t " << c.t;
  }
  auto past = decode::frame_at(mkv(), 1.6);
  ASSERT_FALSE(past.ok());
  EXPECT_HAS(past.error().message, mkv() + ": no frame at 1.600 s: the video lasts 1.600 s");
}

// Irregular times, as a phone writes when the light or the load changes; key frames every 4.
const std::vector<std::int64_t> kVfrMs = {0, 33, 66, 150, 180, 300, 310, 400, 433, 520, 700, 733};

TEST(VariableFrameRate, TimesAreThePtsAndFrameAtSeeksByTime) {
  for (const char* format : {"mp4", "matroska"}) {
    const fs::path out = scratch() / (std::string("vfr.") + format);
    std::vector<ImageRgba8> pictures;
    for (std::size_t i = 0; i < kVfrMs.size(); ++i)
      pictures.push_back(test_picture(64, 48, int(i)));
    talkface::test::H264File file;
    file.format = format;
    file.pts_ms = kVfrMs;
    ASSERT_EQ(talkface::test::write_h264(out.string(), file, pictures), "");
    auto d = decode::MediaDecoder::open(out.string());
    ASSERT_TRUE(d.ok()) << d.error().message;
    EXPECT_FALSE(d.value()->info().has_audio);
    const auto frames = all_frames(*d.value());
    ASSERT_EQ(frames.size(), kVfrMs.size()) << format;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_NEAR(frames[i].time_s, double(kVfrMs[i]) / 1000.0, 1e-6) << format << " frame " << i;
      EXPECT_GE(psnr(frames[i].image, pictures[i]), 35.0) << format << " frame " << i;
    }
    // Between frames 9 (520 ms) and 10 (700 ms), past the key frame at 8 (433 ms).
    auto mid = decode::frame_at(out.string(), 0.69);
    ASSERT_TRUE(mid.ok()) << mid.error().message;
    EXPECT_NEAR(mid.value().time_s, 0.52, 1e-6) << format;
    EXPECT_GE(psnr(mid.value().image, pictures[9]), 35.0) << format;
    // After the last frame's start, within it; past its end, an error.
    auto last = decode::frame_at(out.string(), 0.75);
    ASSERT_TRUE(last.ok()) << last.error().message;
    EXPECT_NEAR(last.value().time_s, 0.733, 1e-6) << format;
    auto past = decode::frame_at(out.string(), 2.0);
    ASSERT_FALSE(past.ok()) << format;
    EXPECT_HAS(past.error().message, out.string() + ": no frame at 2.000 s: the video lasts 0.7");
    // seek() then reading on: the frame at t and those after it.
    ASSERT_TRUE(d.value()->seek(0.31).ok());
    const auto rest = all_frames(*d.value());
    ASSERT_EQ(rest.size(), kVfrMs.size() - 6) << format;
    EXPECT_NEAR(rest[0].time_s, 0.31, 1e-6);
    EXPECT_NEAR(rest[1].time_s, 0.40, 1e-6);
    auto a = d.value()->read_audio();
    ASSERT_FALSE(a.ok());
    EXPECT_EQ(a.error().message, out.string() + ": no sound track");
  }
}

TEST(Rotation, APhoneHeldSidewaysComesOutUpright) {
  // Stored 64x48 with a red mark at the top left. A phone held upright writes a matrix that
  // ffprobe shows as "rotation of -90.00 degrees" (av_display_rotation_set(90)); players turn
  // it a quarter clockwise (ffmpeg's command line: transpose=clock), and so does the decoder.
  // Where the mark lands was checked against ffmpeg's command line on these files.
  struct Case {
    double cw;
    int rotation, mark_x, mark_y;  // where the mark's centre lands, upright
  };
  for (const Case c : {Case{90, 90, 43, 4}, Case{-90, 270, 4, 59}, Case{180, 180, 59, 43}}) {
    ImageRgba8 stored = test_picture(64, 48, 0);
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x) {
        std::uint8_t* p = stored.at(x, y);
        p[0] = 230, p[1] = 20, p[2] = 20;
      }
    const fs::path out = scratch() / ("turned" + std::to_string(c.rotation) + ".mp4");
    talkface::test::H264File file;
    file.pts_ms = {0, 40};
    file.display_rotation_cw = c.cw;
    ASSERT_EQ(talkface::test::write_h264(out.string(), file, {stored, stored}), "");
    auto d = decode::MediaDecoder::open(out.string());
    ASSERT_TRUE(d.ok()) << d.error().message;
    const decode::VideoInfo& info = d.value()->info();
    EXPECT_EQ(info.rotation, c.rotation);
    EXPECT_EQ(info.width, c.rotation == 180 ? 64 : 48);
    EXPECT_EQ(info.height, c.rotation == 180 ? 48 : 64);
    auto f = d.value()->next_frame();
    ASSERT_TRUE(f.ok() && f.value()) << (f.ok() ? "end" : f.error().message);
    const ImageRgba8& up = f.value()->image;
    const std::uint8_t* mark = up.at(c.mark_x, c.mark_y);
    EXPECT_GT(mark[0], 180) << c.rotation;
    EXPECT_LT(mark[1], 70) << c.rotation;
    EXPECT_GE(psnr(up, decode::rotate_clockwise(stored, c.rotation)), 35.0);
  }
}

TEST(FrameRotation, QuarterTurnsOfAFewPixels) {
  ImageRgba8 img(3, 2);  // pixel value = 10 * row + column in the red byte
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) img.at(x, y)[0] = std::uint8_t(10 * y + x);
  const ImageRgba8 cw = decode::rotate_clockwise(img, 90);
  ASSERT_EQ(cw.width, 2);
  ASSERT_EQ(cw.height, 3);
  // Clockwise: the left column, read bottom-up, becomes the top row.
  EXPECT_EQ(cw.at(0, 0)[0], 10);
  EXPECT_EQ(cw.at(1, 0)[0], 0);
  EXPECT_EQ(cw.at(0, 2)[0], 12);
  EXPECT_EQ(decode::rotate_clockwise(img, 180).at(0, 0)[0], 12);
  EXPECT_EQ(decode::rotate_clockwise(img, 270).at(0, 0)[0], 2);
  EXPECT_EQ(decode::rotate_clockwise(img, 360).pixels, img.pixels);
}

TEST(DecodeErrors, EachNamesTheFileAndTheReason) {
  const std::string dir = scratch().string();
  EXPECT_EQ(open_error(dir + "/missing.mp4"), dir + "/missing.mp4: no such file");
  EXPECT_EQ(open_error(dir), dir + ": cannot read: it is a directory");
  const std::string text = dir + "/notes.mp4";
  { std::ofstream(text) << "These are the words the speaker reads, not a video.\n"; }
  EXPECT_HAS(open_error(text), text + ": not a media file");
  // A WAV: sound, but no pictures.
  talkface::platform::SpeechAudio tone{16000, std::vector<std::int16_t>(16000, 1000)};
  const std::string wav = dir + "/voice.wav";
  ASSERT_TRUE(talkface::platform::speech::write_wav(wav, tone).ok());
  EXPECT_EQ(open_error(wav), wav + ": no video stream");
  // A Matroska file whose video codec this FFmpeg does not know (its codec ID overwritten).
  std::string bytes = slurp(mkv());
  const auto at = bytes.find("V_MPEG4/ISO/AVC");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 15, "V_TALKFACE/NONE");
  const std::string unknown = dir + "/unknown.mkv";
  { std::ofstream(unknown, std::ios::binary) << bytes; }
  EXPECT_EQ(open_error(unknown),
            unknown + ": the video codec 'none' has no decoder in this FFmpeg");
}

TEST(DecodeErrors, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads a file of mode 000";
  const std::string locked = (scratch() / "locked.mp4").string();
  fs::copy_file(mp4(), locked, fs::copy_options::overwrite_existing);
  ASSERT_EQ(::chmod(locked.c_str(), 0), 0);
  EXPECT_EQ(open_error(locked), locked + ": cannot read: permission denied");
}

TEST(DecodeErrors, CorruptStreamMidFileNamesTheTime) {
  // The middle third of the MP4's data overwritten; the index at the front stays whole.
  std::string bytes = slurp(mp4());
  std::uint32_t seed = 12345;
  for (std::size_t i = bytes.size() * 2 / 5; i < bytes.size() * 3 / 5; ++i) {
    seed = seed * 1664525u + 1013904223u;
    bytes[i] = char(seed >> 24);
  }
  const std::string bad = (scratch() / "damaged.mp4").string();
  { std::ofstream(bad, std::ios::binary) << bytes; }
  auto d = decode::MediaDecoder::open(bad);
  ASSERT_TRUE(d.ok()) << d.error().message;
  const auto [good, error] = read_to_the_end(*d.value());
  // The damage starts some 40 % into the file, so at a time within the video, after a few
  // good frames.
  EXPECT_HAS(error, bad + ": corrupt video stream at ");
  const double at =
      std::atof(error.c_str() + bad.size() + std::strlen(": corrupt video stream at "));
  EXPECT_GT(at, 0.1) << error;
  EXPECT_LT(at, 1.6) << error;
  EXPECT_GT(good, 0);
  EXPECT_LT(good, kFrames);
  std::printf("damaged file: %d good frames, then: %s\n", good, error.c_str());
}

std::string cut_in_half(const std::string& from, const std::string& name) {
  const std::string bytes = slurp(from);
  const std::string to = (scratch() / name).string();
  std::ofstream(to, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  return to;
}

TEST(DecodeErrors, FileCutShort) {
  // Index first (MediaEncoder's faststart): the pictures stop half-way, which is an error.
  for (const std::string& whole : {mp4(), mkv()}) {
    const std::string half = cut_in_half(whole, "half" + fs::path(whole).extension().string());
    auto d = decode::MediaDecoder::open(half);
    ASSERT_TRUE(d.ok()) << d.error().message;
    const std::string error = read_to_the_end(*d.value()).second;
    EXPECT_HAS(error, half + ": ");
    EXPECT_HAS(error, "cut short or damaged");
  }
  // Index last (the test's writer, as most cameras): nothing to read without it.
  talkface::test::H264File file;
  file.pts_ms = kVfrMs;
  std::vector<ImageRgba8> pictures;
  for (std::size_t i = 0; i < kVfrMs.size(); ++i) pictures.push_back(test_picture(64, 48, int(i)));
  const std::string whole = (scratch() / "index_last.mp4").string();
  ASSERT_EQ(talkface::test::write_h264(whole, file, pictures), "");
  const std::string half = cut_in_half(whole, "index_lost.mp4");
  EXPECT_EQ(open_error(half), half +
                                  ": an MP4/MOV file without its index (no moov box): cut short "
                                  "before its writer finished it?");
}

TEST(DecodeErrors, RateOutOfRangeAndPastTheEnd) {
  auto d = decode::MediaDecoder::open(mp4());
  ASSERT_TRUE(d.ok()) << d.error().message;
  auto a = d.value()->read_audio(100);
  ASSERT_FALSE(a.ok());
  EXPECT_HAS(a.error().message, mp4() + ": a sound rate of 100 Hz");
  auto f = decode::frame_at(mp4(), 60);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().message, mp4() + ": no frame at 60.000 s: the video lasts 1.600 s");
  EXPECT_EQ(decode::frame_at(scratch().string() + "/none.mkv", 0).error().message,
            scratch().string() + "/none.mkv: no such file");
}

}  // namespace
