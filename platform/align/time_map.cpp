#include "align/time_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace talkface::platform::align {

core::Result<TimeMap> TimeMap::from_path(const WarpPath& path, const MfccFeatures& query,
                                         const MfccFeatures& reference) {
  const std::size_t n = query.frames(), m = reference.frames();
  if (path.steps.empty() || n == 0 || m == 0 || path.steps.front().query != 0 ||
      path.steps.front().reference != 0 || path.steps.back().query != n - 1 ||
      path.steps.back().reference != m - 1)
    return core::Error{
        "alignment: the warp path does not join the two sounds' first and last "
        "frames (" +
        std::to_string(n) + " and " + std::to_string(m) + " frames)"};
  TimeMap t;
  t.first_.assign(n, -1.0);
  t.last_.assign(n, -1.0);
  t.mean_.assign(n, 0.0);
  std::vector<std::size_t> count(n, 0);
  for (const WarpStep& s : path.steps) {
    if (s.query >= n || s.reference >= m)
      return core::Error{"alignment: the warp path leaves the two sounds' frames"};
    if (count[s.query] == 0) t.first_[s.query] = s.reference;
    t.last_[s.query] = s.reference;
    t.mean_[s.query] += s.reference;
    ++count[s.query];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (count[i] == 0) return core::Error{"alignment: the warp path skips a frame"};
    t.mean_[i] /= double(count[i]);
  }
  t.query_first_s_ = query.frame_time(0);
  t.query_hop_s_ = query.hop_s();
  t.reference_first_s_ = reference.frame_time(0);
  t.reference_hop_s_ = reference.hop_s();
  t.reference_duration_s_ = reference.duration_s();
  return t;
}

double TimeMap::operator()(double query_s) const {
  const auto last = double(mean_.size() - 1);
  const double f = (query_s - query_first_s_) / query_hop_s_;
  const double inside = std::clamp(f, 0.0, last);
  // A time computed as a frame's centre may come out a rounding error either side of it:
  // within a millionth of a frame it is the centre.
  const double nearest = std::round(inside);
  if (std::abs(inside - nearest) < 1e-6) return finish(mean_[std::size_t(nearest)], f - inside);
  const auto k = std::size_t(inside);
  const double frac = inside - double(k);
  return finish(last_[k] + frac * (first_[k + 1] - last_[k]), f - inside);
}

double TimeMap::finish(double reference_frame, double frames_outside) const {
  // Before the first frame centre or after the last, time runs at the same rate in both.
  const double t =
      reference_first_s_ + reference_frame * reference_hop_s_ + frames_outside * query_hop_s_;
  return std::clamp(t, 0.0, reference_duration_s_);
}

std::vector<double> TimeMap::map(std::span<const double> query_s) const {
  std::vector<double> out;
  out.reserve(query_s.size());
  for (double t : query_s) out.push_back((*this)(t));
  return out;
}

}  // namespace talkface::platform::align
