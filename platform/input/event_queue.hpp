#pragma once
/// \file event_queue.hpp
/// EventQueue: a bounded FIFO of InputEvents. Storage is allocated once, at construction;
/// push and pop never allocate. When full, push drops the new event and counts it, so a
/// stalled app loses the newest keys (never blocks, never grows).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "input/input_event.hpp"

namespace talkface::platform::input {

class EventQueue {
 public:
  explicit EventQueue(std::size_t capacity = 64) : slots_(capacity == 0 ? 1 : capacity) {}

  /// Appends `e`; false (and dropped() + 1) when the queue is full.
  bool push(const InputEvent& e) {
    if (size_ == slots_.size()) {
      ++dropped_;
      return false;
    }
    slots_[(head_ + size_) % slots_.size()] = e;
    ++size_;
    return true;
  }
  /// Removes the oldest event into `*out`; false when empty.
  bool pop(InputEvent* out) {
    if (size_ == 0) return false;
    *out = slots_[head_];
    head_ = (head_ + 1) % slots_.size();
    --size_;
    return true;
  }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return slots_.size(); }
  /// Events dropped because the queue was full, since construction.
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::vector<InputEvent> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

/// Fills `e.device` from `name`, cut to fit at a UTF-8 character boundary, NUL-terminated.
inline void set_device_name(InputEvent& e, std::string_view name) {
  std::size_t n = name.size() < sizeof e.device - 1 ? name.size() : sizeof e.device - 1;
  if (n < name.size())
    while (n > 0 && (static_cast<unsigned char>(name[n]) & 0xC0) == 0x80) --n;
  std::memcpy(e.device, name.data(), n);
  e.device[n] = '\0';
}

}  // namespace talkface::platform::input
