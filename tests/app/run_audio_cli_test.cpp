// `talkface run --display headless --audio-device` end to end, with ALSA's `file` plugin as
// the sound card (`file:'PATH',raw`: every sample the kiosk plays lands in PATH), so the audio
// path (synthesis worker, chunks, ALSA thread) runs in CI without hardware:
// - what the file holds is exactly what the speech pipeline synthesises for the text, chunk by
//   chunk (length and content);
// - the lips follow that sound: the kiosk's frames from the Enter on are `talkface render`'s
//   frames of the same text, and there are as many as the sound lasts;
// - a device that cannot be opened is one warning, and the run goes on silent.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "speech_pipeline.hpp"
#include "video/y4m_writer.hpp"

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using talkface::app::SpeechPipeline;

constexpr int kFps = 15;
constexpr double kEnter = 2.0;  // the script's Enter, seconds

fs::path scratch() { return talkface::test::scratch_dir("run_audio_test"); }

using talkface::test::slurp;

int run(const std::string& args, const fs::path& err) {
  return talkface::test::run_binary(TALKFACE_BIN, args, "/dev/null", err.string());
}

std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1))
    ++n;
  return n;
}

// The kiosk saying `text` (typed in its first second, Enter at kEnter) into out.y4m, sound to
// `device`.
std::string kiosk_args(const fs::path& dir, const std::string& text, const std::string& device) {
  // Motion off: the head's idle motion runs on the kiosk's clock from its start, render's from
  // the utterance's, so only a still head lets the frames compare pixel for pixel.
  std::ofstream(dir / "kiosk.conf")
      << "[idle]\nblink = false\nmotion = 0\n[caption]\nsize_px = 8\n";
  // Typed fast (a burst would overflow the 64-event input queue), done well before the Enter.
  std::ofstream(dir / "say.script") << "pace 0.01\n0.1 type " << text << "\n"
                                    << kEnter << " key enter\n";
  return "run --display headless --renderer cpu --size 160x120 --fps " + std::to_string(kFps) +
         " --config '" + (dir / "kiosk.conf").string() + "' --data-dir '" +
         TALKFACE_BUILD_ASSETS_DIR + "' --script '" + (dir / "say.script").string() + "' --out '" +
         (dir / "kiosk.y4m").string() + "' --audio-device \"" + device + "\"";
}

// What the pipeline makes of `text`, chunk by chunk, as the kiosk's worker calls it.
std::vector<std::int16_t> synthesised(const std::string& text) {
  auto p = SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR);
  EXPECT_TRUE(p.ok()) << p.error().message;
  std::vector<std::int16_t> all;
  if (!p.ok()) return all;
  talkface::core::NormalizeOptions norm;
  for (const std::string& chunk : SpeechPipeline::chunks(text, norm)) {
    std::vector<std::int16_t> pieces;
    const auto s = p.value().speak(
        chunk, norm, talkface::core::TimingOptions{}, [&](const talkface::app::AudioPiece& piece) {
          pieces.insert(pieces.end(), piece.samples.begin(), piece.samples.end());
        });
    EXPECT_EQ(s.audio.sample_rate, 16000);
    EXPECT_EQ(pieces.size(), s.audio.samples.size()) << chunk;
    all.insert(all.end(), s.audio.samples.begin(), s.audio.samples.end());
  }
  return all;
}

std::vector<std::int16_t> recorded(const fs::path& raw) {
  const std::string bytes = slurp(raw);
  std::vector<std::int16_t> s(bytes.size() / 2);
  std::memcpy(s.data(), bytes.data(), s.size() * 2);
  return s;
}

// Pixels whose luma differs by more than 8 over the top 3/4 of two frames (the face, not the
// caption band).
int face_diff(const talkface::platform::video::Y4mVideo& a, std::size_t fa,
              const talkface::platform::video::Y4mVideo& b, std::size_t fb) {
  const std::size_t n = std::size_t(a.width) * std::size_t(a.height * 3 / 4);
  int differ = 0;
  for (std::size_t i = 0; i < n; ++i)
    differ += std::abs(int(a.frames[fa][i]) - int(b.frames[fb][i])) > 8;
  return differ;
}

TEST(RunAudioCliTest, TheDeviceRecordsWhatWasSynthesisedChunkByChunk) {
  const fs::path dir = scratch();
  const std::string text = "Hello there. How are you today? The face speaks, and its lips move.";
  const fs::path raw = dir / "chunks.raw", err = dir / "chunks.err";
  ASSERT_EQ(run(kiosk_args(dir, text, "file:'" + raw.string() + "',raw"), err), 0) << slurp(err);
  const std::string log = slurp(err);
  EXPECT_NE(log.find("audio: file:"), std::string::npos) << log;  // the figures chosen
  EXPECT_NE(log.find("period"), std::string::npos) << log;
  EXPECT_NE(log.find("0 underruns recovered, 0 times without the device"), std::string::npos)
      << log;
  const auto want = synthesised(text);
  ASSERT_GT(SpeechPipeline::chunks(text).size(), 1u);  // more than one chunk
  const auto got = recorded(raw);
  ASSERT_EQ(got.size(), want.size()) << SpeechPipeline::chunks(text).size() << " chunks";
  EXPECT_TRUE(got == want) << "the recorded samples differ from the synthesised ones";
  fs::remove_all(dir);
}

TEST(RunAudioCliTest, TheLipsFollowTheRecordedSound) {
  const fs::path dir = scratch();
  const std::string text = "Hello there, how are you.";  // one chunk: render says it alike
  const fs::path raw = dir / "one.raw", err = dir / "one.err";
  ASSERT_EQ(run(kiosk_args(dir, text, "file:'" + raw.string() + "',raw"), err), 0) << slurp(err);
  ASSERT_EQ(run("render --renderer cpu --motion 0 --size 160x120 --fps " + std::to_string(kFps) +
                    " --data-dir '" + TALKFACE_BUILD_ASSETS_DIR + "' --text '" + text +
                    "' --out '" + (dir / "render.y4m").string() + "'",
                dir / "render.err"),
            0)
      << slurp(dir / "render.err");
  auto kiosk = talkface::platform::video::read_y4m((dir / "kiosk.y4m").string());
  auto render = talkface::platform::video::read_y4m((dir / "render.y4m").string());
  ASSERT_TRUE(kiosk.ok() && render.ok());
  const auto sound = recorded(raw);
  ASSERT_FALSE(sound.empty());
  // As many frames of speech as the sound lasts: render makes ceil(track * fps), and the
  // track ends within a few milliseconds of the sound.
  const double seconds = double(sound.size()) / 16000.0;
  EXPECT_NEAR(double(render.value().frames.size()), std::ceil(seconds * kFps), 1.0);
  // Frame by frame from the Enter, while the sound lasts: the kiosk draws the track of that
  // sound at the sound's time, pixel for pixel what render draws.
  const auto start = std::size_t(std::lround(kEnter * kFps));
  const auto frames = std::min(render.value().frames.size(), std::size_t(seconds * kFps));
  ASSERT_GE(kiosk.value().frames.size(), start + frames);
  for (std::size_t j = 0; j < frames; ++j)
    EXPECT_EQ(face_diff(kiosk.value(), start + j, render.value(), j), 0) << "frame " << j;
  // The check can see one frame's shift: a frame early, the mouth is elsewhere.
  int shifted = 0;
  for (std::size_t j = 1; j < frames; ++j)
    shifted = std::max(shifted, face_diff(kiosk.value(), start + j - 1, render.value(), j));
  EXPECT_GT(shifted, 50);
  fs::remove_all(dir);
}

TEST(RunAudioCliTest, ADeviceThatCannotOpenIsOneWarningAndTheRunGoesOn) {
  const fs::path dir = scratch();
  const fs::path err = dir / "none.err";
  ASSERT_EQ(run(kiosk_args(dir, "Hello there.", "talkface_no_such_pcm"), err), 0) << slurp(err);
  const std::string log = slurp(err);
  EXPECT_EQ(count(log, "warning"), 1u) << log;
  EXPECT_NE(log.find("audio device 'talkface_no_such_pcm': cannot open"), std::string::npos) << log;
  EXPECT_NE(log.find("1 utterances said"), std::string::npos) << log;
  auto v = talkface::platform::video::read_y4m((dir / "kiosk.y4m").string());
  ASSERT_TRUE(v.ok());
  EXPECT_GT(v.value().frames.size(), std::size_t(kEnter * kFps));
  fs::remove_all(dir);
}

}  // namespace
