#pragma once
/// \file speech_pipeline.hpp
/// Text to track, as every subcommand does it: the lexicon and the letter-to-sound model loaded
/// once from the data folder (mapped read-only, searched in place), then normalise → phonemize →
/// time → track per utterance.

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "io/mapped_file.hpp"
#include "talkface/core/result.hpp"
#include "talkface/core/text/letter_to_sound.hpp"
#include "talkface/core/text/lexicon.hpp"
#include "talkface/core/text/phonemizer.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/text/timing_model.hpp"
#include "talkface/core/text/track.hpp"

namespace talkface::app {

/// Everything one utterance became, kept for printing.
struct SpokenText {
  core::NormalizedText normalized;
  core::Utterance utterance;
  core::TimedUtterance timed;
  core::Track track;
};

class SpeechPipeline {
 public:
  /// Maps and checks DATA/lexicon.bin and DATA/lts.bin. Errors name the file and the reason.
  static core::Result<SpeechPipeline> load(const std::string& data_dir);

  /// Text to track. Never fails: odd text gives a track of rest.
  SpokenText speak(std::string_view text, const core::NormalizeOptions& norm,
                   const core::TimingOptions& timing) const;

  const core::Lexicon& lexicon() const { return *lexicon_; }

 private:
  // The mappings are declared first so that they outlive the views into them.
  platform::MappedFile lexicon_file_;
  platform::MappedFile lts_file_;
  std::unique_ptr<core::Lexicon> lexicon_;
  std::unique_ptr<core::LetterToSound> lts_;
};

}  // namespace talkface::app
