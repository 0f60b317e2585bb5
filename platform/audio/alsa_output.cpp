/// \file alsa_output.cpp
/// AlsaOutput's thread: opens the PCM (retrying with a back-off), writes each utterance a
/// period at a time with blocking snd_pcm_writei (the thread sleeps in the kernel while the
/// card plays), reads snd_pcm_delay after every write for the sound's clock, and stops the
/// device between utterances.

#include "audio/alsa_output.hpp"

#include <alsa/asoundlib.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "audio/fade.hpp"
#include "audio/sound_clock.hpp"
#include "display/frame_timing.hpp"

namespace talkface::platform::audio {
namespace {

using namespace std::chrono_literals;

constexpr auto kRetryFirst = 250ms;
constexpr auto kRetryMost = 4000ms;

// alsa-lib prints its own errors on stderr (a missing card is several lines), and the output
// retries a missing device every few seconds: the output says what went wrong itself, once.
void quiet_alsa_errors(const char*, int, const char*, int, const char*, ...) {}

struct Utterance {
  std::uint64_t id = 0;
  std::vector<std::int16_t> samples;
  int rate = 0;
  bool complete = false;
};

// The last utterance done, for heard() after its end.
struct Done {
  std::uint64_t id = 0;
  bool sounded = false;
  double seconds = 0;
};

}  // namespace

struct AlsaOutput::Impl {
  AlsaOptions opt;

  mutable std::mutex m;
  std::condition_variable cv;
  // Under m: what the callers hand in and what heard() reads.
  std::deque<Utterance> queue;  // front: playing, or next to play
  bool quit = false, fade = false;
  std::uint64_t fade_through = 0;  // fade: the last id it drops
  bool open = false;               // a device is open (pcm is the thread's own)
  std::uint64_t playing = 0;       // the id whose samples the device is playing, 0: none
  int playing_rate = 0;
  DeviceReading reading;
  Done done;
  AlsaCounts counts;

  // The thread's own (and start()'s, before the thread runs).
  snd_pcm_t* pcm = nullptr;
  int pcm_rate = 0;
  snd_pcm_uframes_t period = 0, buffer = 0;
  std::vector<std::int16_t> block;  // one period, reused
  bool lost = false;                // said "went away" / "cannot open": say "is back" next
  std::thread thread;

  void log(const std::string& line) const {
    if (opt.log) opt.log(line);
  }
  std::optional<core::Error> open_device(int rate);
  void close_device();
  void run();
  void play_front(std::unique_lock<std::mutex>& lk);
  void play_out(std::unique_lock<std::mutex>& lk, std::int64_t written);
  void finish_front(std::int64_t written, bool sounded);  // m held
  void lose(std::unique_lock<std::mutex>& lk, int err);
  void take_reading(std::unique_lock<std::mutex>& lk, std::int64_t written);
  bool fade_front(std::unique_lock<std::mutex>& lk, std::int64_t& written);
};

std::optional<core::Error> AlsaOutput::Impl::open_device(int rate) {
  const auto fail = [&](const char* what, int err) {
    if (pcm) snd_pcm_close(pcm);
    pcm = nullptr;
    return core::Error{"audio device '" + opt.device + "': " + what + ": " + snd_strerror(err)};
  };
  // Opened non-blocking, since a blocking open of a busy card waits for it to be free; then
  // blocking, so that writes sleep in the kernel while the card plays.
  int err = snd_pcm_open(&pcm, opt.device.c_str(), SND_PCM_STREAM_PLAYBACK, SND_PCM_NONBLOCK);
  if (err < 0) return fail("cannot open", err);
  if ((err = snd_pcm_nonblock(pcm, 0)) < 0) return fail("cannot block", err);
  snd_pcm_hw_params_t* hw = nullptr;
  snd_pcm_hw_params_alloca(&hw);
  snd_pcm_hw_params_any(pcm, hw);
  if ((err = snd_pcm_hw_params_set_access(pcm, hw, SND_PCM_ACCESS_RW_INTERLEAVED)) < 0 ||
      (err = snd_pcm_hw_params_set_format(pcm, hw, SND_PCM_FORMAT_S16)) < 0 ||
      (err = snd_pcm_hw_params_set_channels(pcm, hw, 1)) < 0)
    return fail("refuses 16-bit mono (a plughw: name converts)", err);
  unsigned actual = unsigned(rate);
  if ((err = snd_pcm_hw_params_set_rate_near(pcm, hw, &actual, nullptr)) < 0)
    return fail("refuses the rate", err);
  if (actual != unsigned(rate))
    return fail(("plays " + std::to_string(actual) + " Hz, not " + std::to_string(rate) +
                 " (a plughw: name resamples)")
                    .c_str(),
                -EINVAL);
  // The buffer bounds the output latency; four periods of it let the thread sleep a period
  // at a time while three stay queued.
  unsigned buffer_us = unsigned(opt.max_latency_s * 1e6 * 5 / 6);  // room for the device's own
  unsigned period_us = buffer_us / 4;
  if ((err = snd_pcm_hw_params_set_buffer_time_near(pcm, hw, &buffer_us, nullptr)) < 0 ||
      (err = snd_pcm_hw_params_set_period_time_near(pcm, hw, &period_us, nullptr)) < 0)
    return fail("refuses a buffer for the latency bound", err);
  if ((err = snd_pcm_hw_params(pcm, hw)) < 0) return fail("refuses the settings", err);
  snd_pcm_hw_params_get_period_size(hw, &period, nullptr);
  snd_pcm_hw_params_get_buffer_size(hw, &buffer);

  snd_pcm_sw_params_t* sw = nullptr;
  snd_pcm_sw_params_alloca(&sw);
  snd_pcm_sw_params_current(pcm, sw);
  // Start once a period is queued, not when the buffer is full: the first sound comes sooner.
  snd_pcm_sw_params_set_start_threshold(pcm, sw, period);
  snd_pcm_sw_params_set_avail_min(pcm, sw, period);
  if ((err = snd_pcm_sw_params(pcm, sw)) < 0) return fail("refuses the start threshold", err);

  pcm_rate = rate;
  block.assign(period, 0);
  const double ms = 1000.0 / rate, period_ms = double(period) * ms, buffer_ms = double(buffer) * ms;
  char line[256];
  std::snprintf(line, sizeof line,
                "audio: %s at %d Hz mono, period %lu frames (%.1f ms), buffer %lu frames "
                "(%.1f ms): output latency at most %.1f ms%s",
                opt.device.c_str(), rate, static_cast<unsigned long>(period), period_ms,
                static_cast<unsigned long>(buffer), buffer_ms, buffer_ms,
                buffer_ms > opt.max_latency_s * 1000 + 0.5 ? " (over the bound: the device's "
                                                             "smallest)"
                                                           : "");
  log(line);
  return std::nullopt;
}

void AlsaOutput::Impl::close_device() {
  if (pcm) snd_pcm_close(pcm);
  pcm = nullptr;
  pcm_rate = 0;
}

void AlsaOutput::Impl::take_reading(std::unique_lock<std::mutex>& lk, std::int64_t written) {
  snd_pcm_sframes_t delay = 0;
  if (snd_pcm_delay(pcm, &delay) < 0) delay = 0;  // an xrun: all written was heard
  const bool running = snd_pcm_state(pcm) == SND_PCM_STATE_RUNNING;
  const std::int64_t now = display::monotonic_ns();
  lk.lock();
  reading = DeviceReading{written, std::int64_t(delay), now, running};
}

// The device went away (or would not take the rate): the utterance is dropped, the thread
// goes back to opening the device with a back-off.
void AlsaOutput::Impl::lose(std::unique_lock<std::mutex>& lk, int err) {
  close_device();
  lost = true;
  log("audio: " + opt.device + " went away (" + snd_strerror(err) +
      "): going on silent until it comes back");
  lk.lock();
  ++counts.losses;
  open = false;
  if (!queue.empty()) {
    done = Done{queue.front().id, false, 0};
    queue.pop_front();
  }
  playing = 0;
}

void AlsaOutput::Impl::finish_front(std::int64_t written, bool sounded) {
  done = Done{queue.front().id, sounded, playing_rate > 0 ? double(written) / playing_rate : 0};
  queue.pop_front();
  playing = 0;
}

// After the last frame is written: the device plays out what it holds (readings go on, so the
// clock runs to the end), then stops, idle until the next utterance.
void AlsaOutput::Impl::play_out(std::unique_lock<std::mutex>& lk, std::int64_t written) {
  // lk not held
  if (snd_pcm_state(pcm) == SND_PCM_STATE_PREPARED && written > 0) snd_pcm_start(pcm);
  for (;;) {
    snd_pcm_sframes_t delay = 0;
    if (snd_pcm_delay(pcm, &delay) < 0 || delay <= 0 || snd_pcm_state(pcm) != SND_PCM_STATE_RUNNING)
      break;
    take_reading(lk, written);
    // A fade asked for now waits: this is the utterance's tail, and dropping it would click.
    const bool stop = quit;
    lk.unlock();
    if (stop) break;
    const auto left = std::chrono::microseconds(delay * 1000000LL / pcm_rate);
    std::this_thread::sleep_for(
        std::min(left, std::chrono::microseconds(period * 1000000LL / pcm_rate)));
  }
  snd_pcm_drop(pcm);
  snd_pcm_prepare(pcm);
}

// Barge-in: takes back what the device holds unheard (where the plugin can rewind), writes
// the next kFadeSeconds of the utterance ramped to silence, and lets that play out. Returns
// false when the device went away on the way.
bool AlsaOutput::Impl::fade_front(std::unique_lock<std::mutex>& lk, std::int64_t& written) {
  // lk held
  Utterance& u = queue.front();
  const snd_pcm_sframes_t back = snd_pcm_rewindable(pcm);
  if (back > 0) {
    const snd_pcm_sframes_t r = snd_pcm_rewind(pcm, snd_pcm_uframes_t(back));
    if (r > 0) written -= r;
  }
  const auto fade_frames = std::int64_t(kFadeSeconds * pcm_rate);
  const auto n = std::size_t(std::clamp<std::int64_t>(std::int64_t(u.samples.size()) - written, 0,
                                                      std::min<std::int64_t>(fade_frames, period)));
  std::copy_n(u.samples.begin() + written, n, block.begin());
  lk.unlock();
  fade_to_silence(std::span<std::int16_t>(block.data(), n));
  if (n > 0) {
    const snd_pcm_sframes_t w = snd_pcm_writei(pcm, block.data(), n);
    if (w < 0 && snd_pcm_recover(pcm, int(w), 1) < 0) {
      lose(lk, int(w));
      return false;
    }
    if (w > 0) written += w;
  }
  play_out(lk, written);
  return true;
}

void AlsaOutput::Impl::play_front(std::unique_lock<std::mutex>& lk) {
  // lk held; queue not empty; a device open.
  const std::uint64_t id = queue.front().id;
  if (queue.front().rate > 0 && queue.front().rate != pcm_rate) {
    const int rate = queue.front().rate;
    lk.unlock();
    close_device();
    auto err = open_device(rate);
    lk.lock();
    if (err) {
      lk.unlock();
      lost = true;
      log("audio: " + err->message + ": going on silent");
      lk.lock();
      open = false;
      ++counts.losses;
      finish_front(0, false);
      return;
    }
  }
  playing = id;
  playing_rate = pcm_rate;
  reading = DeviceReading{0, 0, display::monotonic_ns(), false};
  std::int64_t written = 0;
  for (;;) {
    Utterance& u = queue.front();                 // deque references survive the callers' push_back
    if (fade && id > fade_through) fade = false;  // a stop from before this utterance began
    if (fade) {
      fade = false;
      if (!fade_front(lk, written)) return;
      lk.lock();
      finish_front(written, true);
      // Barge-in drops what was begun with it too; what was begun after the stop plays.
      while (!queue.empty() && queue.front().id <= fade_through) queue.pop_front();
      return;
    }
    if (quit) return;
    const std::int64_t avail = std::int64_t(u.samples.size()) - written;
    if (avail == 0) {
      if (u.complete) break;
      // The synthesiser has not caught up: wait for its next piece (if the device runs dry
      // meanwhile, the next write recovers and counts the underrun).
      cv.wait_for(lk, std::chrono::microseconds(period * 1000000LL / pcm_rate), [&] {
        return quit || fade || u.complete || std::int64_t(u.samples.size()) > written;
      });
      continue;
    }
    const auto n = std::size_t(std::min<std::int64_t>(avail, std::int64_t(period)));
    std::copy_n(u.samples.begin() + written, n, block.begin());
    lk.unlock();
    snd_pcm_sframes_t w = snd_pcm_writei(pcm, block.data(), n);
    if (w == -EPIPE || w == -ESTRPIPE || w == -EINTR) {
      const int r = snd_pcm_recover(pcm, int(w), 1);
      if (r < 0) {
        lose(lk, int(w));
        return;
      }
      lk.lock();
      if (w == -EPIPE) ++counts.underruns;
      continue;  // the same block again
    }
    if (w < 0) {
      lose(lk, int(w));
      return;
    }
    written += w;
    take_reading(lk, written);
    counts.frames += std::uint64_t(w);
  }
  lk.unlock();
  play_out(lk, written);
  take_reading(lk, written);
  reading.running = false;
  finish_front(written, true);
}

void AlsaOutput::Impl::run() {
  std::unique_lock lk(m);
  auto retry = std::chrono::milliseconds(kRetryFirst);
  while (!quit) {
    if (!pcm) {
      // Nothing to play on: what waits is dropped (its lips go on the frame clock).
      while (!queue.empty()) finish_front(0, false);
      fade = false;
      const int rate = pcm_rate > 0 ? pcm_rate : opt.rate;
      lk.unlock();
      const auto err = open_device(rate);
      lk.lock();
      if (err) {
        cv.wait_for(lk, retry, [&] { return quit; });
        retry = std::min(retry * 2, std::chrono::milliseconds(kRetryMost));
        continue;
      }
      retry = kRetryFirst;
      open = true;
      ++counts.opens;
      if (lost) {
        lk.unlock();
        log("audio: " + opt.device + " is back");
        lk.lock();
        lost = false;
      }
    }
    if (queue.empty()) {
      fade = false;  // nothing playing: nothing to fade
      cv.wait(lk, [&] { return quit || !queue.empty(); });
      continue;
    }
    if (fade) {  // a stop between utterances: what it covers is dropped unplayed
      while (!queue.empty() && queue.front().id <= fade_through) finish_front(0, false);
      fade = false;
      continue;
    }
    play_front(lk);
    if (!lk.owns_lock()) lk.lock();
  }
}

AlsaOutput::AlsaOutput(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::unique_ptr<AlsaOutput> AlsaOutput::start(AlsaOptions options,
                                              std::optional<core::Error>* open_error) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { snd_lib_error_set_handler(quiet_alsa_errors); });
  auto impl = std::make_unique<Impl>();
  impl->opt = std::move(options);
  auto err = impl->open_device(impl->opt.rate);
  if (err) {
    impl->lost = true;  // the caller warns once; the thread says when it opens
    impl->counts.losses = 1;
  } else {
    impl->open = true;
    impl->counts.opens = 1;
  }
  if (open_error) *open_error = err;
  Impl* p = impl.get();
  impl->thread = std::thread([p] { p->run(); });
  return std::unique_ptr<AlsaOutput>(new AlsaOutput(std::move(impl)));
}

AlsaOutput::~AlsaOutput() {
  {
    std::lock_guard lk(impl_->m);
    impl_->quit = true;
  }
  impl_->cv.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->close_device();
}

void AlsaOutput::begin(std::uint64_t id) {
  {
    std::lock_guard lk(impl_->m);
    impl_->queue.push_back(Utterance{id, {}, 0, false});
  }
  impl_->cv.notify_all();
}

void AlsaOutput::append(std::uint64_t id, std::span<const std::int16_t> samples, int rate) {
  {
    std::lock_guard lk(impl_->m);
    if (impl_->queue.empty() || impl_->queue.back().id != id) return;
    Utterance& u = impl_->queue.back();
    if (u.rate == 0) u.rate = rate;
    u.samples.insert(u.samples.end(), samples.begin(), samples.end());
  }
  impl_->cv.notify_all();
}

void AlsaOutput::end(std::uint64_t id) {
  {
    std::lock_guard lk(impl_->m);
    if (impl_->queue.empty() || impl_->queue.back().id != id) return;
    impl_->queue.back().complete = true;
  }
  impl_->cv.notify_all();
}

void AlsaOutput::fade_out(std::uint64_t through) {
  {
    std::lock_guard lk(impl_->m);
    impl_->fade = true;
    impl_->fade_through = through;
  }
  impl_->cv.notify_all();
}

std::optional<double> AlsaOutput::heard(std::uint64_t id, std::int64_t when_ns) const {
  std::lock_guard lk(impl_->m);
  if (impl_->done.id == id) {
    if (!impl_->done.sounded) return std::nullopt;
    return impl_->done.seconds;
  }
  if (!impl_->open) return std::nullopt;
  if (impl_->playing == id) return heard_seconds(impl_->reading, impl_->playing_rate, when_ns);
  for (const Utterance& u : impl_->queue)
    if (u.id == id) return 0.0;  // waits its turn
  return std::nullopt;
}

bool AlsaOutput::finished(std::uint64_t id) const {
  std::lock_guard lk(impl_->m);
  for (const Utterance& u : impl_->queue)
    if (u.id == id) return false;
  return true;
}

bool AlsaOutput::has_device() const {
  std::lock_guard lk(impl_->m);
  return impl_->open;
}

AlsaCounts AlsaOutput::counts() const {
  std::lock_guard lk(impl_->m);
  return impl_->counts;
}

const std::string& AlsaOutput::device() const { return impl_->opt.device; }

}  // namespace talkface::platform::audio
