#include "speech_pipeline.hpp"

#include "io/mapped_file.hpp"

namespace talkface::app {

namespace {

// Writes normalised tokens back out as text that normalises to the same words: words separated
// by spaces (all-caps words in capitals, so that they are still spelled), a short pause as a
// comma, the chunk's end as a full stop.
std::string write_tokens(const std::vector<const core::TextToken*>& tokens) {
  std::string out;
  for (const core::TextToken* t : tokens) {
    if (t->kind == core::TextToken::Kind::Pause) {
      if (!out.empty()) out += ',';
      continue;
    }
    if (!out.empty()) out += ' ';
    for (char c : t->text) out += t->all_caps && c >= 'a' && c <= 'z' ? char(c - 'a' + 'A') : c;
  }
  while (!out.empty() && out.back() == ',') out.pop_back();
  if (!out.empty()) out += '.';
  return out;
}

std::size_t word_count(const std::vector<const core::TextToken*>& tokens) {
  std::size_t n = 0;
  for (const core::TextToken* t : tokens) n += t->kind == core::TextToken::Kind::Word;
  return n;
}

// Splits a clause of more than `max_words` words into equal parts of at most `max_words`, so
// that no part is a lone word or two.
void split_clause(const std::vector<const core::TextToken*>& clause, std::size_t max_words,
                  std::vector<std::vector<const core::TextToken*>>& out) {
  const std::size_t words = word_count(clause);
  const std::size_t parts = (words + max_words - 1) / max_words;
  std::size_t part = 0, in_part = 0;
  out.emplace_back();
  for (const core::TextToken* t : clause) {
    const std::size_t part_words = words * (part + 1) / parts - words * part / parts;
    if (t->kind == core::TextToken::Kind::Word && in_part == part_words) {
      out.emplace_back();
      ++part;
      in_part = 0;
    }
    out.back().push_back(t);
    if (t->kind == core::TextToken::Kind::Word) ++in_part;
  }
}

// One sentence's chunks: whole, or its clauses (at short pauses) joined while they fit.
void chunk_sentence(const std::vector<const core::TextToken*>& sentence, std::size_t max_words,
                    std::vector<std::vector<const core::TextToken*>>& out) {
  if (word_count(sentence) <= max_words) {
    out.push_back(sentence);
    return;
  }
  std::vector<const core::TextToken*> current, clause;
  auto flush_clause = [&] {
    const std::size_t n = word_count(clause);
    if (n == 0) return;
    if (word_count(current) + n > max_words && word_count(current) > 0) {
      out.push_back(std::move(current));
      current.clear();
    }
    if (n > max_words) {
      split_clause(clause, max_words, out);
    } else {
      current.insert(current.end(), clause.begin(), clause.end());
    }
    clause.clear();
  };
  for (const core::TextToken* t : sentence) {
    clause.push_back(t);
    if (t->kind == core::TextToken::Kind::Pause) flush_clause();
  }
  flush_clause();
  if (word_count(current) > 0) out.push_back(std::move(current));
}

}  // namespace

std::vector<std::string> SpeechPipeline::chunks(std::string_view text,
                                                const core::NormalizeOptions& norm,
                                                std::size_t max_words) {
  if (max_words == 0) max_words = 1;
  const core::NormalizedText normalized = core::normalize_text(text, norm);
  std::vector<std::vector<const core::TextToken*>> pieces;
  std::vector<const core::TextToken*> sentence;
  for (const core::TextToken& t : normalized.tokens) {
    if (t.kind == core::TextToken::Kind::Pause && t.pause == core::PauseKind::Long) {
      chunk_sentence(sentence, max_words, pieces);
      sentence.clear();
    } else {
      sentence.push_back(&t);
    }
  }
  chunk_sentence(sentence, max_words, pieces);
  std::vector<std::string> out;
  for (const auto& p : pieces)
    if (word_count(p) > 0) out.push_back(write_tokens(p));
  return out;
}

core::Result<SpeechPipeline> SpeechPipeline::load(const std::string& data_dir,
                                                  const SpeechOptions& options) {
  SpeechPipeline p;
  p.options_ = options;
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

  if (!options.pronunciations.empty()) {
    auto user = platform::speech::load_pronunciations(options.pronunciations);
    if (!user) return user.error();
    p.user_ = std::move(user).value();
    for (const auto& [word, pron] : p.user_) p.user_phonemes_.emplace(word, pron.phonemes);
  }
  if (options.engine == SpeechEngine::Flite) {
    auto voice = platform::speech::FliteVoice::load(options.voice);
    if (!voice) return voice.error();
    p.voice_ = std::make_unique<platform::speech::FliteVoice>(std::move(voice).value());
  }
  return p;
}

core::Status SpeechPipeline::verify_data() const {
  core::Status lex = lexicon_->verify();
  core::Status lts = lex.ok() ? lts_->verify() : core::Status{};
  // verify() read every page; the searches need a few, read again from the page cache.
  lexicon_file_.release_pages();
  lts_file_.release_pages();
  if (!lex.ok()) return core::Error{"lexicon: " + lex.error().message};
  if (!lts.ok()) return core::Error{"letter-to-sound model: " + lts.error().message};
  return {};
}

SpokenText SpeechPipeline::speak(std::string_view text, const core::NormalizeOptions& norm,
                                 const core::TimingOptions& timing, const AudioPieceFn& on_piece,
                                 const Voicing& voicing) const {
  SpokenText s;
  s.normalized = core::normalize_text(text, norm);
  s.utterance = core::phonemize(s.normalized, *lexicon_, lts_.get(),
                                user_phonemes_.empty() ? nullptr : &user_phonemes_);
  if (voice_) return speak_flite(std::move(s), timing, on_piece, voicing);
  // SpeechEngine::None: Klatt's timing, and no audio, so no piece to hand out.
  s.timed = core::time_utterance(s.utterance, timing);
  s.track = core::Track(s.timed);
  return s;
}

}  // namespace talkface::app
