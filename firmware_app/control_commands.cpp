/// \file control_commands.cpp
/// The control socket's commands acting on the kiosk: hello, say, append, stop, status, set,
/// subscribe (docs/control.md). Each returns its reply line; events come from the notes the
/// state gives (control_kiosk.cpp).

#include <algorithm>
#include <cmath>

#include "control_kiosk.hpp"
#include "kiosk.hpp"
#include "kiosk_voice.hpp"
#include "speech/flite_voice.hpp"

namespace talkface::app {

namespace ctl = platform::control;
namespace sp = platform::speech;

namespace {

// The end of the last whole sentence in `text` (just past its mark and any closing quotes or
// brackets), when whitespace follows it; 0 when there is none yet. "3.14" and "e.g" are not
// sentence ends, as no space follows their dots.
std::size_t sentence_end(std::string_view text) {
  for (std::size_t i = text.size(); i-- > 0;) {
    const char c = text[i];
    if (c != ' ' && c != '\n' && c != '\t') continue;
    std::size_t j = i;
    while (j > 0 && (text[j - 1] == '"' || text[j - 1] == '\'' || text[j - 1] == ')')) --j;
    if (j > 0 && (text[j - 1] == '.' || text[j - 1] == '!' || text[j - 1] == '?')) return i;
  }
  return 0;
}

// The voices a set may name: the built-in ones, and the voice file in use if there is one.
ctl::Json voice_list(const std::string& current) {
  ctl::Json list = sp::FliteVoice::builtin_names();
  if (sp::FliteVoice::is_voice_file(current)) list.push_back(current);
  return list;
}

}  // namespace

void KioskControl::bind(const std::string& name, std::size_t serial) {
  // Started or dropped at once, on_note bound it (and a drop ended it); queued, it is bound here.
  const auto it = named_.find(name);
  if (serial == 0 || serials_.count(serial) || it == named_.end()) return;
  serials_[serial] = name;
  it->second.serials.insert(serial);
}

void KioskControl::release(const std::string& name, std::string text, double now) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return;
  waiting_since_ = -1;  // the agent's answer has begun
  naming_ = name;
  const std::size_t serial = k_.state->say(std::move(text), false, now);
  naming_.reset();
  bind(name, serial);
}

std::string KioskControl::say(const ctl::Request& r, double now) {
  std::string name = ctl::id_text(r.id);
  if (name.empty()) {
    do name = "u" + std::to_string(++assigned_);
    while (named_.count(name));
  } else if (named_.count(name)) {
    return ctl::reply_error(r.id, "say: utterance \"" + name + "\" is still in use");
  }
  named_[name].name = name;
  waiting_since_ = -1;
  naming_ = name;
  const std::size_t serial = k_.state->say(r.text, r.interrupt, now);
  naming_.reset();
  bind(name, serial);
  return ctl::reply_ok(r.id, {{"utterance", name}});
}

std::string KioskControl::append(const ctl::Request& r, double now) {
  const auto it = named_.find(r.utterance);
  if (it != named_.end() && !it->second.stream)
    return ctl::reply_error(r.id, "append: \"" + r.utterance + "\" names a say, not a stream");
  if (it == named_.end() &&
      std::find(ended_streams_.begin(), ended_streams_.end(), r.utterance) != ended_streams_.end())
    return ctl::reply_error(r.id,
                            "append: utterance \"" + r.utterance +
                                "\" has ended (stopped or interrupted) before its final text");
  Named& u = named_[r.utterance];
  if (u.bytes + r.text.size() > limits_.max_say_bytes) {
    const bool fresh = it == named_.end();
    if (fresh) named_.erase(r.utterance);
    return ctl::reply_error(r.id, "append: utterance \"" + r.utterance + "\" would be over the " +
                                      "limit of " + std::to_string(limits_.max_say_bytes) +
                                      " bytes");
  }
  u.name = r.utterance;
  u.stream = true;
  u.bytes += r.text.size();
  u.pending += r.text;
  u.last_text = now;
  u.final_text = u.final_text || r.final_text;
  const std::string name = u.name;  // u may go while its text is released
  if (u.final_text) {
    release(name, std::exchange(u.pending, {}), now);
  } else if (const std::size_t end = sentence_end(u.pending); end > 0) {
    std::string whole = u.pending.substr(0, end);
    u.pending.erase(0, end);
    release(name, std::move(whole), now);
  }
  // final with nothing left to say (or all of it said already): the stream ends now
  if (const auto left = named_.find(name);
      left != named_.end() && left->second.final_text && left->second.serials.empty())
    finish(left->second, UtteranceEnd::Done);
  return ctl::reply_ok(r.id, {{"utterance", name}});
}

std::string KioskControl::status(const ctl::Request& r, double now) {
  const KioskState& st = *k_.state;
  ctl::Json speaking = nullptr;
  if (const std::size_t s = st.speaking_serial()) {
    const auto it = serials_.find(s);
    speaking = {{"utterance", it != serials_.end() ? it->second : "kiosk-" + std::to_string(s)},
                {"text", st.speaking_text()},
                {"time", st.utterance_time(now)},
                {"duration", st.track().duration()}};
  }
  return ctl::reply_ok(r.id, {{"mode", mode_name(st.mode())},
                              {"speaking", speaking},
                              {"queue", st.queued()},
                              {"voice", k_.config.speech.voice},
                              {"wpm", k_.config.wpm},
                              {"volume", k_.config.speech.volume},
                              {"captions", st.captions()},
                              {"counters",
                               {{"said", st.spoken_count()},
                                {"dropped", st.dropped()},
                                {"clients", server_.client_count()},
                                {"refused", server_.refused()},
                                {"clients_dropped", server_.dropped()},
                                {"requests", requests_},
                                {"errors", errors_},
                                {"frames", frames_}}}});
}

std::optional<std::string> KioskControl::set(ctl::ClientId client, const ctl::Request& r) {
  // Everything is checked before anything changes: a set is taken whole or refused whole. The
  // ranges were checked by parse_request, the voice's name here; a voice to open goes to the
  // speech worker, and the set is taken (or refused) when it has (sets_frame).
  const bool new_voice = r.voice && *r.voice != k_.config.speech.voice;
  if (new_voice) {
    if (k_.speech.options().engine == SpeechEngine::None)
      return ctl::reply_error(r.id,
                              "set: \"voice\": the speech engine is none (silent), there is "
                              "no voice to change");
    if (auto ok = sp::FliteVoice::check_name(*r.voice); !ok)
      return ctl::reply_error(r.id, "set: " + ok.error().message);
    // Back to the pipeline's own voice: nothing to open (LiveSpeech's null).
    if (k_.voice && *r.voice != k_.speech.options().voice) {
      pending_sets_[k_.voice->open_voice(*r.voice)] = PendingSet{client, r};
      return std::nullopt;
    }
  }
  return apply_set(r, nullptr);
}

std::string KioskControl::apply_set(const ctl::Request& r,
                                    std::shared_ptr<const sp::FliteVoice> voice) {
  AppConfig& c = k_.config;
  const bool new_voice = r.voice && *r.voice != c.speech.voice;
  ctl::Json changed = ctl::Json::object();
  if (new_voice) c.speech.voice = *r.voice;
  if (r.voice) changed["voice"] = c.speech.voice;
  if (r.wpm) changed["wpm"] = c.wpm = *r.wpm;
  if (r.volume) changed["volume"] = c.speech.volume = int(std::lround(*r.volume));
  if (r.captions) {
    k_.state->set_captions(*r.captions);
    changed["captions"] = *r.captions;
  }
  // Utterances started from now on are made so; without a voice (engine none) the Speaker
  // reads the config's wpm as each starts.
  if (k_.voice) {
    LiveSpeech live = k_.voice->live();
    if (new_voice) live.voice = std::move(voice);
    live.wpm = c.wpm;
    live.volume = c.speech.volume;
    k_.voice->set_live(std::move(live));
  }
  return ctl::reply_ok(r.id, changed);
}

void KioskControl::sets_frame() {
  if (!k_.voice || pending_sets_.empty()) return;
  for (OpenedVoice& o : k_.voice->take_opened()) {
    const auto it = pending_sets_.find(o.ticket);
    if (it == pending_sets_.end()) continue;
    const PendingSet p = std::move(it->second);
    pending_sets_.erase(it);
    // A voice that did not open leaves everything as it was: the kiosk speaks on in its voice.
    // The set is taken even if its client has left (send drops the reply then).
    server_.send(p.client, o.voice ? apply_set(p.request, std::move(o.voice))
                                   : ctl::reply_error(p.request.id, "set: " + o.error));
  }
}

std::optional<std::string> KioskControl::handle(ctl::ClientId client, const ctl::Request& r,
                                                double now) {
  using ctl::Command;
  switch (r.cmd) {
    case Command::Hello:
      return ctl::reply_ok(r.id, {{"protocol", ctl::kProtocolVersion},
                                  {"talkface", TALKFACE_VERSION},
                                  {"voices", voice_list(k_.config.speech.voice)},
                                  {"limits",
                                   {{"max_say_bytes", limits_.max_say_bytes},
                                    {"max_line_bytes", limits_.max_line_bytes},
                                    {"max_clients", 16}}}});
    case Command::Say: return say(r, now);
    case Command::Append: return append(r, now);
    case Command::Stop: k_.state->stop(r.clear_queue, now); return ctl::reply_ok(r.id);
    case Command::Status: return status(r, now);
    case Command::Set: return set(client, r);
    case Command::Subscribe:
      server_.subscribe_visemes(client, *r.viseme);
      return ctl::reply_ok(r.id, {{"viseme", *r.viseme}});
  }
  return ctl::reply_error(r.id, "unknown command");
}

}  // namespace talkface::app
