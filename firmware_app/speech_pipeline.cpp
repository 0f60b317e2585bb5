#include "speech_pipeline.hpp"

#include "io/file_io.hpp"

namespace talkface::app {

core::Result<SpeechPipeline> SpeechPipeline::load(const std::string& data_dir) {
  SpeechPipeline p;
  const std::string lex_path = data_dir + "/lexicon.bin";
  auto lex_bytes = platform::read_file(lex_path);
  if (!lex_bytes) return core::Error{"lexicon: " + lex_bytes.error().message};
  auto lex = core::Lexicon::from_bytes(std::move(lex_bytes).value(), lex_path);
  if (!lex) return core::Error{"lexicon: " + lex.error().message};
  p.lexicon_ = std::make_unique<core::Lexicon>(std::move(lex).value());

  const std::string lts_path = data_dir + "/lts.bin";
  auto lts_bytes = platform::read_file(lts_path);
  if (!lts_bytes) return core::Error{"letter-to-sound model: " + lts_bytes.error().message};
  auto lts = core::LetterToSound::from_bytes(std::move(lts_bytes).value(), lts_path);
  if (!lts) return core::Error{"letter-to-sound model: " + lts.error().message};
  p.lts_ = std::make_unique<core::LetterToSound>(std::move(lts).value());
  return p;
}

SpokenText SpeechPipeline::speak(std::string_view text, const core::NormalizeOptions& norm,
                                 const core::TimingOptions& timing) const {
  SpokenText s;
  s.normalized = core::normalize_text(text, norm);
  s.utterance = core::phonemize(s.normalized, *lexicon_, lts_.get());
  s.timed = core::time_utterance(s.utterance, timing);
  s.track = core::Track(s.timed);
  return s;
}

}  // namespace talkface::app
