// The WAV writer: a RIFF header any player reads, samples little-endian, and the output file
// written whole under a temporary name, or straight into a device such as /dev/null.
#include "speech/wav_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace sp = talkface::platform::speech;

namespace {
std::uint32_t u32(const std::string& b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) | std::uint32_t(std::uint8_t(b[at + 1])) << 8 |
         std::uint32_t(std::uint8_t(b[at + 2])) << 16 |
         std::uint32_t(std::uint8_t(b[at + 3])) << 24;
}
}  // namespace

TEST(WavWriter, HeaderAndSamples) {
  talkface::platform::SpeechAudio a;
  a.sample_rate = 16000;
  a.samples = {0, 1, -1, 32767, -32768};
  const std::string b = sp::wav_bytes(a);
  ASSERT_EQ(b.size(), 44u + 10u);
  EXPECT_EQ(b.substr(0, 4), "RIFF");
  EXPECT_EQ(u32(b, 4), 36u + 10u);
  EXPECT_EQ(b.substr(8, 8), "WAVEfmt ");
  EXPECT_EQ(u32(b, 16), 16u);
  EXPECT_EQ(u32(b, 20), 1u | 1u << 16);  // PCM, mono
  EXPECT_EQ(u32(b, 24), 16000u);
  EXPECT_EQ(u32(b, 28), 32000u);
  EXPECT_EQ(u32(b, 32), 2u | 16u << 16);  // 2 bytes a frame, 16 bits
  EXPECT_EQ(b.substr(36, 4), "data");
  EXPECT_EQ(u32(b, 40), 10u);
  EXPECT_EQ(std::uint8_t(b[44 + 4]), 0xffu);  // -1
  EXPECT_EQ(std::uint8_t(b[44 + 6]), 0xffu);  // 32767 low byte
  EXPECT_EQ(std::uint8_t(b[44 + 7]), 0x7fu);
  EXPECT_EQ(std::uint8_t(b[44 + 9]), 0x80u);  // -32768 high byte
}

TEST(WavWriter, WritesWholeAndLeavesNoTemporary) {
  const std::string path = testing::TempDir() + "/voice.wav";
  talkface::platform::SpeechAudio a;
  a.sample_rate = 16000;
  a.samples.assign(1000, 7);
  ASSERT_TRUE(sp::write_wav(path, a).ok());
  std::ifstream f(path, std::ios::binary);
  const std::string got((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(got, sp::wav_bytes(a));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove(path);
}

TEST(WavWriter, ADeviceIsWrittenStraightNotRenamedOver) {
  ASSERT_TRUE(sp::write_wav("/dev/null", {}).ok());
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
  EXPECT_FALSE(std::filesystem::exists("/dev/null.tmp"));
}

TEST(WavWriter, AFolderThatIsNotThereIsNamed) {
  const auto s = sp::write_wav("/no/such/dir/v.wav", {});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("/no/such/dir/v.wav"), std::string::npos);
}
