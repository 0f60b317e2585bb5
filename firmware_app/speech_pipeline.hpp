#pragma once
/// \file speech_pipeline.hpp
/// Text to track and voice, as every subcommand does it: the lexicon and the letter-to-sound
/// model loaded once from the data folder (mapped read-only, searched in place), the speech
/// engine chosen once, then per utterance: normalise → phonemize → time → track, and with the
/// Flite engine the voice's own phones, times and samples (docs/speech.md).
///
/// The kiosk's synthesis thread speaks long text chunk by chunk, so that the first chunk plays
/// while the rest is made:
///
///     for (const std::string& chunk : SpeechPipeline::chunks(text, norm))
///       queue.push(pipeline.speak(chunk, norm, timing, on_piece));
///
/// `on_piece` (optional) is called on the calling thread while the chunk is synthesised, with
/// each piece of its audio as soon as the voice has made it (Flite's streaming callback), the
/// chunk's complete track coming with the first piece: the phone times are fixed before any
/// sample is made. Without streaming support in the voice the whole chunk comes as one piece.
/// A SpeechPipeline is used by one thread at a time (Flite keeps state in the voice).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/mapped_file.hpp"
#include "speech/flite_voice.hpp"
#include "speech/pronunciation_file.hpp"
#include "speech/speech_audio.hpp"
#include "speech_options.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/text/letter_to_sound.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/timing_model.hpp"
#include "talkface/core/text/track.hpp"

namespace talkface::app {

/// Everything one utterance became, kept for printing and playing.
struct SpokenText {
  core::NormalizedText normalized;
  core::Utterance utterance;
  core::TimedUtterance timed;
  core::Track track;
  platform::SpeechAudio audio;  ///< the voice; empty with SpeechEngine::None
  /// Flite's Segment relation as the voice said it (the track is timed by it); empty with
  /// SpeechEngine::None.
  std::vector<platform::speech::FliteSegment> voice_segments;
};

/// A piece of a chunk's audio as the voice makes it. The pieces of one speak() are contiguous
/// and in order; concatenated they are SpokenText::audio.samples.
struct AudioPiece {
  std::span<const std::int16_t> samples;
  int sample_rate = 0;
  std::size_t first_sample = 0;  ///< index of samples[0] in the chunk's audio
  bool last = false;             ///< the chunk's last piece
  const core::Track& track;      ///< the chunk's complete track, valid during the call
};
using AudioPieceFn = std::function<void(const AudioPiece&)>;

/// What one speak() says differently from the pipeline's own options: the kiosk's live `set`
/// of voice and volume (docs/control.md). The voice, like the pipeline's own, is used by one
/// thread at a time; the caller keeps it alive for the call.
struct Voicing {
  const platform::speech::FliteVoice* voice = nullptr;  ///< null: the voice load() opened
  std::optional<int> volume;                            ///< 0-100; unset: options().volume
};

/// Chunks of at most about this many words: sentences, long ones split at clause marks.
inline constexpr std::size_t kChunkWords = 12;

class SpeechPipeline {
 public:
  /// Maps and checks DATA/lexicon.bin and DATA/lts.bin, reads the pronunciation file and
  /// loads the voice. Errors name the file and the reason.
  static core::Result<SpeechPipeline> load(const std::string& data_dir,
                                           const SpeechOptions& options = {});

  /// Splits text into the chunks speak() takes one at a time: sentences (at `. ! ?`), and a
  /// sentence of more than `max_words` words split at its clause marks (`, ; :` and dashes),
  /// then, if a clause is still longer, every `max_words` words. Each chunk is normalised text
  /// written back out (words and their punctuation), which normalises again to the same words,
  /// so chunk captions and voice agree. Text that normalises to nothing gives no chunks.
  static std::vector<std::string> chunks(std::string_view text,
                                         const core::NormalizeOptions& norm = {},
                                         std::size_t max_words = kChunkWords);

  /// Text to track and voice. Never fails: odd text gives a track of rest (and silence).
  /// `voicing` (Flite only) overrides the voice and the volume for this call.
  SpokenText speak(std::string_view text, const core::NormalizeOptions& norm,
                   const core::TimingOptions& timing, const AudioPieceFn& on_piece = {},
                   const Voicing& voicing = {}) const;

  /// Reads both data files whole and checks everything load does not (Lexicon::verify,
  /// LetterToSound::verify), then gives their pages back: a kiosk that runs for months from an
  /// SD card does this at start; a one-shot command, which touches a few pages, does not.
  core::Status verify_data() const;

  const core::Lexicon& lexicon() const { return *lexicon_; }
  const SpeechOptions& options() const { return options_; }

 private:
  // The mappings are declared first so that they outlive the views into them.
  platform::MappedFile lexicon_file_;
  platform::MappedFile lts_file_;
  std::unique_ptr<core::Lexicon> lexicon_;
  std::unique_ptr<core::LetterToSound> lts_;
  SpeechOptions options_;
  platform::speech::PronunciationTable user_;            // with the phones Flite is given
  core::UserPronunciations user_phonemes_;               // the same, as core::phonemize takes them
  std::unique_ptr<platform::speech::FliteVoice> voice_;  // SpeechEngine::Flite only

  SpokenText speak_flite(SpokenText s, const core::TimingOptions& timing,
                         const AudioPieceFn& on_piece, const Voicing& voicing) const;
};

}  // namespace talkface::app
