#pragma once
/// \file kiosk_voice.hpp
/// KioskVoice: the kiosk's voice. Synthesis runs on a worker thread of its own, chunk by chunk
/// (SpeechPipeline::chunks: sentences, long ones split at clause marks), each chunk's audio
/// handed to the ALSA output as the voice makes it, so the first chunk plays while the rest is
/// made; the frame loop picks up the track as it grows and, with a sound card, samples it on
/// the sound's clock (platform/audio/sound_clock.hpp) at the frame's predicted flip.
///
/// Threading: speak() (the KioskState's Speaker), frame() and stop() are called on the frame
/// loop's thread and never wait for synthesis or the device, except frame() on a simulated
/// clock (headless), which waits for the chunk that the frame's time needs, so that the same
/// script gives the same video however fast the voice is.
///
/// The control socket's `set` changes the voice, the rate and the volume while the kiosk runs
/// (set_live, on the frame loop's thread): each utterance is made with the settings in force
/// when the state starts it, handed to the worker with its text, so the worker never reads a
/// setting the frame loop writes. A new voice is opened by the worker too (open_voice), between
/// utterances, since a .flitevox read from a slow disk would be a late frame: the frame loop
/// only asks, and takes the outcome from take_opened() in a later frame. All of Flite is then
/// used from the worker's thread alone.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "audio/alsa_output.hpp"
#include "display/frame_timing.hpp"
#include "kiosk.hpp"
#include "kiosk_state.hpp"
#include "speech_pipeline.hpp"

namespace talkface::app {

struct VoiceOptions {
  core::NormalizeOptions norm;
  core::TimingOptions timing;
  /// Whether the frames' clock is real (KMS): then the track follows the sound's clock. A
  /// simulated clock (headless) keeps the frame clock and waits for synthesis instead.
  bool real_time = true;
};

/// What `set` changes live (docs/control.md).
struct LiveSpeech {
  /// Null: the pipeline's own voice. Shared, so that the worker keeps the voice of the utterance
  /// it is making while a later set replaces it.
  std::shared_ptr<const platform::speech::FliteVoice> voice;
  double wpm = 165;
  int volume = 100;  ///< 0-100
};

/// The outcome of an open_voice: the voice, or why it did not open.
struct OpenedVoice {
  std::size_t ticket = 0;  ///< as open_voice returned it
  std::string name;        ///< the voice as asked: a built-in name or a path
  std::shared_ptr<const platform::speech::FliteVoice> voice;  ///< null when it did not open
  std::string error;  ///< FliteVoice::load's message ("voice F: cannot read it: ...")
};

class KioskVoice {
 public:
  /// Starts the worker. `pipeline` must outlive the voice; `audio` may be null (no sound out:
  /// the lips on the frame clock).
  KioskVoice(const SpeechPipeline& pipeline, std::unique_ptr<platform::audio::AlsaOutput> audio,
             VoiceOptions options);
  ~KioskVoice();
  KioskVoice(const KioskVoice&) = delete;
  KioskVoice& operator=(const KioskVoice&) = delete;

  /// The Speaker of a KioskState with growing_speech: queues `text` for the worker as the next
  /// utterance and returns its track so far (empty).
  core::Track speak(std::string_view text);
  /// The settings for the utterances the state starts from now on; the one being made and the
  /// ones already started keep theirs.
  void set_live(LiveSpeech live) { live_ = std::move(live); }
  const LiveSpeech& live() const { return live_; }
  /// Asks the worker to open `voice` (FliteVoice::load): after the utterance it is making, if
  /// any, and before the next. Never waits; returns the ticket its OpenedVoice will carry.
  std::size_t open_voice(std::string voice);
  /// The voices opened, or refused, since the last call, in the order asked. Never waits.
  std::vector<OpenedVoice> take_opened();
  /// Before the frame `t` is sampled: hands `state` the track made so far of the utterance
  /// being said and, with a sound card playing it, the sound's time at the predicted flip.
  void frame(KioskState& state, const platform::display::FrameTiming& t);
  /// Barge-in: the sound fades out (within 20 ms) and synthesis of what was asked stops.
  /// frame() calls it too when the state ends an utterance before its sound has played
  /// (KioskState::stop from the control socket), so the voice stops with the lips.
  void stop();

  /// For the run summary: "audio: ..." (device, frames, underruns, losses), or empty.
  std::string summary() const;

 private:
  struct Made {  // the track of one utterance as the worker has made it
    std::size_t id = 0;
    core::Track track;
    double made_s = 0;  // seconds of track made (its chunks' end)
    bool complete = false;
    bool fresh = false;  // not yet handed to the state
  };
  struct Asked {  // an utterance for the worker, with the settings it is to be made with
    std::size_t id = 0;
    std::string text;
    LiveSpeech live;
  };
  void work();
  void say(const Asked& a);
  void publish(std::size_t id, core::Track track, double made_s, bool complete);

  const SpeechPipeline& pipeline_;
  std::unique_ptr<platform::audio::AlsaOutput> audio_;
  VoiceOptions opt_;

  mutable std::mutex m_;
  std::condition_variable cv_;  // the worker waits for text; headless frames for chunks
  std::deque<Asked> asked_;
  std::deque<OpenedVoice> to_open_;  // name and ticket: voices for the worker to open
  std::vector<OpenedVoice> opened_;  // the worker's outcomes, for take_opened
  std::size_t next_ticket_ = 0;      // frame loop only
  LiveSpeech live_;                  // frame loop only; copied into each Asked
  std::size_t next_id_ = 0;          // frame loop only
  std::size_t cancel_below_ = 0;     // utterances below this id are not made further
  std::size_t said_ = 0;             // frame loop: the utterance the state was saying
  double said_s_ = 0;                // frame loop: its track's length as last handed over
  Made made_;
  bool quit_ = false;
  std::thread worker_;  // last: started once the rest is ready
};

/// `run`'s speech: k.state with the Speaker that k.voice (when open) or, without one, the
/// pipeline at once (engine `none`: Klatt's timing, no sound) turns text into a track.
void start_speech(Kiosk& k);
/// Opens k.voice for a run when the speech engine speaks (nothing for `none`). Sound goes to
/// k.config.audio_device on a real clock (KMS); on a simulated one (headless) only to
/// `device_flag` (--audio-device), if given. A device that will not open is one warning on
/// stderr; the voice goes on silent and the output keeps trying it.
void open_voice(Kiosk& k, bool real_time, const std::string& device_flag);
/// After a run: the `run: audio: ...` summary line (underruns, losses), and k.voice closed.
void close_voice(Kiosk& k);

}  // namespace talkface::app
