#include "input/hid_keyboard.hpp"

#include <array>

namespace talkface::platform::input {
namespace {

bool repeatable(const KeyOutput& o) {
  if (o.kind == KeyOutput::Kind::Text) return true;
  if (o.kind != KeyOutput::Kind::Key) return false;
  return o.key == Key::Backspace || o.key == Key::Delete || o.key == Key::Left ||
         o.key == Key::Right;
}

std::string summarize(const std::vector<KeyboardReportFormat>& formats, bool ids) {
  std::string s;
  for (const auto& f : formats) {
    if (!s.empty()) s += "; ";
    if (ids) s += "report " + std::to_string(f.report_id) + ": ";
    std::size_t modifiers = 0, others = 0;
    for (const auto& b : f.bits) (b.usage >= 0xE0 && b.usage <= 0xE7 ? modifiers : others) += 1;
    std::string parts;
    auto add = [&](const std::string& p) { parts += (parts.empty() ? "" : ", ") + p; };
    if (modifiers) add(std::to_string(modifiers) + " modifiers");
    if (others) add(std::to_string(others) + "-key bitmap");
    for (const auto& a : f.arrays) add(std::to_string(a.count) + "-key array");
    s += parts + " in " + std::to_string(f.payload_bytes) + " bytes";
  }
  return s;
}

}  // namespace

core::Result<HidKeyboard> HidKeyboard::create(std::span<const std::uint8_t> descriptor,
                                              const KeyboardLayout& layout, RepeatConfig repeat,
                                              std::string name) {
  auto parsed = parse_report_descriptor(descriptor);
  if (!parsed) return core::Error{name + ": " + parsed.error().message};
  std::vector<KeyboardReportFormat> formats = find_keyboards(parsed.value());
  if (formats.empty())
    return core::Error{name + ": not a keyboard (" + describe_collections(parsed.value()) + ")"};
  std::string summary = summarize(formats, parsed.value().uses_report_ids);
  return HidKeyboard(HidKeyDecoder(std::move(formats), parsed.value().uses_report_ids),
                     layout.new_state(), repeat, std::move(name), std::move(summary));
}

void HidKeyboard::emit(const KeyOutput& o, double time, EventQueue& out) const {
  if (o.kind == KeyOutput::Kind::None) return;
  InputEvent e;
  e.time = time;
  if (o.kind == KeyOutput::Kind::Text) {
    e.kind = InputEvent::Kind::Text;
    e.text = o.text;
  } else {
    e.kind = InputEvent::Kind::Key;
    e.key = o.key;
  }
  out.push(e);
}

void HidKeyboard::tick(double now, EventQueue& out) {
  std::array<double, 8> times;  // more than 8 repeats per call means the app stalled: skip
  const std::size_t n = repeat_.due(now, times.data(), times.size());
  for (std::size_t k = 0; k < n; ++k) emit(state_.repeat(repeat_.usage()), times[k], out);
}

void HidKeyboard::on_report(std::span<const std::uint8_t> report, double now, EventQueue& out) {
  // No repeats are credited before a report: it waited in the kernel for an unknown part of
  // the gap since the last read, so a release in it may have come long before `now`. Crediting
  // the gap typed "helloooooooo" when a frame stalled between a key's press and its release
  // (found on the virtual board). Repeats for keys still held come from tick() after the
  // reports of a read are decoded.
  std::array<KeyTransition, kMaxTransitionsPerReport> t;
  const std::size_t n = decoder_.decode(report, t.data(), t.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (t[k].down) {
      const KeyOutput o = state_.press(t[k].usage);
      emit(o, now, out);
      if (repeatable(o) && state_.repeats(t[k].usage)) repeat_.press(t[k].usage, now);
    } else {
      state_.release(t[k].usage);
      repeat_.release(t[k].usage);
    }
  }
}

void HidKeyboard::reset() {
  std::array<KeyTransition, kMaxTransitionsPerReport> t;
  const std::size_t n = decoder_.release_all(t.data(), t.size());
  for (std::size_t k = 0; k < n; ++k) state_.release(t[k].usage);
  repeat_.stop();
}

}  // namespace talkface::platform::input
