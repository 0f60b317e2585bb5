#pragma once
/// \file control_kiosk.hpp
/// KioskControl: the control socket joined to the kiosk (docs/control.md). Once a frame, from
/// the frame loop and never waiting: requests read from the socket act on the KioskState (say,
/// append, stop, status, set, subscribe), and the state's utterances, words, mode and (for
/// subscribers) visemes go out as events. With on_enter = send the visitor's text goes to the
/// agents as a `typed` event and the kiosk waits for an answer, saying "no answer" after
/// answer_timeout_s. A headless run with a control socket paces its frames to the wall clock,
/// so agents and tests can drive it live.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "control/control_server.hpp"
#include "display/frame_timing.hpp"
#include "kiosk_state.hpp"
#include "speech/flite_voice.hpp"
#include "talkface/core/result.hpp"

// Forward-declared: the options are added in the .cpp, so that every file that includes this
// header does not parse CLI11 (about a fifth of a translation unit's compile time here).
namespace CLI {
class App;
}  // namespace CLI

namespace talkface::app {

struct Kiosk;

/// `talkface run`'s flags for the socket, over the config's [control] section.
struct ControlArgs {
  std::string socket;    ///< --control PATH
  std::string on_enter;  ///< --on-enter say|send|both
  /// --frame-times FILE: each frame's start on the steady clock, after its pacing (bench/
  /// control_frames_bench.cpp measures the frame intervals with it).
  std::string frame_times;
  void add_to(CLI::App& app);
};

class KioskControl {
 public:
  /// `frame_times` (may be null): the file each frame's start is written to.
  KioskControl(Kiosk& kiosk, platform::control::ControlServer server, std::FILE* frame_times);
  ~KioskControl();
  KioskControl(const KioskControl&) = delete;
  KioskControl& operator=(const KioskControl&) = delete;

  /// After the state's frame at `ft.clock_s`: requests in, events out; `headless` runs are
  /// paced to the wall clock here.
  void frame(const platform::display::FrameTiming& ft, bool headless);

 private:
  // An utterance as agents name it: a say (one KioskState utterance) or an append stream (one
  // or more, a chunk each as sentence ends, quiet or final release its text).
  struct Named {
    std::string name;
    bool stream = false;
    std::string pending;            // stream: text not yet released
    double last_text = 0;           // stream: when text last came
    bool final_text = false;        // stream: final has come
    std::size_t bytes = 0;          // stream: all text so far, against max_say_bytes
    std::set<std::size_t> serials;  // its KioskState utterances not yet ended
    bool started = false;           // utterance-start sent
    std::size_t word_base = 0;      // stream: words of the chunks before this one
  };
  struct Cursor {  // where word and viseme events have got to in the current utterance
    std::size_t serial = 0;
    std::size_t cue = 0;
    int last_word = -1;
    std::vector<std::string> words;  // the utterance's words as the track numbers them
    std::string name;
    std::size_t base = 0;  // index of words[0] in its named utterance
  };

  void on_line(platform::control::ClientId client, std::string_view line, double now);
  void on_note(const UtteranceNote& n);
  void on_typed(std::string_view text, double now);
  // control_commands.cpp: the reply line, or none yet (a set whose voice the worker opens)
  std::optional<std::string> handle(platform::control::ClientId client,
                                    const platform::control::Request& r, double now);
  std::string say(const platform::control::Request& r, double now);
  std::string append(const platform::control::Request& r, double now);
  std::string status(const platform::control::Request& r, double now);
  std::optional<std::string> set(platform::control::ClientId client,
                                 const platform::control::Request& r);
  // A set taken whole: `voice` is the one opened for it (null: the pipeline's own, or unchanged)
  std::string apply_set(const platform::control::Request& r,
                        std::shared_ptr<const platform::speech::FliteVoice> voice);
  void sets_frame();  // the sets whose voices the worker has opened (or not): taken, answered
  void release(const std::string& name, std::string text, double now);  // a chunk to the state
  void bind(const std::string& name, std::size_t serial);  // after state.say: a queued one
  void finish(Named& n, UtteranceEnd how);                 // utterance-end, and the name freed
  void streams_frame(double now);
  void words_frame(double now);
  void pace(double clock_s);

  Kiosk& k_;
  platform::control::ControlServer server_;
  platform::control::ProtocolLimits limits_;
  std::map<std::string, Named> named_;          // live names
  std::map<std::size_t, std::string> serials_;  // KioskState serial -> name
  std::optional<std::string> naming_;           // the name the next start or drop is for
  std::set<std::size_t> cut_;                   // dropped chunks of a stream that has ended
  // Streams ended before their final append (a stop, an interrupt): a later append to one is
  // refused rather than starting a second utterance of the same name. The latest 256 kept.
  std::deque<std::string> ended_streams_;
  std::optional<KioskMode> said_mode_;
  Cursor cursor_;
  struct PendingSet {  // a set waiting for its voice to open on the speech worker
    platform::control::ClientId client = 0;
    platform::control::Request request;
  };
  std::map<std::size_t, PendingSet> pending_sets_;  // by KioskVoice::open_voice's ticket
  std::uint64_t frames_ = 0;                        // frames seen, for status
  double waiting_since_ = -1;
  std::uint64_t assigned_ = 0;  // names given to says without an id: u1, u2, ...
  std::uint64_t requests_ = 0, errors_ = 0;
  std::optional<std::chrono::steady_clock::time_point> wall_start_;
  std::FILE* frame_times_ = nullptr;  // owned; one line a frame: nanoseconds
};

/// Opens the socket when --control or control_socket names one (k.control stays empty when
/// neither does) and hooks it to k.state. An unusable path is an error naming it.
core::Status open_control(Kiosk& k, const ControlArgs& args);

}  // namespace talkface::app
