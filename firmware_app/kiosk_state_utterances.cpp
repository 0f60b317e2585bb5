/// \file kiosk_state_utterances.cpp
/// KioskState's side of the control socket: agents' utterances (say, interrupt, stop), the
/// notes each utterance's start and end give (exactly one end each), the mouth eased to rest
/// when speech is cut, and the waiting caption of on_enter = send.

#include <algorithm>

#include "kiosk_state.hpp"

namespace talkface::app {
namespace {

// An agent may queue more than a visitor can type ahead (KioskOptions::queue_capacity): a
// multi-sentence answer sent as several says must not lose its end.
constexpr std::size_t kAgentQueue = 64;

float smoothstep(double x) {
  const double t = std::clamp(x, 0.0, 1.0);
  return float(t * t * (3 - 2 * t));
}

}  // namespace

const char* end_name(UtteranceEnd end) {
  static constexpr const char* kNames[] = {"done", "interrupted", "dropped"};
  return kNames[int(end)];
}

void KioskState::note(std::size_t serial, bool started, UtteranceEnd end, std::string_view text,
                      double t) {
  if (listener_) listener_(UtteranceNote{serial, started, end, text, t});
}

void KioskState::end_current(UtteranceEnd how, double now) {
  if (!speaking_) return;
  speaking_ = false;
  rest_from_ = last_sample_;  // the mouth eases from here to rest (frame: ease_to_rest)
  rest_start_ = now;
  note(speaking_serial_, false, how, speaking_text_, now);
}

std::size_t KioskState::say(std::string text, bool interrupt, double now) {
  waiting_.clear();  // the agent's answer has come
  waiting_caption_.clear();
  if (interrupt && speaking_) {
    end_current(UtteranceEnd::Interrupted, now);
    const std::size_t serial = next_serial_++;
    start({serial, std::move(text)}, now);
    return serial;
  }
  return submit(std::move(text), now, std::max(kAgentQueue, opt_.queue_capacity));
}

void KioskState::stop(bool clear_queue, double now) {
  end_current(UtteranceEnd::Interrupted, now);
  if (clear_queue) {
    while (!queue_.empty()) {
      const Queued q = std::move(queue_.front());
      queue_.pop_front();
      note(q.serial, false, UtteranceEnd::Dropped, q.text, now);
    }
  } else if (!queue_.empty()) {
    Queued next = std::move(queue_.front());
    queue_.pop_front();
    start(std::move(next), now);
  }
}

void KioskState::drop_queued(std::size_t serial, double now) {
  const auto it = std::find_if(queue_.begin(), queue_.end(),
                               [&](const Queued& q) { return q.serial == serial; });
  if (it == queue_.end()) return;
  const Queued q = std::move(*it);
  queue_.erase(it);
  note(q.serial, false, UtteranceEnd::Dropped, q.text, now);
}

void KioskState::set_waiting(std::string text) {
  waiting_ = std::move(text);
  waiting_caption_ = waiting_.empty() ? std::string() : waiting_ + " \u2026";
}

void KioskState::ease_to_rest(core::VisemeBlend& sample, double now) const {
  if (rest_start_ < 0 || now - rest_start_ >= kRestEaseSeconds) return;
  // The cut mouth's keys fade out as CM's weight rises to 1 (smoothstep: no jerk at either end).
  const float e = smoothstep((now - rest_start_) / kRestEaseSeconds);
  core::VisemeBlend b = rest_from_;
  float cm = e;
  std::uint8_t n = 0;
  for (std::uint8_t i = 0; i < b.count; ++i) {
    if (b.keys[i].viseme == core::Viseme::CM) {
      cm += b.keys[i].weight * (1 - e);
    } else if (n + 1 < core::kMaxVisemeBlend) {  // room kept for CM
      b.keys[n++] = {b.keys[i].viseme, b.keys[i].weight * (1 - e)};
    } else {
      cm += b.keys[i].weight * (1 - e);  // no room: that share rests already
    }
  }
  b.keys[n++] = {core::Viseme::CM, cm};
  b.count = n;
  sample = b;
}

}  // namespace talkface::app
