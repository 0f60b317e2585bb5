#include "talkface/core/warp/pass_spread.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace talkface::core {

PassSpread PassSpread::measure(const DisplacementBank& bank) {
  PassSpread s;
  s.keys_ = bank.key_count();
  s.spread_q4_.assign(std::size_t(s.keys_) * std::size_t(s.keys_), 0.0f);
  const int nodes = bank.node_count();
  for (int a = 0; a < s.keys_; ++a)
    for (int b = a + 1; b < s.keys_; ++b) {
      const std::span<const std::int16_t> ra = bank.rest(a), rb = bank.rest(b);
      const std::span<const std::int16_t> ab = bank.pair(a, b), ba = bank.pair(b, a);
      // Squared lengths in exact integers (Q12.4 differences stay below 2^17 per axis).
      std::int64_t worst = 0;
      for (std::size_t i = 0; i < std::size_t(2 * nodes); i += 2) {
        const std::int64_t gx = std::int64_t(ra[i]) - rb[i],
                           gy = std::int64_t(ra[i + 1]) - rb[i + 1];
        const std::int64_t x0 = gx - ba[i], y0 = gy - ba[i + 1];  // c = 0: A at rest, B moved back
        const std::int64_t x1 = gx + ab[i], y1 = gy + ab[i + 1];  // c = 1: A moved, B at rest
        worst = std::max({worst, x0 * x0 + y0 * y0, x1 * x1 + y1 * y1});
      }
      const float q4 = std::sqrt(float(worst));
      s.spread_q4_[std::size_t(a) * std::size_t(s.keys_) + std::size_t(b)] = q4;
      s.spread_q4_[std::size_t(b) * std::size_t(s.keys_) + std::size_t(a)] = q4;
    }
  return s;
}

float PassSpread::weighted_px(const FrameDescription& d) const {
  double sum = 0;
  for (int i = 0; i < d.pass_count; ++i) {
    const PassDescription& pi = d.passes[std::size_t(i)];
    if (pi.key >= keys_) return std::numeric_limits<float>::infinity();
    for (int j = i + 1; j < d.pass_count; ++j) {
      const PassDescription& pj = d.passes[std::size_t(j)];
      if (pj.key >= keys_) return std::numeric_limits<float>::infinity();
      // Both orders (k, j) and (j, k) of the sum: twice w_i w_j spread(i, j).
      sum += 2.0 * double(pi.blend_q15) * double(pj.blend_q15) * px(pi.key, pj.key);
    }
  }
  return float(sum / (32768.0 * 32768.0));
}

int PassSpread::pairs_within(float bound_px) const {
  int n = 0;
  for (int a = 0; a < keys_; ++a)
    for (int b = 0; b < keys_; ++b) n += a != b && px(a, b) <= bound_px;
  return n;
}

float PassSpread::max_px() const {
  const auto it = std::max_element(spread_q4_.begin(), spread_q4_.end());
  return it == spread_q4_.end() ? 0.0f : *it / 16.0f;
}

float pass_deviation_px(const DisplacementBank& bank, const FrameDescription& d) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (d.pass_count < 1 || d.pass_count > kMaxBlendKeys) return kInf;
  for (int p = 0; p < d.pass_count; ++p) {
    const PassDescription& pass = d.passes[std::size_t(p)];
    if (pass.key >= bank.key_count() || pass.term_count > kMaxBlendKeys - 1) return kInf;
    for (int t = 0; t < pass.term_count; ++t)
      if (pass.terms[std::size_t(t)].pair >= bank.pair_count()) return kInf;
  }
  const std::size_t block = std::size_t(2 * bank.node_count());
  const std::int16_t* all = bank.all().data();
  double worst = 0;
  for (std::size_t i = 0; i < block; i += 2) {
    // Each pass's position, Q12.4 x 2^15 (rest_k 2^15 + sum_t w_t D_t), as mean_positions has it.
    std::array<double, kMaxBlendKeys> x{}, y{}, w{};
    double mx = 0, my = 0;
    for (int p = 0; p < d.pass_count; ++p) {
      const PassDescription& pass = d.passes[std::size_t(p)];
      const std::span<const std::int16_t> rest = bank.rest(pass.key);
      std::int64_t vx = std::int64_t(rest[i]) * kQ15One, vy = std::int64_t(rest[i + 1]) * kQ15One;
      for (int t = 0; t < pass.term_count; ++t) {
        const std::int16_t* m = all + std::size_t(pass.terms[std::size_t(t)].pair) * block + i;
        vx += std::int64_t(pass.terms[std::size_t(t)].weight_q15) * m[0];
        vy += std::int64_t(pass.terms[std::size_t(t)].weight_q15) * m[1];
      }
      const std::size_t k = std::size_t(p);
      x[k] = double(vx);
      y[k] = double(vy);
      w[k] = pass.blend_q15 / double(kQ15One);
      mx += w[k] * x[k];
      my += w[k] * y[k];
    }
    double sum = 0;
    for (std::size_t k = 0; k < std::size_t(d.pass_count); ++k)
      sum += w[k] * std::hypot(x[k] - mx, y[k] - my);
    worst = std::max(worst, sum);
  }
  return float(worst / (double(kQ15One) * 16.0));
}

void mean_positions(const DisplacementBank& bank, const FrameDescription& d,
                    std::span<std::int16_t> out) {
  const std::size_t block = std::size_t(2 * bank.node_count());
  const std::int16_t* all = bank.all().data();
  // Pass k puts a coordinate at rest_k + sum_t w_t D_t / 2^15; the mean weighs that by the
  // pass's blend w_k / 2^15: sum_k w_k (2^15 rest_k + sum_t w_t D_t) / 2^30, in int64.
  for (std::size_t i = 0; i < block; ++i) {
    std::int64_t acc = 0;
    for (int p = 0; p < d.pass_count; ++p) {
      const PassDescription& pass = d.passes[std::size_t(p)];
      std::int64_t v = std::int64_t(bank.rest(pass.key)[i]) * kQ15One;
      for (int t = 0; t < pass.term_count; ++t)
        v += std::int64_t(pass.terms[std::size_t(t)].weight_q15) *
             all[std::size_t(pass.terms[std::size_t(t)].pair) * block + i];
      acc += std::int64_t(pass.blend_q15) * v;
    }
    const std::int64_t r = (acc + (std::int64_t(1) << 29)) >> 30;
    out[i] = static_cast<std::int16_t>(std::clamp<std::int64_t>(r, -32768, 32767));
  }
}

}  // namespace talkface::core
