#include "input/gpio_button_source.hpp"

#include <gpiod.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <optional>

namespace talkface::platform::input {
namespace detail {

struct GpioState {
  GpioConfig config;
  LogFn log;
  gpiod_chip* chip = nullptr;
  gpiod_line* line = nullptr;
  ButtonDebouncer debouncer;
  std::string description;
  GpioState() = default;
  GpioState(const GpioState&) = delete;
  GpioState& operator=(const GpioState&) = delete;
  ~GpioState() {
    if (line != nullptr) gpiod_line_release(line);
    if (chip != nullptr) gpiod_chip_close(chip);
  }
};

}  // namespace detail

namespace {

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

double seconds_of(const timespec& ts) {
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double clock_seconds(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return seconds_of(ts);
}

// An edge's kernel timestamp on the app's clock. Linux >= 5.7 stamps v1 line events with
// CLOCK_MONOTONIC, older kernels with CLOCK_REALTIME; the one the stamp is near is the one.
double to_app_clock(const timespec& ts, double app_now) {
  const double stamp = seconds_of(ts);
  const double mono = clock_seconds(CLOCK_MONOTONIC);
  const double real = clock_seconds(CLOCK_REALTIME);
  const double reference = std::abs(stamp - mono) < std::abs(stamp - real) ? mono : real;
  return app_now - (reference - stamp);
}

int bias_flag(GpioBias b) {
  switch (b) {
    case GpioBias::PullUp: return GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
    case GpioBias::PullDown: return GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
    case GpioBias::Disable: return GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE;
    case GpioBias::AsIs: break;
  }
  return 0;
}

}  // namespace

bool parse_gpio_bias(const std::string& text, GpioBias* out) {
  if (text == "as-is")
    *out = GpioBias::AsIs;
  else if (text == "pull-up")
    *out = GpioBias::PullUp;
  else if (text == "pull-down")
    *out = GpioBias::PullDown;
  else if (text == "disable")
    *out = GpioBias::Disable;
  else
    return false;
  return true;
}

core::Result<std::unique_ptr<GpioButtonSource>> GpioButtonSource::open(const GpioConfig& config,
                                                                       LogFn log) {
  auto s = std::make_unique<detail::GpioState>();
  s->config = config;
  s->log = log ? std::move(log) : LogFn(log_to_stderr);
  if (config.line.empty()) return core::Error{"gpio: no line given (gpio line = OFFSET or NAME)"};
  const std::string chip_name = config.chip.empty() ? "any chip" : "'" + config.chip + "'";

  if (config.chip.empty()) {
    if (all_digits(config.line))
      return core::Error{"gpio: line offset " + config.line + " needs a chip"};
    errno = 0;
    s->line = gpiod_line_find(config.line.c_str());
    if (s->line == nullptr)
      return core::Error{
          "gpio: line '" + config.line + "' not found on any chip" +
          (errno != 0 && errno != ENOENT ? std::string(" (") + std::strerror(errno) + ")" : "")};
    s->chip = gpiod_line_get_chip(s->line);  // owned: gpiod_line_find opens it for us
  } else {
    errno = 0;
    s->chip = gpiod_chip_open_lookup(config.chip.c_str());
    if (s->chip == nullptr)
      return core::Error{"gpio: chip " + chip_name + " not found (" +
                         std::strerror(errno != 0 ? errno : ENOENT) + ")"};
    const std::string where =
        std::string(gpiod_chip_name(s->chip)) + " [" + gpiod_chip_label(s->chip) + "]";
    if (all_digits(config.line)) {
      const unsigned long offset = std::stoul(config.line);
      if (offset >= gpiod_chip_num_lines(s->chip))
        return core::Error{"gpio: line " + config.line + " out of range on " + where + " (" +
                           std::to_string(gpiod_chip_num_lines(s->chip)) + " lines)"};
      s->line = gpiod_chip_get_line(s->chip, static_cast<unsigned>(offset));
    } else {
      s->line = gpiod_chip_find_line(s->chip, config.line.c_str());
    }
    if (s->line == nullptr)
      return core::Error{"gpio: line '" + config.line + "' not found on " + where};
  }

  const std::string chip_desc =
      std::string(gpiod_chip_name(s->chip)) + " [" + gpiod_chip_label(s->chip) + "]";
  const char* line_name = gpiod_line_name(s->line);
  s->description = chip_desc + " line " + std::to_string(gpiod_line_offset(s->line)) +
                   (line_name != nullptr ? std::string(" (") + line_name + ")" : std::string()) +
                   (config.active_low ? ", active-low" : ", active-high");
  if (gpiod_line_request_both_edges_events_flags(s->line, "talkface", bias_flag(config.bias)) !=
      0) {
    const int err = errno;
    s->line = nullptr;  // not requested: nothing to release
    return core::Error{"gpio: " + s->description + ": cannot request edge events (" +
                       std::strerror(err) + ")"};
  }
  const int raw = gpiod_line_get_value(s->line);
  const bool pressed = raw >= 0 && ((raw != 0) != config.active_low);
  s->debouncer = ButtonDebouncer(config.button, pressed);
  s->log("gpio: button on " + s->description + ", debounce " +
         std::to_string(static_cast<int>(config.button.debounce * 1000 + 0.5)) +
         " ms, long press " +
         std::to_string(static_cast<int>(config.button.long_press * 1000 + 0.5)) + " ms" +
         (pressed ? " (held now: ignored until released)" : ""));
  return std::unique_ptr<GpioButtonSource>(new GpioButtonSource(std::move(s)));
}

GpioButtonSource::GpioButtonSource(std::unique_ptr<detail::GpioState> s) : s_(std::move(s)) {}
GpioButtonSource::~GpioButtonSource() = default;

int GpioButtonSource::fd() const { return gpiod_line_event_get_fd(s_->line); }

const std::string& GpioButtonSource::description() const { return s_->description; }

void GpioButtonSource::poll(double now, EventQueue& out) {
  auto push = [&](const std::optional<ButtonPress>& p) {
    if (!p) return;
    InputEvent e;
    e.kind = InputEvent::Kind::Button;
    e.press = p->press;
    e.time = p->released;
    out.push(e);
  };
  const timespec zero{0, 0};
  gpiod_line_event events[16];
  while (gpiod_line_event_wait(s_->line, &zero) == 1) {
    const int n = gpiod_line_event_read_multiple(s_->line, events, 16);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      const bool high = events[k].event_type == GPIOD_LINE_EVENT_RISING_EDGE;
      push(s_->debouncer.edge(to_app_clock(events[k].ts, now), high != s_->config.active_low));
    }
  }
  push(s_->debouncer.advance(now));
}

double GpioButtonSource::next_wakeup(double now) const {
  (void)now;
  return s_->debouncer.next_wakeup();
}

}  // namespace talkface::platform::input
