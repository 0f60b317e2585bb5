#pragma once
/// \file line_reader.hpp
/// LineReader: splits a byte stream into lines for the control protocol (one JSON object a
/// line). Pure: bytes in, whole lines and over-long notices out; no I/O.

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace talkface::platform::control {

class LineReader {
 public:
  /// `max_line`: the longest line taken, in bytes, without its newline.
  explicit LineReader(std::size_t max_line) : max_line_(max_line) {}

  /// Called once per complete line (without "\n" or a trailing "\r"; empty lines are skipped).
  /// The view is valid during the call only.
  using LineFn = std::function<void(std::string_view line)>;
  /// Called once per over-long line, as soon as it passes the limit; the rest of that line, up
  /// to and including its newline, is then skipped.
  using OverlongFn = std::function<void()>;

  /// Feeds `bytes` (any split: a line may arrive over many calls).
  void feed(std::string_view bytes, const LineFn& on_line, const OverlongFn& on_overlong);

  /// Bytes of an unfinished line held (at most max_line).
  std::size_t pending() const { return partial_.size(); }
  std::size_t max_line() const { return max_line_; }

 private:
  std::size_t max_line_;
  std::string partial_;
  bool skipping_ = false;  // inside the rest of an over-long line
};

}  // namespace talkface::platform::control
