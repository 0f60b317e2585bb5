#include "input/input_hub.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "input/stdin_source.hpp"

namespace talkface::platform::input {

void log_to_stderr(const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }

struct InputHub::State {
  LogFn log;
  EventQueue queue;
  std::vector<std::unique_ptr<InputSource>> sources;
  bool drop_said = false;
  State(LogFn l, std::size_t capacity) : log(std::move(l)), queue(capacity) {}
};

core::Result<InputHub> InputHub::create(const InputConfig& config, LogFn log) {
  if (!log) log = log_to_stderr;
  auto s = std::make_unique<State>(log, config.queue_capacity);
  if (config.hid) {
    // A layout XKB cannot compile is the integrator's mistake: stop. hidapi failing to start
    // is the machine's: go on without keyboards.
    auto layout = KeyboardLayout::create(config.hid_config.layout);
    if (!layout) return layout.error();
    auto hid = HidKeyboardSource::create(config.hid_config, std::move(layout).value(), log);
    if (!hid) {
      log(hid.error().message + "; running without keyboards");
    } else {
      s->sources.push_back(std::move(hid).value());
    }
  }
  if (config.gpio) {
    auto button = GpioButtonSource::open(config.gpio_config, log);
    if (!button) {
      log(button.error().message + "; running without the button");
    } else {
      s->sources.push_back(std::move(button).value());
    }
  }
  if (config.stdin_lines) s->sources.push_back(std::make_unique<StdinSource>(0));
  return InputHub(std::move(s));
}

InputHub::InputHub(std::unique_ptr<State> s) : s_(std::move(s)) {}
InputHub::InputHub(InputHub&&) noexcept = default;
InputHub& InputHub::operator=(InputHub&&) noexcept = default;
InputHub::~InputHub() = default;

void InputHub::add_source(std::unique_ptr<InputSource> source) {
  s_->sources.push_back(std::move(source));
}

std::size_t InputHub::poll(double now, InputEvent* out, std::size_t max) {
  for (auto& src : s_->sources) src->poll(now, s_->queue);
  if (s_->queue.dropped() > 0 && !s_->drop_said) {
    s_->drop_said = true;
    s_->log("input: event queue full (" + std::to_string(s_->queue.capacity()) +
            " events); newer events are dropped and counted");
  }
  std::size_t n = 0;
  while (n < max && s_->queue.pop(&out[n])) ++n;
  // Sources are polled one after another; put their events back in time order. Insertion
  // sort: a batch is short and mostly sorted, and this allocates nothing.
  for (std::size_t i = 1; i < n; ++i) {
    const InputEvent e = out[i];
    std::size_t j = i;
    for (; j > 0 && out[j - 1].time > e.time; --j) out[j] = out[j - 1];
    out[j] = e;
  }
  return n;
}

std::size_t InputHub::fds(int* out, std::size_t max) const {
  std::size_t n = 0;
  for (const auto& src : s_->sources) {
    const int fd = src->fd();
    if (fd >= 0 && n < max) out[n++] = fd;
  }
  return n;
}

double InputHub::next_wakeup(double now) const {
  double t = std::numeric_limits<double>::infinity();
  if (s_->queue.size() > 0) return now;
  for (const auto& src : s_->sources) t = std::min(t, src->next_wakeup(now));
  return t;
}

int InputHub::timeout_ms(double now) const {
  const double t = next_wakeup(now);
  if (std::isinf(t)) return -1;
  if (t <= now) return 0;
  const double ms = std::ceil((t - now) * 1000);
  return ms > 1e9 ? 1000000000 : static_cast<int>(ms);
}

std::uint64_t InputHub::dropped() const { return s_->queue.dropped(); }
std::size_t InputHub::source_count() const { return s_->sources.size(); }

}  // namespace talkface::platform::input
