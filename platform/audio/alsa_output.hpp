#pragma once
/// \file alsa_output.hpp
/// AlsaOutput: the voice out through ALSA, straight to the card (kiosks run no sound server),
/// written from a thread of its own so that the frame loop never waits for the device; and
/// the sound's clock read from it (sound_clock.hpp). libasound is hidden in alsa_output.cpp.
///
/// Utterances are played one after another, each begun with begin(id) and fed in pieces with
/// append(id, ...) as the synthesiser makes them, closed with end(id). Between utterances the
/// device is stopped (snd_pcm_drop once the last frame is heard): nothing is written, the
/// thread sleeps on a condition variable.
///
/// Devices come and go: no card at start, a card that goes away mid-speech (a USB speaker
/// pulled) or one that comes back are each said once through the log, and the output goes on
/// silent, reopening the device with a back-off (0.25 s doubling to 4 s) until it opens again.
/// The utterance that was playing when the card went is dropped (heard() says nullopt, so the
/// caller's frame clock takes over); the next one plays on the card again.
///
/// Threading: every public member may be called from any thread; none blocks on the device.
/// heard() takes one short mutex and does no system call: it is the per-frame call.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "talkface/core/result.hpp"

namespace talkface::platform::audio {

struct AlsaOptions {
  std::string device = "default";  ///< an ALSA PCM name: default, plughw:CARD=Device, file:...
  int rate = 16000;                ///< the rate opened before the first utterance says its own
  /// Output latency bound: the buffer is chosen at most this long (periods of a quarter of it).
  double max_latency_s = 0.060;
  /// One line per event worth a log ("audio: ..."); called on the output's thread.
  std::function<void(const std::string&)> log;
};

/// What the output counted, for the run summary.
struct AlsaCounts {
  std::uint64_t underruns = 0;  ///< xruns recovered by snd_pcm_recover while speaking
  std::uint64_t losses = 0;     ///< times the device went away (or never opened) while needed
  std::uint64_t opens = 0;      ///< successful opens (the first and every return)
  std::uint64_t frames = 0;     ///< frames written in all
};

class AlsaOutput {
 public:
  /// Opens `options.device` once now, so that the caller learns at once whether it can (the
  /// figures chosen are logged), then starts the thread, which keeps retrying a device that
  /// would not open. The error, if any, names the device and ALSA's reason; the output is
  /// returned either way.
  static std::unique_ptr<AlsaOutput> start(AlsaOptions options,
                                           std::optional<core::Error>* open_error = nullptr);
  ~AlsaOutput();
  AlsaOutput(const AlsaOutput&) = delete;
  AlsaOutput& operator=(const AlsaOutput&) = delete;

  /// Starts utterance `id` (ids increase); it plays once those before it are heard. Called
  /// before its samples are made, so that its clock holds at 0 until they sound.
  void begin(std::uint64_t id);
  /// Appends samples (mono, `rate` Hz) to utterance `id`; copied. Ignored for an utterance
  /// that is not the last begun.
  void append(std::uint64_t id, std::span<const std::int16_t> samples, int rate);
  /// No more samples for `id`: once they are heard the device stops.
  void end(std::uint64_t id);
  /// Barge-in: what is still to be heard fades to silence within kFadeSeconds (rewinding the
  /// device's buffer where the plugin allows), and the utterances begun up to id `through` are
  /// dropped; later ones (begun after the stop) play.
  void fade_out(std::uint64_t through = UINT64_MAX);

  /// Seconds of utterance `id` heard at `when_ns` (CLOCK_MONOTONIC; the predicted flip of the
  /// frame being made): 0 while it waits for its turn or its first samples. nullopt when its
  /// sound is not played (no device, the device went away, dropped): use the frame clock.
  std::optional<double> heard(std::uint64_t id, std::int64_t when_ns) const;
  /// Whether utterance `id` has been heard to its last sample (or will never sound).
  bool finished(std::uint64_t id) const;
  /// Whether a device is open now.
  bool has_device() const;

  AlsaCounts counts() const;
  const std::string& device() const;

  struct Impl;

 private:
  explicit AlsaOutput(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace talkface::platform::audio
