#include "input/keyboard_layout.hpp"

#include <xkbcommon/xkbcommon-compose.h>
#include <xkbcommon/xkbcommon-keysyms.h>
#include <xkbcommon/xkbcommon.h>

#include <cstdarg>
#include <cstdio>

#include "input/hid_usage_table.hpp"

namespace talkface::platform::input {
namespace detail {

struct XkbKeymap {
  xkb_context* context = nullptr;
  xkb_keymap* keymap = nullptr;
  xkb_compose_table* compose = nullptr;
  XkbKeymap() = default;
  XkbKeymap(const XkbKeymap&) = delete;
  XkbKeymap& operator=(const XkbKeymap&) = delete;
  ~XkbKeymap() {
    xkb_compose_table_unref(compose);
    xkb_keymap_unref(keymap);
    xkb_context_unref(context);
  }
};

struct XkbState {
  std::shared_ptr<const XkbKeymap> keymap;
  xkb_state* state = nullptr;
  xkb_compose_state* compose = nullptr;
  XkbState() = default;
  XkbState(const XkbState&) = delete;
  XkbState& operator=(const XkbState&) = delete;
  ~XkbState() {
    xkb_compose_state_unref(compose);
    xkb_state_unref(state);
  }
};

}  // namespace detail

namespace {

constexpr xkb_keycode_t kEvdevOffset = 8;  // XKB key codes are evdev codes + 8
constexpr xkb_keycode_t kEvdevNumLock = 69;

// xkbcommon logs to stderr by default; collect its errors for our own message instead.
thread_local std::string* g_xkb_log = nullptr;
void xkb_log(xkb_context*, xkb_log_level, const char* format, va_list args) {
  if (g_xkb_log == nullptr) return;
  char buf[256];
  std::vsnprintf(buf, sizeof buf, format, args);
  std::string line = buf;
  while (!line.empty() && line.back() == '\n') line.pop_back();
  if (!g_xkb_log->empty()) *g_xkb_log += "; ";
  *g_xkb_log += line;
}

KeyOutput output_for(xkb_keysym_t sym, std::uint32_t utf32) {
  KeyOutput o;
  auto key = [&](Key k) {
    o.kind = KeyOutput::Kind::Key;
    o.key = k;
    return o;
  };
  switch (sym) {
    case XKB_KEY_Return:
    case XKB_KEY_KP_Enter: return key(Key::Enter);
    case XKB_KEY_BackSpace: return key(Key::Backspace);
    case XKB_KEY_Escape: return key(Key::Escape);
    case XKB_KEY_Delete:
    case XKB_KEY_KP_Delete: return key(Key::Delete);
    case XKB_KEY_Left:
    case XKB_KEY_KP_Left: return key(Key::Left);
    case XKB_KEY_Right:
    case XKB_KEY_KP_Right: return key(Key::Right);
    case XKB_KEY_Home:
    case XKB_KEY_KP_Home: return key(Key::Home);
    case XKB_KEY_End:
    case XKB_KEY_KP_End: return key(Key::End);
    case XKB_KEY_Tab:
    case XKB_KEY_ISO_Left_Tab:
    case XKB_KEY_KP_Tab: return key(Key::Tab);
    default: break;
  }
  // Control characters (Ctrl+letter gives 0x01..0x1a) and DEL are no text.
  if (utf32 >= 0x20 && utf32 != 0x7F && utf32 <= 0x10FFFF) {
    o.kind = KeyOutput::Kind::Text;
    o.text = utf32;
  }
  return o;
}

// The first code point of a short UTF-8 string (a composed character), or 0.
char32_t first_code_point(const char* s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s);
  if (p[0] < 0x80) return p[0];
  int extra = p[0] >= 0xF0 ? 3 : p[0] >= 0xE0 ? 2 : p[0] >= 0xC0 ? 1 : -1;
  if (extra < 0) return 0;
  char32_t c = p[0] & (0x3F >> extra);
  for (int k = 1; k <= extra; ++k) {
    if ((p[k] & 0xC0) != 0x80) return 0;
    c = (c << 6) | (p[k] & 0x3F);
  }
  return c;
}

xkb_keycode_t keycode(std::uint8_t usage) {
  const std::uint16_t evdev = hid_usage_to_evdev(usage);
  return evdev == 0 ? XKB_KEYCODE_INVALID : evdev + kEvdevOffset;
}

}  // namespace

core::Result<KeyboardLayout> KeyboardLayout::create(std::string_view name) {
  std::string layout(name), variant;
  if (const auto open = layout.find('('); open != std::string::npos) {
    const auto close = layout.find(')', open);
    if (close == std::string::npos || close != layout.size() - 1)
      return core::Error{"hid: layout '" + std::string(name) +
                         "': expected LAYOUT or LAYOUT(VARIANT)"};
    variant = layout.substr(open + 1, close - open - 1);
    layout.resize(open);
  }
  if (layout.empty()) return core::Error{"hid: layout is empty"};

  auto km = std::make_shared<detail::XkbKeymap>();
  // No environment names: XKB_DEFAULT_LAYOUT and friends must not override the config.
  km->context = xkb_context_new(XKB_CONTEXT_NO_ENVIRONMENT_NAMES);
  if (km->context == nullptr) return core::Error{"hid: xkb: cannot create a context"};
  std::string log;
  g_xkb_log = &log;
  xkb_context_set_log_fn(km->context, xkb_log);
  xkb_context_set_log_level(km->context, XKB_LOG_LEVEL_ERROR);
  const xkb_rule_names names{"evdev", "pc105", layout.c_str(), variant.c_str(), ""};
  km->keymap = xkb_keymap_new_from_names(km->context, &names, XKB_KEYMAP_COMPILE_NO_FLAGS);
  if (km->keymap == nullptr) {
    g_xkb_log = nullptr;
    return core::Error{"hid: layout '" + std::string(name) + "': xkb cannot compile it" +
                       (log.empty() ? std::string() : " (" + log + ")")};
  }
  // A fixed locale, not the environment's: a kiosk's service often runs with LANG=C.
  km->compose =
      xkb_compose_table_new_from_locale(km->context, "en_US.UTF-8", XKB_COMPOSE_COMPILE_NO_FLAGS);
  g_xkb_log = nullptr;
  return KeyboardLayout(std::move(km), std::string(name));
}

bool KeyboardLayout::composes() const { return keymap_->compose != nullptr; }

KeyboardState KeyboardLayout::new_state() const {
  auto s = std::make_unique<detail::XkbState>();
  s->keymap = keymap_;
  s->state = xkb_state_new(keymap_->keymap);
  if (keymap_->compose != nullptr)
    s->compose = xkb_compose_state_new(keymap_->compose, XKB_COMPOSE_STATE_NO_FLAGS);
  // Num Lock on, by pressing it, so that the keymap's own lock action sets the state.
  xkb_state_update_key(s->state, kEvdevNumLock + kEvdevOffset, XKB_KEY_DOWN);
  xkb_state_update_key(s->state, kEvdevNumLock + kEvdevOffset, XKB_KEY_UP);
  return KeyboardState(std::move(s));
}

KeyboardState::KeyboardState(std::unique_ptr<detail::XkbState> s) : s_(std::move(s)) {}
KeyboardState::KeyboardState(KeyboardState&&) noexcept = default;
KeyboardState& KeyboardState::operator=(KeyboardState&&) noexcept = default;
KeyboardState::~KeyboardState() = default;

KeyOutput KeyboardState::press(std::uint8_t usage) {
  const xkb_keycode_t code = keycode(usage);
  if (code == XKB_KEYCODE_INVALID) return {};
  const xkb_keysym_t sym = xkb_state_key_get_one_sym(s_->state, code);
  KeyOutput out = output_for(sym, xkb_state_key_get_utf32(s_->state, code));
  if (s_->compose != nullptr && sym != XKB_KEY_NoSymbol) {
    // Modifiers feed the compose state too, but leave it as it is (they are "ignored").
    if (xkb_compose_state_feed(s_->compose, sym) == XKB_COMPOSE_FEED_ACCEPTED) {
      switch (xkb_compose_state_get_status(s_->compose)) {
        case XKB_COMPOSE_COMPOSING: out = {}; break;
        case XKB_COMPOSE_CANCELLED:
          out = {};
          xkb_compose_state_reset(s_->compose);
          break;
        case XKB_COMPOSE_COMPOSED: {
          char buf[16];
          xkb_compose_state_get_utf8(s_->compose, buf, sizeof buf);
          const xkb_keysym_t composed = xkb_compose_state_get_one_sym(s_->compose);
          out = output_for(composed, first_code_point(buf));
          xkb_compose_state_reset(s_->compose);
          break;
        }
        case XKB_COMPOSE_NOTHING: break;
      }
    }
  }
  xkb_state_update_key(s_->state, code, XKB_KEY_DOWN);
  return out;
}

void KeyboardState::release(std::uint8_t usage) {
  const xkb_keycode_t code = keycode(usage);
  if (code != XKB_KEYCODE_INVALID) xkb_state_update_key(s_->state, code, XKB_KEY_UP);
}

KeyOutput KeyboardState::repeat(std::uint8_t usage) const {
  const xkb_keycode_t code = keycode(usage);
  if (code == XKB_KEYCODE_INVALID) return {};
  return output_for(xkb_state_key_get_one_sym(s_->state, code),
                    xkb_state_key_get_utf32(s_->state, code));
}

bool KeyboardState::repeats(std::uint8_t usage) const {
  const xkb_keycode_t code = keycode(usage);
  return code != XKB_KEYCODE_INVALID && xkb_keymap_key_repeats(s_->keymap->keymap, code) != 0;
}

bool KeyboardState::caps_lock() const {
  return xkb_state_mod_name_is_active(s_->state, XKB_MOD_NAME_CAPS, XKB_STATE_MODS_LOCKED) > 0;
}

}  // namespace talkface::platform::input
