#include "talkface/core/text/track.hpp"

#include <algorithm>
#include <array>

namespace talkface::core {

double target_fraction(Phoneme p) { return is_vowel(p) ? 0.5 : 0.4; }

namespace {
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
}  // namespace

Track::Track(const TimedUtterance& timed) : duration_(timed.duration) {
  const auto& segs = timed.segments;
  const double speech_start = segs.empty() ? duration_ : segs.front().start;
  const double speech_end = segs.empty() ? duration_ : segs.back().end;
  speech_start_ = speech_start;
  speech_end_ = speech_end;

  keys_.push_back({Viseme::CM, 0.0});
  if (speech_start > 0) cues_.push_back({0.0, speech_start, Viseme::CM, std::nullopt, -1});
  if (!segs.empty()) keys_.push_back({Viseme::CM, speech_start});
  for (const TimedSegment& s : segs) {
    const double d = s.end - s.start;
    if (s.kind == TimedSegment::Kind::Pause) {
      cues_.push_back({s.start, s.end, Viseme::CM, std::nullopt, -1});
      // Close the mouth for the pause; hold it closed when the pause is long enough to see.
      if (d > 0.25) {
        keys_.push_back({Viseme::CM, s.start + 0.3 * d});
        keys_.push_back({Viseme::CM, s.end - 0.3 * d});
      } else {
        keys_.push_back({Viseme::CM, s.start + 0.5 * d});
      }
      continue;
    }
    const Viseme v = viseme_of(s.phoneme);
    cues_.push_back({s.start, s.end, v, s.phoneme, s.word});
    keys_.push_back({v, s.start + target_fraction(s.phoneme) * d});
  }
  if (!segs.empty()) {
    // Back at rest a short while after the last phoneme, then held for the tail.
    keys_.push_back({Viseme::CM, std::min(duration_, speech_end + 0.12)});
    if (duration_ > speech_end)
      cues_.push_back({speech_end, duration_, Viseme::CM, std::nullopt, -1});
  }
  if (keys_.back().time < duration_) keys_.push_back({Viseme::CM, duration_});
  if (cues_.empty()) cues_.push_back({0.0, duration_, Viseme::CM, std::nullopt, -1});
  // Each target's dominance function, scaled by its local spacing (coarticulation.hpp).
  dominance_.reserve(keys_.size());
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const double before = i > 0 ? keys_[i].time - keys_[i - 1].time : kMaxSpacing;
    const double after = i + 1 < keys_.size() ? keys_[i + 1].time - keys_[i].time : kMaxSpacing;
    dominance_.push_back(target_dominance(keys_[i].viseme, 0.5 * (before + after)));
    reach_ = std::max(reach_, dominance_.back().reach);
  }
}

TrackSample Track::sample(double t) const {
  if (keys_.empty()) return {};
  if (t <= keys_.front().time) return {keys_.front().viseme, keys_.front().viseme, 0.f};
  if (t >= keys_.back().time) return {keys_.back().viseme, keys_.back().viseme, 0.f};
  // The last key at or before t.
  const auto it = std::upper_bound(keys_.begin(), keys_.end(), t,
                                   [](double v, const TrackKey& k) { return v < k.time; });
  const TrackKey& b = *it;
  const TrackKey& a = *(it - 1);
  const double span = b.time - a.time;
  double c = span > 0 ? (t - a.time) / span : 1.0;
  c = c * c * (3.0 - 2.0 * c);  // smoothstep: zero velocity at each target
  return {a.viseme, b.viseme, static_cast<float>(c)};
}

VisemeBlend Track::sample(double t, Coarticulation mode) const {
  VisemeBlend out;
  if (mode == Coarticulation::Off) {
    const TrackSample s = sample(t);
    out.count = 2;
    out.keys[0] = {s.a, 1.0f - s.c};
    out.keys[1] = {s.b, s.c};
    return out;
  }
  if (keys_.empty()) {
    out.count = 1;
    out.keys[0] = {Viseme::CM, 1.0f};
    return out;
  }
  // Every constructor makes one dominance function per key; a track without them has no model.
  if (dominance_.size() != keys_.size()) return sample(t, Coarticulation::Off);
  t = std::clamp(t, keys_.front().time, keys_.back().time);
  // The dominance of every viseme among the targets within the horizon, equal visemes summed
  // (the track repeats CM through long pauses): at most one entry per class, no allocation.
  std::array<float, kVisemeCount> dom{};
  const auto first = std::lower_bound(keys_.begin(), keys_.end(), t - reach_,
                                      [](const TrackKey& k, double v) { return k.time < v; });
  // The utterance's envelope: over the lead-in and the tail every target but rest fades in and
  // out (smoothstep) while rest gains kRestHold, so the blend starts and ends at rest exactly
  // and the face leaves and rejoins the idle face without a jump.
  double envelope = 1;
  if (t < speech_start_ && speech_start_ > 0) envelope = smoothstep(t / speech_start_);
  if (t > speech_end_ && duration_ > speech_end_)
    envelope = std::min(envelope, smoothstep((duration_ - t) / (duration_ - speech_end_)));
  for (auto it = first; it != keys_.end() && it->time <= t + reach_; ++it) {
    const TargetDominance& d = dominance_[std::size_t(it - keys_.begin())];
    const double e = it->viseme == Viseme::CM ? 1.0 : envelope;
    dom[std::size_t(it->viseme)] += float(e * dominance(d, t - it->time));
  }
  dom[std::size_t(Viseme::CM)] += float((1 - envelope) * kRestHold);
  // The 5 largest, by insertion (26 classes, most of them 0).
  constexpr int kKept = kMaxVisemeBlend + 1;
  std::array<VisemeWeight, kKept> top{};
  int n = 0;
  for (int v = 0; v < kVisemeCount; ++v) {
    const float d = dom[std::size_t(v)];
    if (d <= 0) continue;
    int i = n < kKept ? n++ : kKept;
    if (i == kKept) {
      if (d <= top[kKept - 1].weight) continue;
      i = kKept - 1;
    }
    while (i > 0 && top[i - 1].weight < d) {
      top[i] = top[i - 1];
      --i;
    }
    top[i] = {Viseme(v), d};
  }
  if (n == 0) {  // far from every target (cannot happen on a built track: t is clamped)
    out.count = 1;
    out.keys[0] = {keys_.front().viseme, 1.0f};
    return out;
  }
  // Keep 4 and renormalise. The fifth's dominance is taken off the four, so that a key enters
  // and leaves the four at weight 0 and the weights stay continuous in t.
  const float fifth = n > kMaxVisemeBlend ? top[kMaxVisemeBlend].weight : 0.0f;
  float sum = 0;
  out.count = std::uint8_t(std::min(n, kMaxVisemeBlend));
  for (int i = 0; i < out.count; ++i) {
    out.keys[i] = {top[i].viseme, top[i].weight - fifth};
    sum += out.keys[i].weight;
  }
  if (sum <= 0) {  // four equal to the fifth: keep the four as they are
    sum = 0;
    for (int i = 0; i < out.count; ++i) sum += (out.keys[i].weight = top[i].weight);
  }
  for (int i = 0; i < out.count; ++i) out.keys[i].weight /= sum;
  return out;
}

}  // namespace talkface::core
