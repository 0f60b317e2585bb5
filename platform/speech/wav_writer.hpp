#pragma once
/// \file wav_writer.hpp
/// The voice as a WAV file: RIFF, PCM, 16-bit, mono, at the voice's rate: the plainest form
/// every player and lip-sync tool reads. Little-endian fields written byte by byte, so it is the
/// same file on any host.

#include <string>

#include "speech/speech_audio.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::speech {

/// The whole file's bytes. An audio of no samples is a valid, empty WAV.
std::string wav_bytes(const SpeechAudio& audio);

/// Writes the file through write_output_file (a temporary name beside it, renamed when
/// complete; straight into /dev/null or a pipe). Errors name the path and the reason.
core::Status write_wav(const std::string& path, const SpeechAudio& audio);

}  // namespace talkface::platform::speech
