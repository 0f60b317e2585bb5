#pragma once
/// \file pass_spread.hpp
/// PassSpread: how far apart the per-key passes of a frame put each node, measured once at face
/// load for every ordered pair of keys, and the one-pass geometry that frames within a bound
/// are drawn with (docs/rendering.md, "One pass per frame").
///
/// The paper's frame draws key A on the mesh moved c of the way along A->B and key B on the
/// mesh moved 1 - c back along B->A. Node n lands at p_A = rest_A + c D_AB in the first pass and
/// at p_B = rest_B + (1 - c) D_BA in the second; their difference is linear in c, so its largest
/// length over c in [0, 1] is at c = 0 or c = 1: max(|rest_A - rest_B - D_BA|,
/// |rest_A + D_AB - rest_B|). The spread of (A, B) is that, the largest over all nodes; it is
/// symmetric, kept per ordered pair as the bank keeps its maps. When every pair of a frame's keys
/// is within a bound, the passes are all within about that bound of their weighted mean, and
/// one draw with every node at the mean (mean_positions) and each key's rest layout as its
/// texture coordinates is indistinguishable from the passes (measured in docs/rendering.md).
/// Pure: integers in, no GL. Immutable after measure(); safe to share between threads.

#include <cstdint>
#include <span>
#include <vector>

#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/frame_sampler.hpp"

namespace talkface::core {

class PassSpread {
 public:
  PassSpread() = default;
  /// Every ordered pair of `bank`: K (K - 1) * nodes work, about 0.2 ms for the default face.
  static PassSpread measure(const DisplacementBank& bank);

  int key_count() const { return keys_; }
  /// The spread of ordered pair (a, b) in pixels (0 when a == b). Keys must be in range.
  float px(int a, int b) const {
    return a == b ? 0.0f : spread_q4_[std::size_t(a) * std::size_t(keys_) + std::size_t(b)] / 16.0f;
  }
  /// The frame's weighted spread (pixels): sum over its passes k and j != k of w_k w_j
  /// spread(k, j), with w the blend weights. At every node the passes p_k lie about their mean
  /// p = sum_j w_j p_j with sum_k w_k |p_k - p| <= sum_k w_k sum_j w_j |p_k - p_j|, which is
  /// this when each pass pair is within its spread (exactly so for 2 keys, by measure for 3-4):
  /// the blend-weighted distance by which one pass moves what each key's texture shows. For 2
  /// keys it is 2 c (1 - c) spread(a, b): half the spread at c = 0.5, nothing at the ends,
  /// where the faint key's misplacement is weighed by its faintness. A frame of one pass is 0;
  /// a key out of range gives infinity.
  float weighted_px(const FrameDescription& d) const;
  /// True when the frame's weighted spread is within `bound_px`, so it may be drawn in one pass.
  bool within(const FrameDescription& d, float bound_px) const {
    return weighted_px(d) <= bound_px;
  }
  /// Ordered pairs (a != b) whose spread is within `bound_px`.
  int pairs_within(float bound_px) const;
  /// The largest spread of any pair (pixels).
  float max_px() const;

 private:
  int keys_ = 0;
  std::vector<float> spread_q4_;  ///< keys x keys, Q12.4 units (1/16 px), diagonal 0
};

/// The largest over the nodes of sum_k w_k |p_k - p| (pixels): how far, blend-weighted, the
/// passes of frame `d` put a node from their weighted mean p, from the passes' own positions
/// (those FrameSampler::positions gives, unrounded). What PassSpread::weighted_px bounds from
/// the pairs' table; for 3-4 keys, whose passes each move towards several keys at once, that
/// bound is loose and this is the measure (docs/rendering.md). `d` must come from
/// FrameSampler::describe on `bank`; a key or pair out of range gives infinity. Allocates
/// nothing: about nodes x passes x terms multiply-adds.
float pass_deviation_px(const DisplacementBank& bank, const FrameDescription& d);

/// The weighted mean of the passes' node positions of frame `d`, sum_k w_k p_k with p_k the
/// position FrameSampler::positions gives pass k (unrounded), rounded once to Q12.4 into `out`
/// (2 * node_count values). `d` must come from FrameSampler::describe on `bank`. Allocates
/// nothing.
void mean_positions(const DisplacementBank& bank, const FrameDescription& d,
                    std::span<std::int16_t> out);

}  // namespace talkface::core
