#pragma once
/// \file stdin_source.hpp
/// StdinSource: lines of text from a file descriptor (standard input by default) as typed
/// keys: each UTF-8 character a Kind::Text event, a newline Kind::Key Enter, so that
/// `echo hello | talkface run` and a terminal behave like a keyboard. Backspace (0x08, 0x7f)
/// and Escape (0x1b) map to their keys; other control bytes and invalid UTF-8 are skipped.
///
/// The fd is never switched to non-blocking mode (that would change the terminal for every
/// process sharing it): poll() reads only after poll(2) says there is data. At end of input
/// the source stops reading and fd() becomes -1.

#include <cstdint>
#include <string>

#include "input/input_source.hpp"

namespace talkface::platform::input {

/// Pure: UTF-8 bytes to events, keeping an incomplete character for the next chunk.
class Utf8KeyDecoder {
 public:
  /// Decodes `n` bytes, pushing events stamped `now` into `out`.
  void feed(const char* bytes, std::size_t n, double now, EventQueue& out);

 private:
  char32_t partial_ = 0;
  int need_ = 0;  // continuation bytes still expected
};

class StdinSource final : public InputSource {
 public:
  explicit StdinSource(int fd = 0) : fd_(fd) {}
  void poll(double now, EventQueue& out) override;
  int fd() const override { return fd_; }

 private:
  int fd_;
  Utf8KeyDecoder decoder_;
};

}  // namespace talkface::platform::input
