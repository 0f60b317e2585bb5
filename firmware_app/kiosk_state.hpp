#pragma once
/// \file kiosk_state.hpp
/// The kiosk's state machine: idle → typing → speaking → idle. Pure: it sees InputEvents and
/// times (seconds on the app's clock, which page flips drive on KMS and the frame index drives
/// headless), and says what to draw. Typing during speech composes the next utterance; Enter
/// queues it (bounded; a drop is said on screen). The idle face rests at CM and blinks when the
/// face has a blink key.

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "app_config.hpp"
#include "input/input_event.hpp"
#include "talkface/core/text/track.hpp"

namespace talkface::app {

/// Waiting: the visitor's text went to the agent (on_enter = send), whose answer has not begun.
enum class KioskMode : std::uint8_t { Idle, Typing, Speaking, Waiting };
/// "idle", "typing", "speaking": for logs, labels and the service status.
const char* mode_name(KioskMode mode);

/// What to draw at one instant. The views stay valid until the next call into KioskState.
struct KioskFrame {
  KioskMode mode = KioskMode::Idle;
  core::VisemeBlend sample;  ///< weighted keys of the speech track (CM alone at rest)
  float blink = 0;           ///< 0..1: how far the eyes are closed (blink key weight)
  std::string_view spoken;   ///< the utterance being said (Speaking)
  std::string_view typed;    ///< the text being typed, shown with a cursor
  bool cursor_on = false;    ///< the cursor's blink phase
  std::string_view notice;   ///< a short message (dropped utterance, text limit), or empty
  std::size_t queued = 0;    ///< utterances waiting
  double track_s = -1;       ///< where the track was sampled, s into the utterance (Speaking)
};

/// The second key of a frame's blend (the first again when it has one): with `off` the
/// pairwise B, whose weight is c; labels and frame dumps print A, B and that weight.
inline core::VisemeWeight second_key(const core::VisemeBlend& b) {
  return b.count > 1 ? b.keys[1] : core::VisemeWeight{b.keys[0].viseme, 0.0f};
}

struct KioskOptions {
  std::size_t queue_capacity = 4;
  std::size_t max_chars = 1000;
  ButtonAction short_press = ButtonAction::SayOrRepeat;
  ButtonAction long_press = ButtonAction::Clear;
  bool blink = true;  ///< only when the face has a blink key
  double blink_min_s = 2.0;
  double blink_max_s = 6.0;
  /// Speech made while it is said (a voice, firmware_app/kiosk_voice.hpp): an utterance begins
  /// with what the Speaker returns (often nothing yet) and grows through grow().
  bool growing_speech = false;
  std::uint32_t seed = 1;  ///< blink intervals are pseudo-random but reproducible
  core::Coarticulation coarticulation = core::Coarticulation::On;  ///< how the track blends
};

/// How an utterance ended: said to its end, cut short (stop, or a say with interrupt), or
/// dropped before it began (stop, or a full queue). Each utterance ends exactly once.
enum class UtteranceEnd : std::uint8_t { Done, Interrupted, Dropped };
/// "done", "interrupted", "dropped": as the control socket's utterance-end says it.
const char* end_name(UtteranceEnd end);
/// How long a cut utterance's mouth takes to ease to rest (the issue allows 100 ms).
inline constexpr double kRestEaseSeconds = 0.08;

/// An utterance begun (`started`) or ended (with `end`), for the control socket's events and
/// for the voice, which fades its sound out on an Interrupted end (the hook for ≤ 20 ms).
struct UtteranceNote {
  std::size_t serial = 0;  ///< the number say() gave it (typed text is numbered too)
  bool started = false;
  UtteranceEnd end = UtteranceEnd::Done;
  std::string_view text;  ///< valid during the call
  double time = 0;        ///< the kiosk clock at the note
};
using UtteranceFn = std::function<void(const UtteranceNote&)>;
/// The visitor pressed Enter on `text`: true when it was taken (sent to an agent) and is not
/// to be said (on_enter = send); false to say it as without a handler.
using EnterFn = std::function<bool(std::string_view text, double now)>;

/// Turns text into a track (the speech pipeline, or a stand-in in tests).
using Speaker = std::function<core::Track(std::string_view utf8)>;

class KioskState {
 public:
  KioskState(KioskOptions options, Speaker speaker);

  /// Applies one input event at time `now`.
  void handle(const platform::InputEvent& event, double now);

  /// Advances to time `now` (ends utterances, starts queued ones, schedules blinks) and says
  /// what to draw. `now` must not go backwards.
  KioskFrame frame(double now);

  /// With growing_speech: utterance `id` (spoken_count() once it began) now has `track`, its
  /// chunks made so far joined, and `complete` once the last has come. Until then it holds at
  /// the end of what is made instead of ending there. Ignored for an utterance not being said.
  void grow(std::size_t id, core::Track track, bool complete);
  /// The sound's clock for the next frame(): `seconds` of utterance `id` are heard when that
  /// frame is seen, so frame() samples its track there (the utterance's start moves to match).
  /// Without a call (no sound card) the frame clock runs on from where the sound left it.
  void hear(std::size_t id, double seconds);

  /// An agent's utterance (kiosk_state_utterances.cpp): queued behind what is being said, or
  /// with `interrupt` said now, the current one ending as interrupted and the queue kept.
  /// Returns its serial, which its notes carry.
  std::size_t say(std::string text, bool interrupt, double now);
  /// Barge-in: the current utterance ends (interrupted) and the mouth eases to rest within
  /// kRestEaseSeconds; with `clear_queue` every queued one ends as dropped, else the next starts.
  void stop(bool clear_queue, double now);
  /// Waiting for an agent's answer: the caption keeps `text` with an ellipsis. Empty: no more.
  void set_waiting(std::string text);
  /// Ends a queued utterance as dropped (an agent's stream cut short); nothing if not queued.
  void drop_queued(std::size_t serial, double now);
  /// Captions off: frame() leaves spoken, typed and notice empty (set by the control socket).
  void set_captions(bool on) { captions_ = on; }
  bool captions() const { return captions_; }
  /// A short message on screen for a few seconds (no agent connected, ...).
  void show_notice(std::string text, double now) { set_notice(std::move(text), now); }
  void set_listener(UtteranceFn fn) { listener_ = std::move(fn); }
  void set_enter_handler(EnterFn fn) { on_enter_ = std::move(fn); }

  /// The utterance being said: its serial (0 when none), its text, its track and the time into
  /// it at `now` (kiosk clock), for the control socket's word and viseme events.
  std::size_t speaking_serial() const { return speaking_ ? speaking_serial_ : 0; }
  const std::string& speaking_text() const { return speaking_text_; }
  const core::Track& track() const { return track_; }
  double utterance_time(double now) const { return now - speech_start_; }
  std::size_t queued() const { return queue_.size(); }

  KioskMode mode() const;
  const std::string& typed_utf8() const { return typed_utf8_; }
  std::size_t dropped() const { return dropped_; }
  /// Counts the utterances begun, for tests and logs.
  std::size_t spoken_count() const { return spoken_count_; }

 private:
  struct Queued {
    std::size_t serial;
    std::string text;
  };
  std::size_t submit(std::string text, double now, std::size_t capacity);  // say now, or queue
  void start(Queued next, double now);
  void end_current(UtteranceEnd how, double now);
  void note(std::size_t serial, bool started, UtteranceEnd end, std::string_view text, double t);
  void ease_to_rest(core::VisemeBlend& sample, double now) const;
  void set_notice(std::string text, double now);
  void sync_typed();
  float blink_weight(double now);

  KioskOptions opt_;
  Speaker speaker_;
  std::u32string typed_;
  std::string typed_utf8_;
  std::deque<Queued> queue_;
  std::string speaking_text_, last_said_;
  core::Track track_;
  bool speaking_ = false;
  double speech_start_ = 0;
  bool complete_ = true;         // growing speech: the last chunk has come
  std::optional<double> heard_;  // hear() for the next frame
  std::string notice_;
  double notice_until_ = 0;
  double last_key_time_ = 0;
  double next_blink_ = -1, blink_start_ = -1;
  std::uint32_t rng_;
  std::size_t dropped_ = 0, spoken_count_ = 0;
  std::size_t next_serial_ = 1, speaking_serial_ = 0;
  UtteranceFn listener_;
  EnterFn on_enter_;
  std::string waiting_;                            // the visitor's text sent to the agent
  std::string waiting_caption_;                    // waiting_ and an ellipsis
  core::VisemeBlend last_sample_{}, rest_from_{};  // where the mouth was when speech was cut
  double rest_start_ = -1;
  bool captions_ = true;
};

}  // namespace talkface::app
