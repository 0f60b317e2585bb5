#include "frame_size.hpp"

#include <charconv>
#include <string>

namespace talkface::app {

namespace {

// Reads the leading decimal digits of `s` into `side` and drops them from `s`. False when there
// are none or the number is outside 1..kMaxFrameSide (from_chars refuses signs and spaces).
bool take_side(std::string_view& s, int& side) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), side);
  const bool digits_only = end != s.data() && (s.front() >= '0' && s.front() <= '9');
  s.remove_prefix(std::size_t(end - s.data()));
  return ec == std::errc() && digits_only && side >= 1 && side <= kMaxFrameSide;
}

}  // namespace

core::Result<FrameSize> parse_size(std::string_view text) {
  const auto refuse = [&](const std::string& why) {
    return core::Error{"--size " + std::string(text) + ": " + why +
                       " (expected WxH, e.g. 1280x720)"};
  };
  const std::string range = " must be a whole number from 1 to " + std::to_string(kMaxFrameSide);
  FrameSize size;
  std::string_view rest = text;
  if (!take_side(rest, size.width)) return refuse("width" + range);
  if (rest.empty() || (rest.front() != 'x' && rest.front() != 'X'))
    return refuse("no 'x' after the width");
  rest.remove_prefix(1);
  if (!take_side(rest, size.height)) return refuse("height" + range);
  if (!rest.empty()) return refuse("unexpected '" + std::string(rest) + "' after the height");
  return size;
}

}  // namespace talkface::app
