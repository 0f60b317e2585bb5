#include "align/banded_dtw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace talkface::platform::align {
namespace {

// c1..cN of every frame, mean taken away and scaled to unit length, so that a dot product is
// the cosine.
std::vector<float> unit_cepstra(const MfccFeatures& f) {
  const std::size_t n = f.frames(), d = f.coefficients - 1;
  std::vector<double> mean(d, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t c = 0; c < d; ++c) mean[c] += f.frame(k)[c + 1];
  for (double& m : mean) m /= double(n);
  std::vector<float> out(n * d);
  for (std::size_t k = 0; k < n; ++k) {
    float* v = out.data() + k * d;
    double norm = 0;
    for (std::size_t c = 0; c < d; ++c) {
      v[c] = float(f.frame(k)[c + 1] - mean[c]);
      norm += double(v[c]) * v[c];
    }
    // A frame exactly at the mean (possible only in theory) stays zero: cost 1 against all.
    if (norm > 0)
      for (std::size_t c = 0; c < d; ++c) v[c] = float(v[c] / std::sqrt(norm));
  }
  return out;
}

enum Step : std::uint8_t { kStart, kDiagonal, kFromAbove, kFromLeft };

}  // namespace

core::Result<WarpPath> banded_dtw(const MfccFeatures& query, const MfccFeatures& reference,
                                  const DtwOptions& options) {
  if (query.frames() == 0 || reference.frames() == 0)
    return core::Error{std::string("alignment: the ") +
                       (query.frames() == 0 ? "synthetic sound" : "recording") +
                       " has no MFCC frames"};
  if (query.coefficients != reference.coefficients || query.coefficients < 2)
    return core::Error{"alignment: the two sounds' MFCCs have " +
                       std::to_string(query.coefficients) + " and " +
                       std::to_string(reference.coefficients) + " coefficients"};
  if (query.sample_rate != reference.sample_rate || query.hop != reference.hop ||
      query.window != reference.window)
    return core::Error{"alignment: the two sounds' MFCC frames differ (" +
                       std::to_string(query.sample_rate) + " Hz, hop " + std::to_string(query.hop) +
                       " against " + std::to_string(reference.sample_rate) + " Hz, hop " +
                       std::to_string(reference.hop) + "): resample both to one rate"};
  const std::size_t n = query.frames(), m = reference.frames(), d = query.coefficients - 1;
  const auto q = unit_cepstra(query);
  const auto r = unit_cepstra(reference);

  // Row i visits columns [lo[i], hi[i]] around the diagonal point i·(m−1)/(n−1). A band at
  // least as wide as the diagonal's slope keeps consecutive rows' columns touching, so a path
  // always exists.
  const double slope = n > 1 ? double(m - 1) / double(n - 1) : 0.0;
  const auto band = std::max<std::size_t>(std::max<std::size_t>(options.band_frames, 1),
                                          std::size_t(std::ceil(slope)));
  std::vector<std::size_t> lo(n), hi(n), offset(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto centre = std::size_t(std::lround(double(i) * slope));
    lo[i] = centre > band ? centre - band : 0;
    hi[i] = std::min(m - 1, centre + band);
    if (i == 0) lo[i] = 0;
    if (i == n - 1) hi[i] = m - 1;
    offset[i + 1] = offset[i] + (hi[i] - lo[i] + 1);
  }

  // Two rows of summed cost; the step into every cell of the band, for the way back.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<Step> steps(offset[n]);
  std::vector<double> prev(m, kInf), cur(m, kInf);
  for (std::size_t i = 0; i < n; ++i) {
    const float* qi = q.data() + i * d;
    for (std::size_t j = lo[i]; j <= hi[i]; ++j) {
      const float* rj = r.data() + j * d;
      float dot = 0;
      for (std::size_t c = 0; c < d; ++c) dot += qi[c] * rj[c];
      const double cost = 1.0 - double(dot);
      double best = kInf;
      Step from = kStart;
      if (i == 0 && j == 0) {
        best = 0;
      } else {
        if (i > 0 && j > 0 && prev[j - 1] < best) best = prev[j - 1], from = kDiagonal;
        if (i > 0 && prev[j] < best) best = prev[j], from = kFromAbove;
        if (j > lo[i] && cur[j - 1] < best) best = cur[j - 1], from = kFromLeft;
      }
      cur[j] = best + cost;
      steps[offset[i] + (j - lo[i])] = from;
    }
    // Only this row's band is valid next time; the rest of the row is unreachable.
    if (i > 0)
      for (std::size_t j = lo[i - 1]; j <= hi[i - 1]; ++j) prev[j] = kInf;
    std::swap(prev, cur);
  }

  WarpPath path;
  const double total = prev[m - 1];
  std::size_t i = n - 1, j = m - 1;
  for (;;) {
    path.steps.push_back({std::uint32_t(i), std::uint32_t(j)});
    const Step s = steps[offset[i] + (j - lo[i])];
    if (s == kStart) break;
    if (s != kFromLeft) --i;
    if (s != kFromAbove) --j;
  }
  std::reverse(path.steps.begin(), path.steps.end());
  path.mean_cost = total / double(path.steps.size());
  return path;
}

}  // namespace talkface::platform::align
