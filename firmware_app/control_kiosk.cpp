/// \file control_kiosk.cpp
/// KioskControl's frame: the socket polled, utterance notes and the visitor's Enter turned into
/// events, streamed text released on quiet, word and viseme events as they are seen, the
/// waiting timeout, wall-clock pacing of headless runs; and open_control.

#include "control_kiosk.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "kiosk.hpp"
#include "talkface/core/text/text_normalizer.hpp"
#include "talkface/core/viseme.hpp"

namespace talkface::app {

namespace ctl = platform::control;

namespace {
// Event times to the millisecond: a frame lasts 16 ms or more, and the lines stay short.
double ms(double seconds) { return std::round(seconds * 1000.0) / 1000.0; }
}  // namespace

void ControlArgs::add_to(CLI::App& app) {
  app.add_option("--control", socket,
                 "Control socket for agents (docs/control.md), e.g. /run/talkface/control.sock");
  app.add_option("--on-enter", on_enter,
                 "Enter: say the text, send it to the agents (a typed event), or both")
      ->check(CLI::IsMember({"say", "send", "both"}));
  app.add_option("--frame-times", frame_times,
                 "With --control: write each frame's start (steady clock, ns) to FILE, a line a "
                 "frame");
}

core::Status open_control(Kiosk& k, const ControlArgs& args) {
  if (!args.socket.empty()) k.config.control_socket = args.socket;
  if (!args.on_enter.empty()) k.config.on_enter = *parse_on_enter(args.on_enter);
  if (k.config.control_socket.empty()) {
    if (k.config.on_enter != OnEnter::Say)
      return core::Error{
          "on_enter = send or both needs a control socket (--control PATH or "
          "[control] control_socket)"};
    if (!args.frame_times.empty())
      return core::Error{"--frame-times needs a control socket (--control PATH)"};
    return {};
  }
  std::FILE* frame_times = nullptr;
  if (!args.frame_times.empty()) {
    frame_times = std::fopen(args.frame_times.c_str(), "we");
    if (frame_times == nullptr)
      return core::Error{"--frame-times " + args.frame_times + ": " + std::strerror(errno)};
  }
  ctl::ServerOptions o;
  o.path = k.config.control_socket;
  o.limits.max_say_bytes = std::size_t(k.config.max_say_bytes);
  auto server = ctl::ControlServer::listen(
      std::move(o), [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
  if (!server) {
    if (frame_times) std::fclose(frame_times);
    return server.error();
  }
  k.control = std::make_unique<KioskControl>(k, std::move(server.value()), frame_times);
  return {};
}

KioskControl::KioskControl(Kiosk& kiosk, ctl::ControlServer server, std::FILE* frame_times)
    : k_(kiosk), server_(std::move(server)), frame_times_(frame_times) {
  limits_.max_say_bytes = std::size_t(k_.config.max_say_bytes);
  k_.state->set_listener([this](const UtteranceNote& n) { on_note(n); });
  if (k_.config.on_enter != OnEnter::Say) {
    k_.state->set_enter_handler([this](std::string_view text, double now) {
      on_typed(text, now);
      // send: the agent answers (unless none is there to); both: said as well
      return k_.config.on_enter == OnEnter::Send && server_.client_count() > 0;
    });
  }
}

KioskControl::~KioskControl() {
  if (frame_times_) std::fclose(frame_times_);
}

void KioskControl::on_typed(std::string_view text, double now) {
  if (server_.client_count() == 0) {
    k_.state->show_notice("No agent is connected to answer", now);
    return;
  }
  server_.broadcast(ctl::event_line("typed", {{"text", text}}));
  if (k_.config.on_enter == OnEnter::Send) {
    k_.state->set_waiting(std::string(text));
    waiting_since_ = now;
  }
}

void KioskControl::on_note(const UtteranceNote& n) {
  if (cut_.erase(n.serial)) return;  // a cut stream's queued chunk: its end is said already
  std::string name;
  if (const auto it = serials_.find(n.serial); it != serials_.end()) {
    name = it->second;
  } else if (naming_) {
    name = *naming_;
    serials_[n.serial] = name;
    named_[name].serials.insert(n.serial);
  } else {
    // The visitor's own text (on_enter = say or both) or the kiosk's "no answer": reported
    // under a name of the kiosk's, so agents see everything the face says.
    const std::string kiosk = "kiosk-" + std::to_string(n.serial);
    if (n.started)
      server_.broadcast(
          ctl::event_line("utterance-start", {{"utterance", kiosk}, {"text", n.text}}));
    else
      server_.broadcast(
          ctl::event_line("utterance-end", {{"utterance", kiosk}, {"status", end_name(n.end)}}));
    return;
  }
  Named& u = named_.at(name);
  if (n.started) {
    if (!u.started)
      server_.broadcast(
          ctl::event_line("utterance-start", {{"utterance", name}, {"text", n.text}}));
    u.started = true;
    return;
  }
  u.serials.erase(n.serial);
  serials_.erase(n.serial);
  if (n.end != UtteranceEnd::Done) {
    // A chunk cut short ends its whole stream; the stream's chunks still queued go silently.
    const std::set<std::size_t> rest = u.serials;
    finish(u, n.end);
    for (std::size_t s : rest) {
      serials_.erase(s);
      cut_.insert(s);
      k_.state->drop_queued(s, n.time);
    }
    return;
  }
  if (u.serials.empty() && (!u.stream || (u.final_text && u.pending.empty())))
    finish(u, UtteranceEnd::Done);
}

void KioskControl::finish(Named& u, UtteranceEnd how) {
  const std::string name = u.name;  // u goes with the erase
  if (u.stream && !u.final_text) {
    ended_streams_.push_back(name);
    if (ended_streams_.size() > 256) ended_streams_.pop_front();
  }
  server_.broadcast(
      ctl::event_line("utterance-end", {{"utterance", name}, {"status", end_name(how)}}));
  named_.erase(name);
}

void KioskControl::streams_frame(double now) {
  std::vector<std::string> quiet;
  for (const auto& [name, u] : named_)
    if (u.stream && !u.pending.empty() && now - u.last_text >= k_.config.append_quiet_s)
      quiet.push_back(name);
  for (const std::string& name : quiet) {
    Named& u = named_.at(name);
    release(u.name, std::exchange(u.pending, {}), now);
  }
}

void KioskControl::words_frame(double now) {
  const KioskState& st = *k_.state;
  const std::size_t serial = st.speaking_serial();
  if (serial == 0) return;
  if (serial != cursor_.serial) {
    const auto it = serials_.find(serial);
    const std::string name = it != serials_.end() ? it->second : "kiosk-" + std::to_string(serial);
    // A stream's chunks number their words on from the chunk before.
    cursor_.base = name == cursor_.name ? cursor_.base + cursor_.words.size() : 0;
    cursor_.name = name;
    cursor_.serial = serial;
    cursor_.cue = 0;
    cursor_.last_word = -1;
    cursor_.words.clear();
    for (const core::TextToken& t : core::normalize_text(st.speaking_text()).tokens)
      if (t.kind == core::TextToken::Kind::Word) cursor_.words.push_back(t.text);
  }
  const double t = st.utterance_time(now);
  const auto& cues = st.track().cues();
  for (; cursor_.cue < cues.size() && cues[cursor_.cue].start <= t; ++cursor_.cue) {
    const core::TrackCue& c = cues[cursor_.cue];
    if (c.word >= 0 && c.word != cursor_.last_word) {
      cursor_.last_word = c.word;
      const std::size_t w = std::size_t(c.word);
      server_.broadcast(ctl::event_line(
          "word", {{"utterance", cursor_.name},
                   {"index", cursor_.base + w},
                   {"word", w < cursor_.words.size() ? cursor_.words[w] : std::string()},
                   {"time", ms(c.start)}}));
    }
    server_.broadcast(
        ctl::event_line("viseme", {{"value", std::string(core::viseme_name(c.viseme))},
                                   {"start", ms(c.start)},
                                   {"end", ms(c.end)}}),
        /*viseme_only=*/true);
  }
}

void KioskControl::pace(double clock_s) {
  // Headless frames are made as fast as they can be; with agents driving the kiosk live they
  // must come at the rate they show (frame i at i / fps seconds of the wall clock).
  const auto now = std::chrono::steady_clock::now();
  if (!wall_start_)
    wall_start_ = now - std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(clock_s));
  const auto due = *wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(clock_s));
  if (due > now) std::this_thread::sleep_until(due);
}

void KioskControl::frame(const platform::display::FrameTiming& ft, bool headless) {
  if (headless) pace(ft.clock_s);
  if (frame_times_)  // buffered by stdio: a write(2) every few hundred frames
    std::fprintf(frame_times_, "%lld\n",
                 static_cast<long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::steady_clock::now().time_since_epoch())
                                            .count()));
  const double now = ft.clock_s;
  ++frames_;
  server_.poll([&](ctl::ClientId c, std::string_view line) { on_line(c, line, now); },
               [](ctl::ClientId) {});
  sets_frame();
  streams_frame(now);
  if (waiting_since_ >= 0 && now - waiting_since_ >= k_.config.answer_timeout_s) {
    waiting_since_ = -1;
    k_.state->set_waiting({});
    k_.state->say("No answer.", false, now);
  }
  words_frame(now);
  const KioskMode mode = k_.state->mode();
  if (said_mode_ != mode) {
    said_mode_ = mode;
    server_.broadcast(ctl::event_line("mode", {{"mode", mode_name(mode)}}));
  }
}

void KioskControl::on_line(ctl::ClientId client, std::string_view line, double now) {
  ++requests_;
  auto parsed = ctl::parse_request(line, limits_);
  if (auto* e = std::get_if<ctl::RequestError>(&parsed)) {
    ++errors_;
    server_.send(client, ctl::reply_error(e->id, e->message));
    return;
  }
  if (auto reply = handle(client, std::get<ctl::Request>(parsed), now))
    server_.send(client, *reply);
}

}  // namespace talkface::app
