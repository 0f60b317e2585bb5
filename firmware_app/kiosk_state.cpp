#include "kiosk_state.hpp"

#include <algorithm>
#include <cmath>

#include "talkface/core/utf8.hpp"

namespace talkface::app {
namespace {

constexpr double kNoticeSeconds = 3.0;
constexpr double kBlinkClose = 0.06, kBlinkHold = 0.04, kBlinkOpen = 0.10;  // seconds

bool blank(std::string_view s) {
  for (char c : s)
    if (c != ' ') return false;
  return true;
}

}  // namespace

const char* mode_name(KioskMode mode) {
  static constexpr const char* kNames[] = {"idle", "typing", "speaking", "waiting"};
  return kNames[int(mode)];
}

KioskState::KioskState(KioskOptions options, Speaker speaker)
    : opt_(std::move(options)), speaker_(std::move(speaker)), rng_(opt_.seed ? opt_.seed : 1) {}

KioskMode KioskState::mode() const {
  if (speaking_) return KioskMode::Speaking;
  if (!typed_.empty()) return KioskMode::Typing;
  return waiting_.empty() ? KioskMode::Idle : KioskMode::Waiting;
}

void KioskState::sync_typed() {
  typed_utf8_.clear();
  for (char32_t c : typed_) core::append_utf8(typed_utf8_, c);
}

void KioskState::set_notice(std::string text, double now) {
  notice_ = std::move(text);
  notice_until_ = now + kNoticeSeconds;
}

void KioskState::start(Queued next, double now) {
  track_ = speaker_(next.text);
  speaking_text_ = std::move(next.text);
  speaking_serial_ = next.serial;
  last_said_ = speaking_text_;
  speaking_ = true;
  speech_start_ = now;
  blink_start_ = -1;
  complete_ = !opt_.growing_speech;
  heard_.reset();
  ++spoken_count_;
  note(speaking_serial_, true, UtteranceEnd::Done, speaking_text_, now);
}

std::size_t KioskState::submit(std::string text, double now, std::size_t capacity) {
  if (blank(text)) return 0;
  const std::size_t serial = next_serial_++;
  if (!speaking_) {
    start({serial, std::move(text)}, now);
    return serial;
  }
  if (queue_.size() >= capacity) {
    ++dropped_;
    set_notice("Busy: " + std::to_string(capacity) + " waiting, that one was dropped", now);
    note(serial, false, UtteranceEnd::Dropped, text, now);
    return serial;
  }
  queue_.push_back({serial, std::move(text)});
  return serial;
}

void KioskState::handle(const platform::InputEvent& e, double now) {
  using Kind = platform::InputEvent::Kind;
  last_key_time_ = now;
  switch (e.kind) {
    case Kind::Text:
      if (e.text < 0x20 || e.text == 0x7F) break;  // control characters are not text
      if (typed_.size() >= opt_.max_chars) {
        set_notice("Text limit of " + std::to_string(opt_.max_chars) + " characters reached", now);
        break;
      }
      typed_ += e.text;
      sync_typed();
      break;
    case Kind::Key:
      switch (e.key) {
        case platform::Key::Enter: {
          std::string text = typed_utf8_;
          typed_.clear();
          sync_typed();
          if (blank(text) || !on_enter_ || !on_enter_(text, now))
            submit(std::move(text), now, opt_.queue_capacity);
          break;
        }
        case platform::Key::Backspace:
          if (!typed_.empty()) typed_.pop_back();
          sync_typed();
          break;
        case platform::Key::Escape:
          typed_.clear();
          sync_typed();
          break;
        default: break;  // cursor movement is not offered: the caption edits at its end only
      }
      break;
    case Kind::Button: {
      const ButtonAction a = e.press == platform::Press::Long ? opt_.long_press : opt_.short_press;
      const bool have_text = !blank(typed_utf8_);
      if (a == ButtonAction::Clear) {
        typed_.clear();
        sync_typed();
      } else if ((a == ButtonAction::Say || a == ButtonAction::SayOrRepeat) && have_text) {
        std::string text = typed_utf8_;
        typed_.clear();
        sync_typed();
        if (!on_enter_ || !on_enter_(text, now)) submit(std::move(text), now, opt_.queue_capacity);
      } else if ((a == ButtonAction::Repeat || a == ButtonAction::SayOrRepeat) &&
                 !last_said_.empty()) {
        submit(last_said_, now, opt_.queue_capacity);
      }
      break;
    }
    case Kind::DeviceAdded:
    case Kind::DeviceRemoved: break;  // the typed text is kept whatever the keyboards do
  }
}

float KioskState::blink_weight(double now) {
  if (!opt_.blink) return 0;
  auto next_interval = [&] {
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 17;
    rng_ ^= rng_ << 5;
    const double u = double(rng_) / 4294967296.0;
    return opt_.blink_min_s + u * (opt_.blink_max_s - opt_.blink_min_s);
  };
  if (next_blink_ < 0) next_blink_ = now + next_interval();
  if (blink_start_ < 0 && now >= next_blink_) blink_start_ = now;
  if (blink_start_ < 0) return 0;
  const double t = now - blink_start_;
  if (t >= kBlinkClose + kBlinkHold + kBlinkOpen) {
    blink_start_ = -1;
    next_blink_ = now + next_interval();
    return 0;
  }
  if (t < kBlinkClose) return float(t / kBlinkClose);
  if (t < kBlinkClose + kBlinkHold) return 1.f;
  return float(1.0 - (t - kBlinkClose - kBlinkHold) / kBlinkOpen);
}

void KioskState::grow(std::size_t id, core::Track track, bool complete) {
  if (!speaking_ || id != spoken_count_) return;
  track_ = std::move(track);
  complete_ = complete;
}

void KioskState::hear(std::size_t id, double seconds) {
  if (speaking_ && id == spoken_count_) heard_ = seconds;
}

KioskFrame KioskState::frame(double now) {
  // An utterance that has ended gives way to the next in the queue, which starts where the
  // last one ended so that queued speech keeps its rhythm.
  // Growing speech: the sound says how far in the utterance is; what is not made yet holds.
  if (speaking_ && heard_) speech_start_ = now - *heard_;
  heard_.reset();
  if (speaking_ && !complete_) speech_start_ = std::max(speech_start_, now - track_.duration());
  while (speaking_ && complete_ && now - speech_start_ >= track_.duration()) {
    const double ended = speech_start_ + track_.duration();
    speaking_ = false;
    note(speaking_serial_, false, UtteranceEnd::Done, speaking_text_, ended);
    if (!queue_.empty()) {
      Queued next = std::move(queue_.front());
      queue_.pop_front();
      start(std::move(next), ended);
    }
  }
  KioskFrame f;
  f.mode = mode();
  f.typed = typed_.empty() && !waiting_.empty() ? std::string_view(waiting_caption_)
                                                : std::string_view(typed_utf8_);
  f.queued = queue_.size();
  f.cursor_on = std::fmod(now - last_key_time_, 1.0) < 0.5;  // solid while typing, then blinks
  if (typed_.empty()) f.cursor_on = false;                   // waiting: the sent text, no cursor
  if (speaking_) {
    f.track_s = now - speech_start_;
    f.sample = track_.sample(f.track_s, opt_.coarticulation);
    last_sample_ = f.sample;
    f.spoken = speaking_text_;
    next_blink_ = -1;  // blink again some time after speech ends
  } else {
    f.sample = {};  // CM alone
    f.sample.count = 1;
    f.sample.keys[0] = {core::Viseme::CM, 1.0f};
    ease_to_rest(f.sample, now);
    f.blink = blink_weight(now);
  }
  if (now < notice_until_) f.notice = notice_;
  if (!captions_) f.spoken = f.typed = f.notice = {};
  return f;
}

}  // namespace talkface::app
