#include "talkface/core/text/head_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace talkface::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kDegree = float(kPi / 180.0);

// Maxima at amount = 1 (the sums stay within head_pose.hpp's bounds before the clamp).
constexpr float kIdleRoll = 0.8f * kDegree;
constexpr float kIdleShift = 0.006f;  // of the face height, per axis
constexpr float kIdleScale = 0.004f;
constexpr float kSpeakingBoost = 0.5f;  // idle amplitudes while speaking: * (1 + boost)
constexpr float kBreathPx = 1.0f;
constexpr double kBreathHz = 0.25;
constexpr float kNodShift = 0.005f;  // of the face height
constexpr float kTilt = 0.6f * kDegree;
constexpr float kPhraseEndGain = 1.4f;
constexpr double kWordGestureS = 0.45, kPhraseGestureS = 0.8, kGestureGapS = 0.6;
constexpr double kRiseS = 0.3, kSettleS = 1.2;
constexpr double kNoiseHz[2] = {0.17, 0.41};
constexpr float kNoiseOctave[2] = {0.75f, 0.25f};

// A 32-bit integer hash (Chris Wellons' "lowbias32"): lattice values from seed, channel, cell.
std::uint32_t hash(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

// A value in [-1, 1] for a lattice point.
float lattice(std::uint32_t seed, std::uint32_t channel, std::int64_t cell) {
  const std::uint32_t h = hash(seed ^ hash(channel * 0x9e3779b9U ^ hash(std::uint32_t(cell))));
  return float(h) / float(0xffffffffU) * 2.0f - 1.0f;
}

double smootherstep(double x) { return x * x * x * (x * (x * 6 - 15) + 10); }

// A bump of height 1 at its middle and zero slope at both ends, 0 outside [0, 1].
double bump(double x) { return x <= 0 || x >= 1 ? 0.0 : 0.5 - 0.5 * std::cos(2 * kPi * x); }

}  // namespace

HeadMotion::HeadMotion(const HeadMotionOptions& options) : options_(options) {
  options_.amount = std::clamp(options_.amount, 0.0f, 1.0f);
  breath_phase_ = 2 * kPi * double(hash(options_.seed ^ 0xb4ea7u)) / double(0xffffffffU);
}

float HeadMotion::noise(double t, std::uint32_t channel) const {
  float v = 0;
  for (int o = 0; o < 2; ++o) {
    const double x = t * kNoiseHz[o];
    const double cell = std::floor(x);
    const std::int64_t i = static_cast<std::int64_t>(cell);
    const std::uint32_t ch = channel * 2 + std::uint32_t(o);
    const double f = smootherstep(x - cell);
    const float a = lattice(options_.seed, ch, i), b = lattice(options_.seed, ch, i + 1);
    v += kNoiseOctave[o] * float(a + (b - a) * f);
  }
  return v;
}

float HeadMotion::envelope(double t) const {
  // Rising over kRiseS from an utterance's first phoneme, settling over kSettleS after its last.
  auto bell = [t](double start, double end) {
    if (t < start) return 0.0;
    const double up = std::min(1.0, (t - start) / kRiseS);
    return std::min(up, t <= end ? 1.0 : std::max(0.0, 1.0 - (t - end) / kSettleS));
  };
  // The utterance before may still be settling when this one is made: the larger of the two,
  // so the liveliness never jumps.
  double e = bell(speech_start_, speech_end_);
  for (const auto& [s, end] : before_) e = std::max(e, bell(s, end));
  return float(smootherstep(e));
}

void HeadMotion::quiet(double now) {
  // Gestures not begun are dropped; one under way finishes.
  std::erase_if(gestures_, [now](const HeadGesture& g) { return g.time - 0.5 * g.duration > now; });
  speech_end_ = std::min(speech_end_, now);
}

void HeadMotion::speak(const Track& track, double start) {
  // A track that grew is the same utterance (same start): its gestures are made anew. Another
  // utterance: the one before keeps settling, and its gestures under way finish; those not
  // begun, and those long past, go.
  const bool grown = start == utterance_start_;
  if (!grown) {
    std::copy_backward(before_.begin(), before_.end() - 1, before_.end());
    before_[0] = {speech_start_, speech_end_};
  }
  utterance_start_ = start;
  std::erase_if(gestures_, [start, grown](const HeadGesture& g) {
    return (grown ? g.utterance == start : g.time - 0.5 * g.duration >= start) ||
           g.time < start - 10.0;
  });
  speech_start_ = 1e300;
  speech_end_ = -1e300;
  const auto& cues = track.cues();
  // Each word's longest vowel: where its stress lies.
  struct Accent {
    double time, length;
  };
  std::vector<Accent> accents;
  for (std::size_t i = 0; i < cues.size(); ++i) {
    const TrackCue& c = cues[i];
    if (!c.phoneme) continue;
    speech_start_ = std::min(speech_start_, start + c.start);
    speech_end_ = std::max(speech_end_, start + c.end);
    if (!is_vowel(*c.phoneme)) continue;
    const double len = c.end - c.start;
    // A later vowel of a word whose earlier vowel is already its accent: keep the longer.
    bool merged = false;
    for (std::size_t j = i; j-- > 0 && cues[j].word == c.word && c.word >= 0;)
      if (cues[j].phoneme && is_vowel(*cues[j].phoneme)) {
        if (len > accents.back().length) accents.back() = {start + c.start, len};
        merged = true;
        break;
      }
    if (!merged) accents.push_back({start + c.start, len});
  }
  if (accents.empty()) return;
  std::vector<double> lengths;
  for (const Accent& a : accents) lengths.push_back(a.length);
  std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2),
                   lengths.end());
  const double median = lengths[lengths.size() / 2];
  // Candidates: the stressed words, and the phrase ends (each pause between phonemes, and the
  // end of speech). Phrase ends are all kept; a word's is dropped within kGestureGapS of a
  // phrase end or of the word gesture kept before it.
  struct Candidate {
    double time, duration;
    float gain;
  };
  std::vector<Candidate> phrase, words;
  for (const Accent& acc : accents)
    if (acc.length >= median) words.push_back({acc.time + 0.5 * acc.length, kWordGestureS, 1.0f});
  for (const TrackCue& c : cues)
    if (!c.phoneme && start + c.start > speech_start_ && start + c.end < speech_end_)
      phrase.push_back({start + c.start, kPhraseGestureS, kPhraseEndGain});
  phrase.push_back({speech_end_, kPhraseGestureS, kPhraseEndGain});
  std::vector<Candidate> kept = phrase;
  double last_word = -1e300;
  for (const Candidate& w : words) {
    bool near = w.time - last_word < kGestureGapS;
    for (const Candidate& p : phrase) near = near || std::abs(w.time - p.time) < kGestureGapS;
    if (near) continue;
    kept.push_back(w);
    last_word = w.time;
  }
  std::sort(kept.begin(), kept.end(),
            [](const Candidate& x, const Candidate& y) { return x.time < y.time; });
  const float a = options_.amount, h = options_.face_height;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    // Size and kind from the seed, the utterance's start and the gesture's place: a nod two
    // times in three, else a tilt to either side.
    const std::uint32_t r = hash(options_.seed ^ hash(0x6e0d5u + std::uint32_t(i)) ^
                                 hash(static_cast<std::uint32_t>(std::llround(start * 1000.0))));
    const float size = kept[i].gain * (0.6f + 0.4f * float(r & 0xffffu) / 65535.0f);
    HeadGesture g{kept[i].time, kept[i].duration, 0, 0, start};
    if ((r >> 16) % 3 != 0)
      g.nod = a * size * kNodShift * h;
    else
      g.tilt = a * size * kTilt * ((r >> 18) & 1 ? 1.0f : -1.0f);
    gestures_.push_back(g);
  }
  // The one before's gestures still under way may peak after this one's first.
  std::sort(gestures_.begin(), gestures_.end(),
            [](const HeadGesture& x, const HeadGesture& y) { return x.time < y.time; });
}

HeadPose HeadMotion::pose(double t) const {
  HeadPose p;
  const float a = options_.amount;
  if (a <= 0) return p;  // still: exactly zero
  const float h = options_.face_height;
  const float lively = a * (1.0f + kSpeakingBoost * envelope(t));
  p.roll = lively * kIdleRoll * noise(t, 0);
  p.dx = lively * kIdleShift * h * noise(t, 1);
  p.dy = lively * kIdleShift * h * noise(t, 2);
  p.scale = lively * kIdleScale * noise(t, 3);
  // Breathing: the head rises on the in-breath (y down: negative).
  p.dy -= a * kBreathPx * float(0.5 - 0.5 * std::cos(2 * kPi * kBreathHz * t + breath_phase_));
  // Gestures near t: sorted by time, each spanning its duration around its peak.
  const double reach = kPhraseGestureS;
  auto it = std::lower_bound(gestures_.begin(), gestures_.end(), t - reach,
                             [](const HeadGesture& g, double x) { return g.time < x; });
  for (; it != gestures_.end() && it->time <= t + reach; ++it) {
    const float b = float(bump((t - it->time) / it->duration + 0.5));
    p.dy += b * it->nod;
    p.roll += b * it->tilt;
  }
  // The bounds, whatever the sum.
  const float max_roll = kHeadMaxRollDegrees * kDegree, max_shift = kHeadMaxShiftFraction * h;
  p.roll = std::clamp(p.roll, -max_roll, max_roll);
  const float shift = std::hypot(p.dx, p.dy);
  if (shift > max_shift) {
    p.dx *= max_shift / shift;
    p.dy *= max_shift / shift;
  }
  p.scale = std::clamp(p.scale, -kHeadMaxScale, kHeadMaxScale);
  return p;
}

}  // namespace talkface::core
