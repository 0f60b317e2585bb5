#include "talkface/core/displacement_bank.hpp"

#include <cmath>

#include "talkface/core/fold_check.hpp"

namespace talkface::core {

bool to_q4(float px, std::int16_t& out) {
  const float v = std::nearbyint(px * static_cast<float>(kQ4One));
  if (!(v >= -32768.0f && v <= 32767.0f)) return false;  // also false for NaN
  out = static_cast<std::int16_t>(v);
  return true;
}

Result<DisplacementBank> DisplacementBank::build(const FaceModel& face, const FaceMesh& mesh,
                                                 const WarpSettings& s) {
  if (Status v = validate_face(face); !v) return v.error;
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
  bank.rest_.resize(std::size_t(2 * n));
  for (int i = 0; i < n; ++i)
    if (!to_q4(mesh.nodes[i].x, bank.rest_[std::size_t(2 * i)]) ||
        !to_q4(mesh.nodes[i].y, bank.rest_[std::size_t(2 * i + 1)]))
      return Error{"displacement bank: node " + std::to_string(i) + " is outside the Q12.4 range"};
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
    const Eigen::MatrixXd disp = basis.value().design(mesh.nodes) * coeffs.value();
    for (int b = 0, col = 0; b < k; ++b) {
      if (b == a) continue;
      for (int i = 0; i < n; ++i)
        d[std::size_t(i)] = {static_cast<float>(disp(i, col)), static_cast<float>(disp(i, col + 1))};
      col += 2;
      apply_locks(mesh, d);
      if (s.repair_folds && count_inverted_triangles(mesh, d) > 0)
        repair_folds(mesh, d, s.repair_iterations);
      std::int16_t* out = bank.data_.data() + std::size_t(bank.pair_index(a, b)) * std::size_t(2 * n);
      for (int i = 0; i < n; ++i) {
        if (!to_q4(d[std::size_t(i)].x, out[2 * i]) || !to_q4(d[std::size_t(i)].y, out[2 * i + 1]))
          return Error{"displacement bank: key '" + ka.name + "' -> '" +
                       face.keys[std::size_t(b)].name + "': node " + std::to_string(i) +
                       " moves outside the Q12.4 range (" + std::to_string(d[std::size_t(i)].x) +
                       ", " + std::to_string(d[std::size_t(i)].y) + " px)"};
        d[std::size_t(i)] = {from_q4(out[2 * i]), from_q4(out[2 * i + 1])};
      }
      bank.folds_ += count_inverted_triangles(mesh, d);
    }
  }
  return bank;
}

}  // namespace talkface::core
