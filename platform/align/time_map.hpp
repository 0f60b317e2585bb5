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
  /// Each query frame stands at the mean of the reference frames the path pairs it with (a
  /// frame the path holds while the reference pauses longer stands mid-pause), and times
  /// between frame centres are interpolated. Never decreasing in `query_s`; times outside the
  /// query's frames are held at its first and last frame and then shifted by the same amount,
  /// clamped to [0, the reference's duration].
  double operator()(double query_s) const;

  /// Every time of `query_s` mapped, in order.
  std::vector<double> map(std::span<const double> query_s) const;

 private:
  TimeMap() = default;
  std::vector<double> reference_frame_;  // per query frame: mean reference frame index
  double query_first_s_ = 0, query_hop_s_ = 0;
  double reference_first_s_ = 0, reference_hop_s_ = 0, reference_duration_s_ = 0;
};

}  // namespace talkface::platform::align
