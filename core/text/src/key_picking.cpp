#include "talkface/core/text/key_picking.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "talkface/core/text/track.hpp"

namespace talkface::core {
namespace {

// A word to say each class in, for the error that names a class the script lacks.
constexpr std::array<std::string_view, kVisemeCount> kExampleWord{
    "she",  "key", "tea", "bee", "fee",  "think",  "we",  "he",     "yes",
    "sing", "bed", "say", "her", "book", "father", "law", "cow",    "my",
    "too",  "go",  "boy", "see", "sit",  "cat",    "cup", "a pause"};

// Each word's primary-stressed vowel (has[w]: whether the word has one).
std::vector<Phoneme> stressed_vowels(const Utterance& u, std::vector<bool>& has) {
  std::vector<Phoneme> vowel(u.words.size(), Phoneme::AA);
  has.assign(u.words.size(), false);
  for (const UtteranceItem& item : u.items) {
    if (item.kind != UtteranceItem::Kind::Phoneme || !item.phoneme.stressed) continue;
    const std::size_t w = item.phoneme.word;
    if (w < vowel.size() && !has[w]) {
      vowel[w] = item.phoneme.phoneme;
      has[w] = true;
    }
  }
  return vowel;
}

}  // namespace

std::vector<VisemeInstance> viseme_instances(const TimedUtterance& timed,
                                             const Utterance& utterance,
                                             const std::function<double(double)>& to_recording) {
  std::vector<bool> has_stress;
  const std::vector<Phoneme> stressed = stressed_vowels(utterance, has_stress);
  std::vector<bool> stress_taken(stressed.size(), false);
  std::vector<VisemeInstance> out;
  out.reserve(timed.segments.size());
  for (const TimedSegment& s : timed.segments) {
    VisemeInstance v;
    v.start = to_recording(s.start);
    v.end = std::max(v.start, to_recording(s.end));
    if (s.kind == TimedSegment::Kind::Pause) {
      v.viseme = Viseme::CM;
      v.target = 0.5 * (v.start + v.end);
    } else {
      v.viseme = viseme_of(s.phoneme);
      v.word = s.word;
      v.target = v.start + target_fraction(s.phoneme) * (v.end - v.start);
      // The first segment of the word that is its stressed vowel (Flite says the phonemes it
      // was given, so the word's stressed vowel is among them).
      const std::size_t w = std::size_t(s.word);
      if (s.word >= 0 && w < stressed.size() && has_stress[w] && !stress_taken[w] &&
          s.phoneme == stressed[w]) {
        v.stressed = true;
        stress_taken[w] = true;
      }
    }
    out.push_back(v);
  }
  return out;
}

Result<std::vector<PickedKey>> pick_keys(std::span<const VisemeInstance> instances,
                                         std::span<const double> frame_times,
                                         std::span<const double> lip_speed,
                                         const KeyPickOptions& options) {
  if (frame_times.empty()) return Error{"no frames to pick keys from"};
  for (std::size_t i = 1; i < frame_times.size(); ++i)
    if (!(frame_times[i] > frame_times[i - 1]))
      return Error{"frame times do not increase at frame " + std::to_string(i)};
  if (!lip_speed.empty() && lip_speed.size() != frame_times.size())
    return Error{"lip speeds for " + std::to_string(lip_speed.size()) + " frames, not " +
                 std::to_string(frame_times.size())};
  const double first = frame_times.front(), last = frame_times.back();

  // The clearest candidate of each class: stressed before unstressed, then the longest.
  std::array<const VisemeInstance*, kVisemeCount> best{};
  std::array<int, kVisemeCount> count{};
  std::array<int, kVisemeCount> late{};
  for (const VisemeInstance& v : instances) {
    const std::size_t k = std::size_t(v.viseme);
    ++count[k];
    if (v.target < first || v.target > last) {
      ++late[k];
      continue;
    }
    const VisemeInstance* b = best[k];
    const auto better = [&] {
      if (v.stressed != b->stressed) return v.stressed;
      return v.end - v.start > b->end - b->start;
    };
    if (b == nullptr || better()) best[k] = &v;
  }

  std::vector<PickedKey> keys;
  keys.reserve(kVisemeCount);
  for (int k = 0; k < kVisemeCount; ++k) {
    const Viseme vis = Viseme(k);
    const VisemeInstance* b = best[std::size_t(k)];
    if (b == nullptr) {
      const std::string name(viseme_name(vis));
      const std::string example(kExampleWord[std::size_t(k)]);
      if (count[std::size_t(k)] == 0)
        return Error{"the script never says " + name + " (as in '" + example +
                     "'): every viseme class needs an instance; add words that hold it"};
      return Error{"the script's " + std::to_string(late[std::size_t(k)]) + " instance(s) of " +
                   name + " lie outside the video's frames (" + std::to_string(first) + " to " +
                   std::to_string(last) + " s): the video is too short for the script"};
    }
    // The frames within the search window and inside the segment; the nearest if none.
    const double lo = std::max(b->start, b->target - options.search_s);
    const double hi = std::min(b->end, b->target + options.search_s);
    const auto nearest = [&] {
      const auto it = std::lower_bound(frame_times.begin(), frame_times.end(), b->target);
      std::size_t i = std::size_t(it - frame_times.begin());
      if (i == frame_times.size() ||
          (i > 0 && b->target - frame_times[i - 1] <= frame_times[i] - b->target))
        --i;
      return i;
    }();
    std::size_t pick = nearest;
    if (!lip_speed.empty()) {
      const auto from = std::lower_bound(frame_times.begin(), frame_times.end(), lo);
      for (auto it = from; it != frame_times.end() && *it <= hi; ++it) {
        const std::size_t i = std::size_t(it - frame_times.begin());
        const double di = std::abs(frame_times[i] - b->target);
        const double dp = std::abs(frame_times[pick] - b->target);
        if (lip_speed[i] < lip_speed[pick] || (lip_speed[i] == lip_speed[pick] && di < dp))
          pick = i;
      }
    }
    keys.push_back({vis, *b, pick, count[std::size_t(k)]});
  }
  return keys;
}

std::optional<std::size_t> find_blink(std::span<const double> eye_change,
                                      std::span<const double> frame_times,
                                      const BlinkOptions& options) {
  const std::size_t n = std::min(eye_change.size(), frame_times.size());
  if (n < 3) return std::nullopt;
  // The change above its running median over a second: a blink is a short rise, while the
  // head's slow turns and the light's drift (the region compared with the labelled frame's)
  // move the baseline slowly.
  std::vector<double> rise(n), window;
  for (std::size_t i = 0, lo = 0, hi = 0; i < n; ++i) {
    while (frame_times[lo] < frame_times[i] - options.baseline_s) ++lo;
    while (hi + 1 < n && frame_times[hi + 1] <= frame_times[i] + options.baseline_s) ++hi;
    window.assign(eye_change.begin() + std::ptrdiff_t(lo),
                  eye_change.begin() + std::ptrdiff_t(hi + 1));
    std::nth_element(window.begin(), window.begin() + std::ptrdiff_t(window.size() / 2),
                     window.end());
    rise[i] = eye_change[i] - window[window.size() / 2];
  }
  std::vector<double> sorted(rise);
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(n / 2), sorted.end());
  const double median = sorted[n / 2];
  for (double& d : sorted) d = std::abs(d - median);
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(n / 2), sorted.end());
  const double mad = sorted[n / 2];
  const double threshold = median + std::max(options.mad_factor * mad, options.min_rise);
  const std::span<const double> signal(rise);

  // Runs above the threshold; a run's length is from the frame before it rose to the frame
  // after it fell (the closure lies somewhere between), bounded by the blink's duration.
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < n;) {
    if (signal[i] <= threshold) {
      ++i;
      continue;
    }
    std::size_t end = i, peak = i;
    while (end < n && signal[end] > threshold) {
      if (signal[end] > signal[peak]) peak = end;
      ++end;
    }
    const double before = frame_times[i > 0 ? i - 1 : i];
    const double after = frame_times[end < n ? end : n - 1];
    const double inside = frame_times[end - 1] - frame_times[i];
    const bool is_blink = after - before >= options.min_s && inside <= options.max_s;
    if (is_blink && (!best || signal[peak] > signal[*best])) best = peak;
    i = end;
  }
  return best;
}

}  // namespace talkface::core
