#include "talkface/core/warp/displacement_bank.hpp"

#include <cmath>

#include "talkface/core/warp/fold_check.hpp"
#include "talkface/core/warp/rbf_warp.hpp"

namespace talkface::core {

bool to_q4(float px, std::int16_t& out) {
  const float v = std::nearbyint(px * static_cast<float>(kQ4One));
  if (!(v >= -32768.0f && v <= 32767.0f)) return false;  // also false for NaN
  out = static_cast<std::int16_t>(v);
  return true;
}

namespace {

Error out_of_range(const FaceKey& a, const FaceKey& b, int node, Vec2 d) {
  return Error{"displacement bank: key '" + a.name + "' -> '" + b.name + "': node " +
               std::to_string(node) + " moves outside the Q12.4 range (" + std::to_string(d.x) +
               ", " + std::to_string(d.y) + " px)"};
}

// Writes the displacements into out as Q12.4; the first node that does not fit, or -1.
int store_q4(std::span<const Vec2> d, std::int16_t* out) {
  for (std::size_t i = 0; i < d.size(); ++i)
    if (!to_q4(d[i].x, out[2 * i]) || !to_q4(d[i].y, out[2 * i + 1])) return static_cast<int>(i);
  return -1;
}

}  // namespace

Result<DisplacementBank> DisplacementBank::build(const FaceModel& face, const FaceMesh& mesh,
                                                 const WarpSettings& s) {
  if (Status v = validate_face(face); !v) return v.error();
  if (mesh.width != face.width() || mesh.height != face.height())
    return Error{"displacement bank: mesh built for " + std::to_string(mesh.width) + "x" +
                 std::to_string(mesh.height) + " but face '" + face.name + "' is " +
                 std::to_string(face.width()) + "x" + std::to_string(face.height())};
  DisplacementBank bank;
  const int k = static_cast<int>(face.keys.size());
  const int n = mesh.node_count();
  bank.keys_ = k;
  bank.nodes_ = n;
  bank.data_.assign(bytes_for(k, n) / sizeof(std::int16_t), 0);
  if (mesh.feature_aware() && mesh.key_nodes.size() != face.keys.size())
    return Error{"displacement bank: mesh has layouts for " +
                 std::to_string(mesh.key_nodes.size()) + " keys but face '" + face.name + "' has " +
                 std::to_string(face.keys.size())};
  bank.rest_.resize(std::size_t(2 * n) * std::size_t(k));
  for (int key = 0; key < k; ++key) {
    const auto rest = mesh.rest(key);
    std::int16_t* out = bank.rest_.data() + std::size_t(2 * n) * std::size_t(key);
    for (int i = 0; i < n; ++i)
      if (!to_q4(rest[std::size_t(i)].x, out[2 * i]) ||
          !to_q4(rest[std::size_t(i)].y, out[2 * i + 1]))
        return Error{"displacement bank: node " + std::to_string(i) + " of key '" +
                     face.keys[std::size_t(key)].name + "' is outside the Q12.4 range"};
  }
  if (k < 2) return bank;
  const int w = face.width(), h = face.height();
  std::vector<Vec2> d(std::size_t(n), Vec2{});
  for (int a = 0; a < k; ++a) {
    const FaceKey& ka = face.keys[std::size_t(a)];
    const auto src = control_points(ka.points, w, h);
    auto basis = RbfBasis::create(src, w, h, s, ka.name);
    if (!basis) return basis.error();
    // All targets of A at once: columns (dx, dy) per B.
    Eigen::MatrixXd targets(kControlPointCount, 2 * (k - 1));
    for (int b = 0, col = 0; b < k; ++b) {
      if (b == a) continue;
      const auto dst = control_points(face.keys[std::size_t(b)].points, w, h);
      for (int i = 0; i < kControlPointCount; ++i) {
        targets(i, col) = double(dst[i].x) - double(src[i].x);
        targets(i, col + 1) = double(dst[i].y) - double(src[i].y);
      }
      col += 2;
    }
    auto coeffs = basis.value().solve(targets);
    if (!coeffs) return coeffs.error();
    const auto rest = mesh.rest(a);
    const Eigen::MatrixXd disp = basis.value().design(rest) * coeffs.value();
    for (int b = 0, col = 0; b < k; ++b) {
      if (b == a) continue;
      for (int i = 0; i < n; ++i)
        d[std::size_t(i)] = {static_cast<float>(disp(i, col)),
                             static_cast<float>(disp(i, col + 1))};
      col += 2;
      apply_locks(mesh, d);
      if (s.repair_folds) repair_folds(mesh, rest, d, s.repair_iterations);  // counts first
      std::int16_t* out =
          bank.data_.data() + std::size_t(bank.pair_index(a, b)) * std::size_t(2 * n);
      // Rounding to 1/16 px can tip a sliver the repair left over; unfold_on_grid mends that on
      // the grid itself (fold_check.hpp says why repairing in float again does not).
      if (const int bad = store_q4(d, out); bad >= 0)
        return out_of_range(ka, face.keys[std::size_t(b)], bad, d[std::size_t(bad)]);
      for (int i = 0; i < n; ++i)
        d[std::size_t(i)] = {from_q4(out[2 * i]), from_q4(out[2 * i + 1])};
      int folds = count_inverted_triangles(mesh, rest, d);
      if (s.repair_folds && folds > 0) {
        folds = unfold_on_grid(mesh, rest, d);  // moves nodes by whole 1/16 px steps
        if (const int bad = store_q4(d, out); bad >= 0)
          return out_of_range(ka, face.keys[std::size_t(b)], bad, d[std::size_t(bad)]);
      }
      bank.folds_ += folds;
    }
  }
  return bank;
}

}  // namespace talkface::core
