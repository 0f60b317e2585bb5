#include "talkface/core/text/track.hpp"

#include <algorithm>

namespace talkface::core {

double target_fraction(Phoneme p) { return is_vowel(p) ? 0.5 : 0.4; }

Track::Track(const TimedUtterance& timed) : duration_(timed.duration) {
  const auto& segs = timed.segments;
  const double speech_start = segs.empty() ? duration_ : segs.front().start;
  const double speech_end = segs.empty() ? duration_ : segs.back().end;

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

}  // namespace talkface::core
