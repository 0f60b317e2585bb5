#pragma once
/// \file input_event.hpp
/// InputEvent: the one input type the app sees. HID keyboards (hidapi), the GPIO button
/// (libgpiod), standard input and scripted input all produce these; the app never sees a
/// device API. Plain data, fixed size, so events travel through bounded queues without
/// allocating.

#include <cstdint>

namespace talkface::platform {

/// Editing and control keys; printable keys arrive as Kind::Text after the keyboard layout.
enum class Key : std::uint8_t { Enter, Backspace, Escape, Delete, Left, Right, Home, End, Tab };

/// How long the GPIO button was held: short (say / repeat) or long (clear).
enum class Press : std::uint8_t { Short, Long };

struct InputEvent {
  enum class Kind : std::uint8_t {
    Text,           ///< a character typed, after layout and modifiers (`text`)
    Key,            ///< an editing or control key (`key`)
    Button,         ///< the GPIO button was pressed and released (`press`)
    DeviceAdded,    ///< a keyboard or button came (`device` names it)
    DeviceRemoved,  ///< a keyboard went away (`device` names it)
  };
  Kind kind = Kind::Text;
  /// Seconds on the monotonic clock the event source was given (a simulated clock in tests).
  double time = 0;
  char32_t text = 0;  ///< Kind::Text: one Unicode code point
  Key key = Key::Enter;
  Press press = Press::Short;
  char device[48] = {};  ///< DeviceAdded / DeviceRemoved: a short name, NUL-terminated
};

}  // namespace talkface::platform
