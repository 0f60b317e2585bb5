#pragma once
/// \file displacement_bank.hpp
/// DisplacementBank: for every ordered pair of keys (A, B), A != B, the displacement of every
/// node of the mesh from A's geometry towards B's, computed once at load and stored as int16.
///
/// Format: Q12.4 fixed point, a signed 16-bit value v means v / 16 pixels (kQ4One = 16), so the
/// resolution is 1/16 px and the range +-2047.9 px (images are limited to 2047 px a side by
/// validate_face). Values are rounded to nearest. Layout: one block per ordered pair, pair index
/// a * (K - 1) + (b < a ? b : b - 1); inside a block, node n holds dx at [2n] and dy at [2n + 1],
/// so a block is exactly a GL_SHORT vec2 vertex attribute array. Memory: K (K - 1) * nodes * 4
/// bytes (27 keys, default meshes of about 240 nodes: about 0.66 MB).
///
/// The rest positions of the nodes (= texture coordinates) are kept in the same Q12.4 format, one
/// block of 2 * nodes values per key (each key has its own feature-aware layout, face_mesh.hpp),
/// key k's block at [k * 2 * nodes]: a GL_SHORT vec2 attribute array per key.
/// Immutable after build; safe to read from any thread.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_mesh.hpp"
#include "talkface/core/warp/warp_settings.hpp"

namespace talkface::core {

inline constexpr int kQ4FracBits = 4;
inline constexpr int kQ4One = 1 << kQ4FracBits;  ///< 1 px in Q12.4

/// Pixels to Q12.4, rounded to nearest; false when it does not fit in int16.
bool to_q4(float px, std::int16_t& out);
inline float from_q4(std::int32_t q) { return static_cast<float>(q) / kQ4One; }

class DisplacementBank {
 public:
  /// Solves every ordered pair (one factorisation per source key, all targets at once), applies
  /// the mesh's border locks and the settings' fold repair, and quantises. Fails, naming the
  /// key and point, on bad input (validate_face), a singular system, or a displacement that
  /// does not fit the format.
  static Result<DisplacementBank> build(const FaceModel& face, const FaceMesh& mesh,
                                        const WarpSettings& settings);

  int key_count() const { return keys_; }
  int node_count() const { return nodes_; }
  int pair_count() const { return keys_ * (keys_ - 1); }
  /// The block index of the ordered pair (a, b), a != b.
  int pair_index(int a, int b) const { return a * (keys_ - 1) + (b < a ? b : b - 1); }
  /// The 2 * node_count() Q12.4 values of pair (a, b), a != b.
  std::span<const std::int16_t> pair(int a, int b) const {
    return {data_.data() + std::size_t(pair_index(a, b)) * std::size_t(2 * nodes_),
            std::size_t(2 * nodes_)};
  }
  /// Every block, in pair_index order (for uploading as one vertex buffer).
  std::span<const std::int16_t> all() const { return data_; }
  /// Rest positions (texture coordinates) of the nodes of every key, Q12.4: key k's node n has
  /// x at [k * 2 * node_count() + 2n], y at [... + 2n + 1]. (Bind key k's block per pass.)
  std::span<const std::int16_t> rest() const { return rest_; }
  /// Key `key`'s block of rest().
  std::span<const std::int16_t> rest(int key) const {
    return {rest_.data() + std::size_t(key) * std::size_t(2 * nodes_), std::size_t(2 * nodes_)};
  }
  /// Bytes held by the displacement blocks.
  std::size_t bytes() const { return data_.size() * sizeof(std::int16_t); }
  static std::size_t bytes_for(int keys, int nodes) {
    return std::size_t(keys) * std::size_t(keys - 1) * std::size_t(nodes) * 2 *
           sizeof(std::int16_t);
  }
  /// Fold-overs left after repair, summed over pairs (measured on the quantised values).
  int folds() const { return folds_; }

 private:
  int keys_ = 0;
  int nodes_ = 0;
  int folds_ = 0;
  std::vector<std::int16_t> data_;
  std::vector<std::int16_t> rest_;
};

}  // namespace talkface::core
