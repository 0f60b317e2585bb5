#pragma once
/// \file frame_sampler.hpp
/// FrameSampler: the per-frame path. A FrameState (keys A and B and the transition coefficient
/// c, or its general form of up to 4 weighted keys) becomes a FrameDescription (which key
/// textures to draw, with which blend weights and which precomputed displacement blocks) and,
/// for the CPU renderer and the tests, the node positions of every pass.
///
/// The paper's in-between I = (1 - c) I_A(c) + c I_B(1 - c) is the two-key case: pass A draws
/// key A's texture on the mesh moved c of the way along map A->B, with weight 1 - c; pass B
/// draws key B's texture moved (1 - c) of the way along B->A, with weight c. With weights w_k
/// (sum 1), pass k moves its mesh by sum_{m != k} w_m D(k->m) (RBF linearity: the warp towards a
/// mix of keys is the mix of the warps) and is blended with weight w_k.
///
/// Integers only, no allocation, no exceptions: weights are Q15 (32768 = 1.0), positions and
/// displacements Q12.4 (displacement_bank.hpp). A GLES2 renderer consumes the FrameDescription
/// directly: static rest positions and per-pair GL_SHORT displacement attributes, so a frame is
/// a few uniforms (term weights, blend weight) and one draw call per pass.
/// Thread-safety: const methods only; one FrameGeometry per thread.

#include <array>
#include <cstdint>
#include <vector>

#include "talkface/core/warp/displacement_bank.hpp"
#include "talkface/core/warp/head_transform.hpp"

namespace talkface::core {

inline constexpr std::int32_t kQ15One = 1 << 15;  ///< 1.0 in Q15
inline constexpr int kMaxBlendKeys = 4;

/// The transition state of the paper: from key_a to key_b, c_q15 of the way (0 .. 32768).
struct FrameState {
  std::uint16_t key_a = 0;
  std::uint16_t key_b = 0;
  std::uint16_t c_q15 = 0;
};

struct KeyWeight {
  std::uint16_t key = 0;
  std::uint16_t weight_q15 = 0;
};

/// The general form: up to 4 keys with Q15 weights (normalised by the sampler, so they need
/// not sum to exactly 32768; at least one must be positive).
struct BlendState {
  std::array<KeyWeight, kMaxBlendKeys> keys{};
  std::uint8_t count = 0;
};

/// One displacement block used by a pass, with its Q15 weight.
struct PassTerm {
  std::uint16_t pair = 0;  ///< DisplacementBank::pair_index
  std::uint16_t weight_q15 = 0;
};

/// One textured pass: key `key`'s texture on the mesh moved by sum of terms, blended by blend_q15.
struct PassDescription {
  std::uint16_t key = 0;
  std::uint16_t blend_q15 = 0;
  std::uint8_t term_count = 0;
  std::array<PassTerm, kMaxBlendKeys - 1> terms{};
};

/// Everything a renderer needs for one frame; blend weights sum to exactly 32768.
/// Passes with weight 0 are left out (so c = 0 is key A alone, exactly). `head` moves every
/// pass's nodes by their head weights after the displacements (head_rig.hpp); describe() sets
/// it to the identity, the caller to the frame's head pose.
struct FrameDescription {
  std::uint8_t pass_count = 0;
  std::array<PassDescription, kMaxBlendKeys> passes{};
  HeadTransform head;
};

/// Node positions (Q12.4, x at [2n], y at [2n + 1]) of every pass of a frame. Sized once for a
/// node count; the sampler writes into it without allocating.
struct FrameGeometry {
  explicit FrameGeometry(int nodes = 0) : node_count(nodes) {
    for (auto& p : positions) p.assign(std::size_t(2 * nodes), 0);
  }
  int node_count = 0;
  std::array<std::vector<std::int16_t>, kMaxBlendKeys> positions;
};

/// Borrows the bank: it must outlive the sampler.
class FrameSampler {
 public:
  explicit FrameSampler(const DisplacementBank& bank) : bank_(&bank) {}

  /// Describes a two-key frame. False (counted in failures()) on a key out of range or c > 1.
  bool describe(const FrameState& s, FrameDescription& out) const;
  /// Describes a blend of up to 4 keys (equal keys merged). False on bad keys/weights.
  bool describe(const BlendState& s, FrameDescription& out) const;
  /// The node positions of every pass of `d` into `out` (which must have bank.node_count()).
  void positions(const FrameDescription& d, FrameGeometry& out) const;
  /// describe + positions.
  bool sample(const FrameState& s, FrameDescription& d, FrameGeometry& out) const {
    if (!describe(s, d)) return false;
    positions(d, out);
    return true;
  }

  /// Number of refused frames so far (the per-frame path counts failures, never logs them).
  std::uint32_t failures() const { return failures_; }
  const DisplacementBank& bank() const { return *bank_; }

 private:
  const DisplacementBank* bank_;
  mutable std::uint32_t failures_ = 0;
};

}  // namespace talkface::core
