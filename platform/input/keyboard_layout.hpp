#pragma once
/// \file keyboard_layout.hpp
/// KeyboardLayout: HID key usages and modifiers to text, through libxkbcommon and the XKB
/// data Debian ships (xkb-data), so that every layout a desktop knows works here too: "us"
/// (the default), "de", "fr", "de(nodeadkeys)", ... Dead keys compose through the en_US.UTF-8
/// Compose table (libx11-data) when it is installed, and are dropped otherwise.
///
/// KeyboardLayout is the compiled keymap, shared by every keyboard; KeyboardState is the
/// modifier and lock state of one keyboard (Shift on one keyboard does not shift another).
/// No xkbcommon type leaves keyboard_layout.cpp.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "input/input_event.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::input {

namespace detail {
struct XkbKeymap;
struct XkbState;
}  // namespace detail

/// What a key press gives after the layout: nothing (a modifier, a dead key waiting for the
/// next key, Ctrl+letter), a character, or an editing key.
struct KeyOutput {
  enum class Kind : std::uint8_t { None, Text, Key };
  Kind kind = Kind::None;
  char32_t text = 0;
  Key key = Key::Enter;
  bool operator==(const KeyOutput&) const = default;
};

class KeyboardState;

/// A compiled XKB keymap (rules evdev, model pc105). Cheap to copy (shared, immutable).
class KeyboardLayout {
 public:
  /// `name` is an XKB layout, optionally with a variant in parentheses: "us", "de",
  /// "de(nodeadkeys)". Fails, naming the layout, when XKB cannot compile it.
  static core::Result<KeyboardLayout> create(std::string_view name);

  /// A fresh state: no modifiers, Caps Lock off, Num Lock on (so the keypad types digits,
  /// which is what a kiosk visitor expects).
  KeyboardState new_state() const;
  const std::string& name() const { return name_; }
  /// Whether dead keys compose (the Compose table loaded).
  bool composes() const;

 private:
  KeyboardLayout(std::shared_ptr<const detail::XkbKeymap> keymap, std::string name)
      : keymap_(std::move(keymap)), name_(std::move(name)) {}
  std::shared_ptr<const detail::XkbKeymap> keymap_;
  std::string name_;
};

/// The modifier, lock and compose state of one keyboard. Move-only.
class KeyboardState {
 public:
  KeyboardState(KeyboardState&&) noexcept;
  KeyboardState& operator=(KeyboardState&&) noexcept;
  ~KeyboardState();

  /// A key went down: its output under the current modifiers, then the state updated (Shift,
  /// Caps Lock, AltGr take effect for the keys after them).
  KeyOutput press(std::uint8_t usage);
  /// A key went up.
  void release(std::uint8_t usage);
  /// The output of a held key repeating: as press() but changing no state and composing
  /// nothing.
  KeyOutput repeat(std::uint8_t usage) const;
  /// Whether the layout lets the key repeat (letters do, modifiers and Caps Lock do not).
  bool repeats(std::uint8_t usage) const;
  bool caps_lock() const;

 private:
  friend class KeyboardLayout;
  explicit KeyboardState(std::unique_ptr<detail::XkbState> s);
  std::unique_ptr<detail::XkbState> s_;
};

}  // namespace talkface::platform::input
