#include "speech/wav_writer.hpp"

#include <cstdint>

#include "io/output_file.hpp"

namespace talkface::platform::speech {
namespace {

void put16(std::string& out, std::uint32_t v) {
  out += char(v & 0xff);
  out += char((v >> 8) & 0xff);
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}

}  // namespace

std::string wav_bytes(const SpeechAudio& audio) {
  const auto rate = std::uint32_t(audio.sample_rate > 0 ? audio.sample_rate : 16000);
  const auto data_bytes = std::uint32_t(audio.samples.size() * 2);
  std::string out;
  out.reserve(44 + data_bytes);
  out += "RIFF";
  put32(out, 36 + data_bytes);
  out += "WAVEfmt ";
  put32(out, 16);        // fmt chunk size
  put16(out, 1);         // PCM
  put16(out, 1);         // mono
  put32(out, rate);      // samples per second
  put32(out, rate * 2);  // bytes per second
  put16(out, 2);         // bytes per frame
  put16(out, 16);        // bits per sample
  out += "data";
  put32(out, data_bytes);
  for (std::int16_t s : audio.samples) put16(out, std::uint16_t(s));
  return out;
}

core::Status write_wav(const std::string& path, const SpeechAudio& audio) {
  return write_output_file(path, wav_bytes(audio));
}

}  // namespace talkface::platform::speech
