#include "speech_pipeline.hpp"

#include "io/mapped_file.hpp"

namespace talkface::app {

core::Result<SpeechPipeline> SpeechPipeline::load(const std::string& data_dir) {
  SpeechPipeline p;
  const std::string lex_path = data_dir + "/lexicon.bin";
  auto lex_file = platform::MappedFile::open(lex_path);
  if (!lex_file) return core::Error{"lexicon: " + lex_file.error().message};
  p.lexicon_file_ = std::move(lex_file).value();
  auto lex = core::Lexicon::view(p.lexicon_file_.bytes(), lex_path);
  if (!lex) return core::Error{"lexicon: " + lex.error().message};
  p.lexicon_ = std::make_unique<core::Lexicon>(std::move(lex).value());

  const std::string lts_path = data_dir + "/lts.bin";
  auto lts_file = platform::MappedFile::open(lts_path);
  if (!lts_file) return core::Error{"letter-to-sound model: " + lts_file.error().message};
  p.lts_file_ = std::move(lts_file).value();
  auto lts = core::LetterToSound::view(p.lts_file_.bytes(), lts_path);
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
