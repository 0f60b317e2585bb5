#pragma once
/// \file time_map.hpp
/// Times in the query sound (Flite's phone starts and ends in its synthetic reading) carried
/// through a warp path to times in the reference sound (the recording). Pure.

#include <cstddef>
#include <span>
#include <vector>

#include "align/banded_dtw.hpp"
#include "align/mfcc.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::align {

class TimeMap {
 public:
  /// The map a path gives between the two sequences it was made from. Errors: a path that
  /// does not run from (0, 0) to both sequences' last frames.
  static core::Result<TimeMap> from_path(const WarpPath& path, const MfccFeatures& query,
                                         const MfccFeatures& reference);

  /// The reference time of query time `query_s` (seconds; both from their sound's start).
  /// A time between two query frames' centres falls where the path passes from the one to
  /// the other: between the last reference frame paired with the first and the first paired
  /// with the second. So a phone boundary next to a pause the speaker held longer than Flite
  /// lands at the pause's edge, where the speech starts or stops, not inside it (the path
  /// spends the extra pause on one query frame). A time exactly at a frame's centre stands at
  /// the mean of its reference frames. Never decreasing in `query_s`; times outside the
  /// query's frames run on at the same rate, clamped to [0, the reference's duration].
  double operator()(double query_s) const;

  /// Every time of `query_s` mapped, in order.
  std::vector<double> map(std::span<const double> query_s) const;

 private:
  TimeMap() = default;
  // Seconds in the reference of a (fractional) reference frame, plus query frames beyond the
  // query's first or last centre; clamped to the reference's duration.
  double finish(double reference_frame, double frames_outside) const;
  // Per query frame: the first, last and mean reference frame the path pairs it with.
  std::vector<double> first_, last_, mean_;
  double query_first_s_ = 0, query_hop_s_ = 0;
  double reference_first_s_ = 0, reference_hop_s_ = 0, reference_duration_s_ = 0;
};

}  // namespace talkface::platform::align
