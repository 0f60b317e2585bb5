#pragma once
/// \file hid_keyboard.hpp
/// HidKeyboard: one keyboard's input reports to InputEvents. It joins the pure pieces: the
/// report format found in the device's report descriptor, the decoder of key transitions,
/// the layout state (modifiers, locks, dead keys) and software auto-repeat. No device here:
/// HidKeyboardSource feeds it what hidraw delivers, tests feed it tables of reports.
///
/// Repeat applies to text and to Backspace, Delete, Left and Right. Enter, Escape, Tab, Home
/// and End do not repeat: a held Enter must not say the same text again and again.

#include <cstdint>
#include <span>
#include <string>

#include "input/event_queue.hpp"
#include "input/hid_key_decoder.hpp"
#include "input/key_repeat.hpp"
#include "input/keyboard_layout.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::input {

class HidKeyboard {
 public:
  /// Parses `descriptor` and keeps its keyboard reports. Fails when the descriptor does not
  /// parse or holds no keyboard collection (usage page 0x01, usage 0x06 with page-0x07
  /// keys); the message lists the collections it does hold.
  static core::Result<HidKeyboard> create(std::span<const std::uint8_t> descriptor,
                                          const KeyboardLayout& layout, RepeatConfig repeat,
                                          std::string name);

  /// One input report as read from hidraw, received at `now` (seconds): the events of its key
  /// transitions go into `out`, stamped `now`. It credits no repeats (when the report waited
  /// is unknown); call tick(now) after the reports of a read.
  void on_report(std::span<const std::uint8_t> report, double now, EventQueue& out);
  /// Repeats due at `now` into `out`. Call it whenever time passes.
  void tick(double now, EventQueue& out);
  /// Forgets every held key and stops repeat (the device went away, or was reopened).
  void reset();

  /// The next time tick() has something to do; +infinity when no key repeats.
  double next_wakeup() const { return repeat_.next_time(); }
  const std::string& name() const { return name_; }
  /// "boot keyboard, report 8 bytes" / "report 1: 8 modifiers, 6-key array; report 2: 120-key
  /// bitmap".
  const std::string& format_summary() const { return summary_; }
  std::size_t malformed_reports() const { return decoder_.malformed(); }

 private:
  HidKeyboard(HidKeyDecoder decoder, KeyboardState state, RepeatConfig repeat, std::string name,
              std::string summary)
      : decoder_(std::move(decoder)),
        state_(std::move(state)),
        repeat_(repeat),
        name_(std::move(name)),
        summary_(std::move(summary)) {}
  void emit(const KeyOutput& o, double time, EventQueue& out) const;

  HidKeyDecoder decoder_;
  KeyboardState state_;
  KeyRepeat repeat_;
  std::string name_;
  std::string summary_;
};

}  // namespace talkface::platform::input
