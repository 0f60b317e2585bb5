// SpeechPipeline with SpeechEngine::Flite: talkface chooses each word's pronunciation, Flite
// says it, and the track is timed by Flite's own segments (docs/speech.md).
#include <algorithm>

#include "speech/flite_phones.hpp"
#include "speech_pipeline.hpp"

namespace talkface::app {
namespace {

namespace sp = platform::speech;

// The speech rate at which each built-in voice speaks with duration_stretch 1, in words per
// minute over the 60-word benchmark text, pauses included (bench/speech_bench.cpp whole_text,
// wpm_at_165 with this table all 165; docs/speech.md), so that --wpm means the same for every
// voice. A voice file not listed is taken at 165.
double natural_wpm(const std::string& voice) {
  struct Rate {
    const char* voice;
    double wpm;
  };
  static constexpr Rate kRates[] = {
      {"slt", 178.7}, {"awb", 178.5}, {"rms", 147.1}, {"kal16", 199.2}};
  for (const Rate& r : kRates)
    if (voice == r.voice) return r.wpm;
  return 165;
}

// Flite's segments as the track's timed utterance. The silences before the first and after
// the last phone are the lead-in and the tail; those in between are pauses. A phone the table
// does not know (a voice file with another phone set) shows as rest.
core::TimedUtterance timed_of(const sp::FliteSpeech& f) {
  core::TimedUtterance t;
  double start = 0;
  for (const sp::FliteSegment& seg : f.segments) {
    core::TimedSegment s;
    s.start = start;
    s.end = std::max(start, seg.end);
    start = s.end;
    const auto m = sp::map_flite_phone(seg.phone);
    if (!m || m->rest || seg.word < 0) {
      s.kind = core::TimedSegment::Kind::Pause;
    } else {
      s.phoneme = m->phoneme;
      s.word = seg.word;
    }
    t.segments.push_back(s);
  }
  t.duration = start;
  const auto is_pause = [](const core::TimedSegment& s) {
    return s.kind == core::TimedSegment::Kind::Pause;
  };
  while (!t.segments.empty() && is_pause(t.segments.back())) t.segments.pop_back();
  const auto first = std::find_if_not(t.segments.begin(), t.segments.end(), is_pause);
  t.segments.erase(t.segments.begin(), first);
  return t;
}

// The phonemes a Flite pronunciation shows ("hh ah0 l ow1" → HH AH L OW).
std::vector<core::Phoneme> phonemes_of(const std::string& phones) {
  std::vector<core::Phoneme> out;
  std::size_t i = 0;
  while (i < phones.size()) {
    std::size_t j = phones.find(' ', i);
    if (j == std::string::npos) j = phones.size();
    std::string_view ph(phones.data() + i, j - i);
    if (!ph.empty() && (ph.back() == '0' || ph.back() == '1' || ph.back() == '2'))
      ph.remove_suffix(1);
    if (const auto m = sp::map_flite_phone(ph); m && !m->rest) out.push_back(m->phoneme);
    i = j + 1;
  }
  return out;
}

void scale(std::span<const std::int16_t> in, int volume, std::vector<std::int16_t>& out) {
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    out[i] = std::int16_t(std::int32_t(in[i]) * volume / 100);
}

}  // namespace

SpokenText SpeechPipeline::speak_flite(SpokenText s, const core::TimingOptions& timing,
                                       const AudioPieceFn& on_piece, const Voicing& voicing) const {
  const sp::FliteVoice& voice = voicing.voice ? *voicing.voice : *voice_;
  // One pronunciation per word: the user's, else Flite's lexicon for the words it or
  // talkface's dictionary knows (Flite's lexicon omits the CMU words its rules get right, and
  // has their stress), else talkface's letter-to-sound or spelling as phonemize chose.
  core::UserPronunciations chosen = user_phonemes_;
  std::vector<std::string> flite_phones(s.utterance.words.size());
  std::vector<bool> from_voice(s.utterance.words.size(), false);
  for (std::size_t i = 0; i < s.utterance.words.size(); ++i) {
    const core::UtteranceWord& w = s.utterance.words[i];
    if (w.source == core::PronunciationSource::User) {
      flite_phones[i] = user_.at(w.text).flite_phones;
    } else if (const bool in_flite = voice.in_lexicon(w.text);
               in_flite || w.source == core::PronunciationSource::Dictionary) {
      std::string phones = voice.lexicon_phones(w.text);
      auto ph = phonemes_of(phones);
      // A dictionary word missing from Flite's lexicon is said by Flite's rules, which are
      // right for the words the lexicon left out for them but not for others (with apostrophes
      // most of all: "don't" as D AA N T, "u's" as AH Z): Flite's answer is kept only where it is
      // the dictionary's, else the dictionary's phonemes go to Flite with talkface's stress.
      const bool agrees = in_flite || ph == w.phonemes;
      if (!ph.empty() && agrees) {
        flite_phones[i] = std::move(phones);
        chosen[w.text] = std::move(ph);
        from_voice[i] = true;
      }
    }
  }
  s.utterance = core::phonemize(s.normalized, *lexicon_, lts_.get(), &chosen);

  std::vector<sp::FliteWord> words(s.utterance.words.size());
  std::vector<int> stressed(words.size(), -1);
  std::size_t at = 0;
  int last_word = -1;
  for (const core::UtteranceItem& item : s.utterance.items) {
    if (item.kind == core::UtteranceItem::Kind::Pause) {
      if (last_word >= 0)
        words[std::size_t(last_word)].punc = item.pause == core::PauseKind::Long ? "." : ",";
      continue;
    }
    const int w = item.phoneme.word;
    if (w != last_word) at = 0;
    if (item.phoneme.stressed && stressed[std::size_t(w)] < 0) stressed[std::size_t(w)] = int(at);
    last_word = w;
    ++at;
  }
  for (std::size_t i = 0; i < words.size(); ++i) {
    core::UtteranceWord& w = s.utterance.words[i];
    words[i].text = w.text;
    if (from_voice[i]) w.source = core::PronunciationSource::VoiceLexicon;
    words[i].phones =
        !flite_phones[i].empty()
            ? flite_phones[i]
            : sp::flite_pronunciation(
                  w.phonemes, w.source == core::PronunciationSource::Spelled ? -2 : stressed[i]);
  }
  if (words.empty()) {  // nothing to say: rest, and silence
    s.timed = core::time_utterance(s.utterance, timing);
    s.track = core::Track(s.timed);
    return s;
  }

  const double wpm = std::clamp(timing.words_per_minute, 60.0, 400.0);
  const int volume = std::clamp(voicing.volume.value_or(options_.volume), 0, 100);
  core::Track streamed_track;
  std::vector<std::int16_t> piece;
  std::size_t first_sample = 0;
  sp::FliteListener listener;
  if (on_piece) {
    listener.on_timing = [&](const sp::FliteSpeech& t) {
      streamed_track = core::Track(timed_of(t));
    };
    listener.on_samples = [&](std::span<const std::int16_t> samples, int rate, bool last) {
      scale(samples, volume, piece);
      on_piece(AudioPiece{piece, rate, first_sample, last, streamed_track});
      first_sample += samples.size();
    };
  }
  sp::FliteSpeech f = voice.synthesize(words, natural_wpm(voice.name()) / wpm, listener);
  s.timed = timed_of(f);
  s.track = core::Track(s.timed);
  s.voice_segments = std::move(f.segments);
  s.audio.sample_rate = f.audio.sample_rate;
  scale(f.audio.samples, volume, s.audio.samples);
  return s;
}

}  // namespace talkface::app
