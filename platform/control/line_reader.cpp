/// \file line_reader.cpp
#include "control/line_reader.hpp"

namespace talkface::platform::control {

void LineReader::feed(std::string_view bytes, const LineFn& on_line,
                      const OverlongFn& on_overlong) {
  while (!bytes.empty()) {
    const std::size_t nl = bytes.find('\n');
    const std::string_view piece = bytes.substr(0, nl);
    if (skipping_) {
      if (nl == std::string_view::npos) return;  // still inside the over-long line
      skipping_ = false;
    } else if (partial_.size() + piece.size() > max_line_) {
      // Said at once, not at the newline: a client that never sends one still hears why.
      partial_.clear();
      skipping_ = nl == std::string_view::npos;
      on_overlong();
    } else if (nl == std::string_view::npos) {
      partial_.append(piece);
      return;
    } else {
      std::string_view line = piece;
      if (!partial_.empty()) {
        partial_.append(piece);
        line = partial_;
      }
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (!line.empty()) on_line(line);
      partial_.clear();
    }
    if (nl == std::string_view::npos) return;
    bytes.remove_prefix(nl + 1);
  }
}

}  // namespace talkface::platform::control
