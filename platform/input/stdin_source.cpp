#include "input/stdin_source.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>

namespace talkface::platform::input {
namespace {

void push_key(Key k, double now, EventQueue& out) {
  InputEvent e;
  e.kind = InputEvent::Kind::Key;
  e.key = k;
  e.time = now;
  out.push(e);
}

}  // namespace

void Utf8KeyDecoder::feed(const char* bytes, std::size_t n, double now, EventQueue& out) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto b = static_cast<unsigned char>(bytes[i]);
    if (need_ > 0) {
      if ((b & 0xC0) == 0x80) {
        partial_ = (partial_ << 6) | (b & 0x3F);
        if (--need_ == 0) {
          // Overlong forms and surrogates are invalid UTF-8; skip them.
          if (partial_ >= 0x80 && (partial_ < 0xD800 || partial_ > 0xDFFF) &&
              partial_ <= 0x10FFFF) {
            InputEvent e;
            e.kind = InputEvent::Kind::Text;
            e.text = partial_;
            e.time = now;
            out.push(e);
          }
        }
        continue;
      }
      need_ = 0;  // a broken sequence: drop it and read this byte afresh
    }
    if (b == '\n') {
      push_key(Key::Enter, now, out);
    } else if (b == 0x08 || b == 0x7F) {
      push_key(Key::Backspace, now, out);
    } else if (b == 0x1B) {
      push_key(Key::Escape, now, out);
    } else if (b == '\t') {
      push_key(Key::Tab, now, out);
    } else if (b >= 0x20 && b < 0x80) {
      InputEvent e;
      e.kind = InputEvent::Kind::Text;
      e.text = b;
      e.time = now;
      out.push(e);
    } else if (b >= 0xC2 && b <= 0xF4) {
      need_ = b >= 0xF0 ? 3 : b >= 0xE0 ? 2 : 1;
      partial_ = b & (0x3F >> need_);
    }
    // other control bytes (\r among them) and stray continuation bytes: nothing
  }
}

void StdinSource::poll(double now, EventQueue& out) {
  if (fd_ < 0) return;
  for (int rounds = 0; rounds < 16; ++rounds) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0 || (p.revents & (POLLIN | POLLHUP | POLLERR)) == 0) return;
    char buf[256];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) return;
    if (n <= 0) {  // end of input (or a read error): stop watching
      fd_ = -1;
      return;
    }
    decoder_.feed(buf, static_cast<std::size_t>(n), now, out);
  }
}

}  // namespace talkface::platform::input
