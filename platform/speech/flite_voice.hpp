#pragma once
/// \file flite_voice.hpp
/// One Flite voice (CMU Flite 2.2, Debian flite1-dev): a built-in voice (slt, awb, rms, kal16)
/// or a .flitevox file, and synthesis of words whose pronunciations the caller has already
/// chosen. Flite gets talkface's normalised words one token each, with their phones given
/// explicitly (the token's "phones" feature), so Flite's own text analysis and letter-to-sound
/// never second-guess them; its prosody (phrasing, durations, F0) and waveform are its own.
/// The result is Flite's Segment relation (phones and end times), its words' end times and the
/// samples. This header includes no Flite header.
///
/// Flite keeps per-voice state: one FliteVoice is used by one thread at a time.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "speech/speech_audio.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::speech {

/// A word as Flite is to say it.
struct FliteWord {
  std::string text;    ///< the normalised word ("hello")
  std::string phones;  ///< Flite phones, vowels with stress 0/1 ("hh ah0 l ow1"); never empty
  std::string punc;    ///< punctuation after it: "", "," or "."
};

/// One phone of Flite's Segment relation.
struct FliteSegment {
  std::string phone;  ///< Flite's phone name ("ax", "pau")
  double end = 0;     ///< seconds from the start of the utterance
  int word = -1;      ///< index into the words given, -1 for a pause
};

/// What Flite made of the words: its timing and its voice.
struct FliteSpeech {
  std::vector<FliteSegment> segments;  ///< in order, the first starting at 0
  std::vector<double> word_ends;       ///< one per word given
  SpeechAudio audio;
};

/// Called while synthesising: `timing` once, before the first samples, with the segments and
/// word ends (audio empty); then the samples, in order, as the voice makes them.
struct FliteListener {
  std::function<void(const FliteSpeech& timing)> on_timing;
  std::function<void(std::span<const std::int16_t> samples, int sample_rate, bool last)> on_samples;
};

class FliteVoice {
 public:
  /// The built-in voices' names, the default first.
  static const std::vector<std::string>& builtin_names();
  /// Whether `voice` names a file (a path with '/' or ending in ".flitevox") rather than a
  /// built-in voice.
  static bool is_voice_file(std::string_view voice);
  /// Whether `voice` is a built-in name or a file path; if neither, the usage error's text:
  /// "unknown voice 'X' (built-in voices: slt, awb, rms, kal16; or a path to a .flitevox file)".
  static core::Status check_name(std::string_view voice);

  /// Loads a built-in voice or a .flitevox file. Errors name the voice or file and the reason
  /// (missing, unreadable, a directory, not a Flite voice file). Reads the file, which may take
  /// long: the kiosk calls it on its speech worker, never in a frame (kiosk_voice.hpp).
  static core::Result<FliteVoice> load(const std::string& voice);

  FliteVoice(FliteVoice&&) noexcept;
  FliteVoice& operator=(FliteVoice&&) noexcept;
  ~FliteVoice();

  const std::string& name() const;

  /// Whether Flite's lexicon has the word: its compressed CMU lexicon (which omits the words
  /// its letter-to-sound rules get right) or its addenda.
  bool in_lexicon(std::string_view word) const;
  /// The word's phones by Flite's lexicon, then Flite's letter-to-sound rules ("hh ah0 l ow1").
  std::string lexicon_phones(std::string_view word) const;

  /// Synthesises the words. `duration_stretch` scales every duration (1 = the voice's own
  /// rate). Never fails for valid phones; no words give an empty result.
  FliteSpeech synthesize(const std::vector<FliteWord>& words, double duration_stretch,
                         const FliteListener& listener = {}) const;

 private:
  struct Impl;
  explicit FliteVoice(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace talkface::platform::speech
