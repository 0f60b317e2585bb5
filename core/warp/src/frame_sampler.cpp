#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::core {

bool FrameSampler::describe(const FrameState& s, FrameDescription& out) const {
  if (s.c_q15 > kQ15One) {
    ++failures_;
    return false;
  }
  BlendState b;
  b.count = 2;
  b.keys[0] = {s.key_a, static_cast<std::uint16_t>(kQ15One - s.c_q15)};
  b.keys[1] = {s.key_b, s.c_q15};
  return describe(b, out);
}

bool FrameSampler::describe(const BlendState& s, FrameDescription& out) const {
  const int k = bank_->key_count();
  if (s.count == 0 || s.count > kMaxBlendKeys) {
    ++failures_;
    return false;
  }
  // Merge equal keys and drop zero weights.
  struct Merged {
    std::uint16_t key;
    std::int32_t weight;
  };
  std::array<Merged, kMaxBlendKeys> keys{};
  int n = 0;
  std::int32_t sum = 0;
  for (int i = 0; i < s.count; ++i) {
    const KeyWeight kw = s.keys[i];
    if (kw.key >= k) {
      ++failures_;
      return false;
    }
    if (kw.weight_q15 == 0) continue;
    sum += kw.weight_q15;
    int j = 0;
    while (j < n && keys[j].key != kw.key) ++j;
    if (j == n) keys[n++] = {kw.key, 0};
    keys[j].weight += kw.weight_q15;
  }
  if (sum == 0) {
    ++failures_;
    return false;
  }
  // Normalise to exactly 32768 (the rounding remainder goes to the heaviest key) so that the
  // blend neither brightens nor darkens and the term sums cannot overflow int32.
  std::array<std::int32_t, kMaxBlendKeys> w{};
  std::int32_t total = 0;
  int heaviest = 0;
  for (int i = 0; i < n; ++i) {
    w[i] = static_cast<std::int32_t>((std::int64_t(keys[i].weight) * kQ15One + sum / 2) / sum);
    total += w[i];
    if (w[i] > w[heaviest]) heaviest = i;
  }
  w[heaviest] += kQ15One - total;
  out.pass_count = 0;
  out.head = {};
  for (int i = 0; i < n; ++i) {
    if (w[i] <= 0) continue;
    PassDescription& p = out.passes[out.pass_count++];
    p.key = keys[i].key;
    p.blend_q15 = static_cast<std::uint16_t>(w[i]);
    p.term_count = 0;
    for (int m = 0; m < n; ++m) {
      if (m == i || w[m] <= 0) continue;
      p.terms[p.term_count++] = {
          static_cast<std::uint16_t>(bank_->pair_index(keys[i].key, keys[m].key)),
          static_cast<std::uint16_t>(w[m])};
    }
  }
  return true;
}

void FrameSampler::positions(const FrameDescription& d, FrameGeometry& out) const {
  const int n = bank_->node_count();
  const std::int16_t* all = bank_->all().data();
  const std::size_t block = std::size_t(2 * n);
  for (int p = 0; p < d.pass_count; ++p) {
    const PassDescription& pass = d.passes[p];
    const std::int16_t* rest =
        bank_->rest().data() + std::size_t(pass.key) * block;  // its key's layout
    std::int16_t* pos = out.positions[std::size_t(p)].data();
    const std::int16_t* blocks[kMaxBlendKeys - 1] = {};
    std::int32_t weights[kMaxBlendKeys - 1] = {};
    for (int t = 0; t < pass.term_count; ++t) {
      blocks[t] = all + std::size_t(pass.terms[t].pair) * block;
      weights[t] = pass.terms[t].weight_q15;
    }
    if (pass.term_count == 1) {  // the two-key case: one term, a loop the compiler vectorises
      const std::int32_t w0 = weights[0];
      const std::int16_t* d0 = blocks[0];
      for (std::size_t i = 0; i < block; ++i) {
        const std::int32_t v = rest[i] + ((w0 * d0[i] + (1 << 14)) >> 15);
        pos[i] = static_cast<std::int16_t>(v < -32768 ? -32768 : (v > 32767 ? 32767 : v));
      }
      continue;
    }
    for (std::size_t i = 0; i < block; ++i) {
      // Sum of weights <= 32768 and |d| <= 32767, so the sum fits int32.
      std::int32_t acc = 0;
      for (int t = 0; t < pass.term_count; ++t) acc += weights[t] * blocks[t][i];
      std::int32_t v = rest[i] + ((acc + (1 << 14)) >> 15);
      v = v < -32768 ? -32768 : (v > 32767 ? 32767 : v);
      pos[i] = static_cast<std::int16_t>(v);
    }
  }
}

}  // namespace talkface::core
