/// \file kiosk_voice.cpp
/// KioskVoice: the synthesis worker, the hand-over of growing tracks to the frame loop, and
/// the sound's clock at each frame's predicted flip.

#include "kiosk_voice.hpp"

#include <cstdio>
#include <utility>

#include "speech/flite_voice.hpp"

namespace talkface::app {

KioskVoice::KioskVoice(const SpeechPipeline& pipeline,
                       std::unique_ptr<platform::audio::AlsaOutput> audio, VoiceOptions options)
    : pipeline_(pipeline), audio_(std::move(audio)), opt_(std::move(options)) {
  live_.wpm = opt_.timing.words_per_minute;
  live_.volume = pipeline_.options().volume;
  worker_ = std::thread([this] { work(); });
}

KioskVoice::~KioskVoice() {
  {
    std::lock_guard lk(m_);
    quit_ = true;
    cancel_below_ = next_id_ + 1;  // a chunk in the making is the last
  }
  cv_.notify_all();
  worker_.join();
}

core::Track KioskVoice::speak(std::string_view text) {
  {
    std::lock_guard lk(m_);
    asked_.push_back(Asked{++next_id_, std::string(text), live_});
  }
  cv_.notify_all();
  return {};  // the worker's chunks come through frame()
}

void KioskVoice::stop() {
  std::size_t through = 0;
  {
    std::lock_guard lk(m_);
    through = next_id_;
    cancel_below_ = next_id_ + 1;
    asked_.clear();
  }
  if (audio_) audio_->fade_out(through);
}

std::size_t KioskVoice::open_voice(std::string voice) {
  const std::size_t ticket = ++next_ticket_;
  {
    std::lock_guard lk(m_);
    to_open_.push_back(OpenedVoice{ticket, std::move(voice), nullptr, {}});
  }
  cv_.notify_all();
  return ticket;
}

std::vector<OpenedVoice> KioskVoice::take_opened() {
  std::lock_guard lk(m_);
  return std::exchange(opened_, {});
}

// Utterances first: the visitor waits for the face, an agent's set only for its reply. A stop
// clears the utterances asked, never the voices: every open_voice gets its outcome.
void KioskVoice::work() {
  std::unique_lock lk(m_);
  for (;;) {
    cv_.wait(lk, [&] { return quit_ || !asked_.empty() || !to_open_.empty(); });
    if (quit_) return;
    if (!asked_.empty()) {
      const Asked a = std::move(asked_.front());
      asked_.pop_front();
      lk.unlock();
      say(a);
      lk.lock();
      continue;
    }
    OpenedVoice o = std::move(to_open_.front());
    to_open_.pop_front();
    lk.unlock();
    auto loaded = platform::speech::FliteVoice::load(o.name);
    if (loaded)
      o.voice = std::make_shared<const platform::speech::FliteVoice>(std::move(loaded).value());
    else
      o.error = loaded.error().message;
    lk.lock();
    opened_.push_back(std::move(o));
  }
}

void KioskVoice::publish(std::size_t id, core::Track track, double made_s, bool complete) {
  {
    std::lock_guard lk(m_);
    made_ = Made{id, std::move(track), made_s, complete, true};
  }
  cv_.notify_all();
}

// One utterance, chunk by chunk. The first chunk's track goes to the frame loop with its first
// piece of sound (Flite fixes the phone times before it makes a sample), so lips and voice
// start together; each later chunk's joins the track when the chunk is made, while the chunks
// before it still play.
void KioskVoice::say(const Asked& a) {
  const std::size_t id = a.id;
  if (audio_) audio_->begin(id);
  const std::vector<std::string> chunks = SpeechPipeline::chunks(a.text, opt_.norm);
  core::TimingOptions timing = opt_.timing;
  timing.words_per_minute = a.live.wpm;
  const Voicing voicing{a.live.voice.get(), a.live.volume};
  core::TimedUtterance joined;
  double offset = 0;  // seconds: where the chunk being made starts in the utterance
  int words = 0;      // words of the chunks before it
  bool complete = chunks.empty();
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    {
      std::lock_guard lk(m_);
      if (id < cancel_below_) break;
    }
    const bool last = i + 1 == chunks.size();
    const AudioPieceFn on_piece = [&](const AudioPiece& p) {
      if (audio_) audio_->append(id, p.samples, p.sample_rate);
      if (i == 0 && p.first_sample == 0 && !p.last) publish(id, p.track, p.track.duration(), false);
    };
    const SpokenText s = pipeline_.speak(chunks[i], opt_.norm, timing, on_piece, voicing);
    // The sound's length is the chunk's: the next chunk's sample 0 follows its last sample.
    const double length = s.audio.sample_rate > 0 ? s.audio.duration() : s.timed.duration;
    for (core::TimedSegment seg : s.timed.segments) {
      seg.start += offset;
      seg.end += offset;
      if (seg.word >= 0) seg.word += words;
      joined.segments.push_back(seg);
    }
    words += int(s.utterance.words.size());
    offset += length;
    joined.duration = offset;
    complete = last;
    publish(id, core::Track(joined), offset, last);
  }
  if (!complete) publish(id, core::Track(joined), offset, true);  // stopped: what was made ends it
  if (audio_) audio_->end(id);
}

void KioskVoice::frame(KioskState& state, const platform::display::FrameTiming& t) {
  const bool speaking = state.mode() == KioskMode::Speaking;
  const std::size_t id = state.spoken_count();
  if (said_ != 0 && (!speaking || id != said_)) {
    // The state is done with it: if that was before its sound (a stop), the sound stops too.
    // 50 ms: the sound's own end, which the lips may reach a frame before the last sample.
    const auto heard =
        audio_ && opt_.real_time ? audio_->heard(said_, t.predicted_flip_ns) : std::nullopt;
    if (heard && *heard < said_s_ - 0.05 && !audio_->finished(said_)) {
      {
        std::lock_guard lk(m_);
        cancel_below_ = std::max(cancel_below_, said_ + 1);
      }
      audio_->fade_out(said_);
    }
    said_ = 0;
  }
  if (!speaking) return;
  said_ = id;
  std::unique_lock lk(m_);
  if (!opt_.real_time)  // a simulated clock waits for the utterance to be made
    cv_.wait(lk, [&] { return quit_ || (made_.id == id && (made_.complete || !made_.fresh)); });
  if (made_.id == id && made_.fresh) {
    made_.fresh = false;
    said_s_ = made_.complete ? made_.track.duration() : 1e9;  // incomplete: more will come
    state.grow(id, std::move(made_.track), made_.complete);
  }
  lk.unlock();
  if (!audio_ || !opt_.real_time || audio_->finished(id)) return;
  // The sound's clock: what is heard of this utterance when this frame is seen.
  if (const auto heard = audio_->heard(id, t.predicted_flip_ns)) state.hear(id, *heard);
}

std::string KioskVoice::summary() const {
  if (!audio_) return {};
  const auto c = audio_->counts();
  char line[256];
  std::snprintf(line, sizeof line,
                "audio: %s, %llu frames played, %llu underruns recovered, %llu times without the "
                "device",
                audio_->device().c_str(), static_cast<unsigned long long>(c.frames),
                static_cast<unsigned long long>(c.underruns),
                static_cast<unsigned long long>(c.losses));
  return line;
}

namespace {

VoiceOptions voice_options(const AppConfig& c) {
  VoiceOptions o;
  o.norm.max_chars = std::size_t(c.max_chars);
  o.timing.words_per_minute = c.wpm;
  return o;
}

}  // namespace

void start_speech(Kiosk& k) {
  KioskOptions o = kiosk_options(k.config, k.face.blink_key >= 0);
  o.growing_speech = k.speech.options().engine != SpeechEngine::None;
  k.state = std::make_unique<KioskState>(o, [&k](std::string_view text) {
    if (k.voice) return k.voice->speak(text);
    const VoiceOptions v = voice_options(k.config);  // read now: a set's wpm counts from here
    return k.speech.speak(text, v.norm, v.timing).track;
  });
}

void open_voice(Kiosk& k, bool real_time, const std::string& device_flag) {
  k.voice.reset();
  if (k.speech.options().engine == SpeechEngine::None) return;  // silent: Klatt's timing
  VoiceOptions o = voice_options(k.config);
  o.real_time = real_time;
  std::unique_ptr<platform::audio::AlsaOutput> audio;
  // Headless runs render as fast as they can: sound only into a device asked for by name.
  const std::string device = real_time ? k.config.audio_device : device_flag;
  if (!device.empty()) {
    platform::audio::AlsaOptions ao;
    ao.device = device;
    ao.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    std::optional<core::Error> err;
    audio = platform::audio::AlsaOutput::start(std::move(ao), &err);
    if (err)
      std::fprintf(stderr,
                   "run: warning: %s; going on silent, the lips on the frame clock, until it "
                   "opens\n",
                   err->message.c_str());
  }
  k.voice = std::make_unique<KioskVoice>(k.speech, std::move(audio), std::move(o));
}

void close_voice(Kiosk& k) {
  if (k.voice && !k.voice->summary().empty())
    std::fprintf(stderr, "run: %s\n", k.voice->summary().c_str());
  k.voice.reset();
}

}  // namespace talkface::app
