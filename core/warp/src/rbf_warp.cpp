#include "talkface/core/warp/rbf_warp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace talkface::core {
namespace {

// Below this reciprocal condition number the system counts as singular: the coefficients would
// be dominated by rounding and the map could hold huge values or NaN.
constexpr double kMinRcond = 1e-13;

}  // namespace

Result<RbfBasis> RbfBasis::create(std::span<const Vec2> centres, int width, int height,
                                  const WarpSettings& settings, std::string_view key_name) {
  RbfBasis b;
  const int n = static_cast<int>(centres.size());
  b.kernel_ = settings.kernel;
  b.affine_ = settings.affine || settings.kernel == RbfKernel::ThinPlate;
  b.scale_ = settings.units == RbfUnits::Pixels ? 1.0 : 1.0 / std::max(width, height);
  b.key_name_ = std::string(key_name);
  b.centres_.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    b.centres_(i, 0) = centres[static_cast<std::size_t>(i)].x * b.scale_;
    b.centres_(i, 1) = centres[static_cast<std::size_t>(i)].y * b.scale_;
  }
  b.widths_.setOnes(n);
  for (int i = 0; i < n; ++i) {
    double far = 0, near = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double d = (b.centres_.row(i) - b.centres_.row(j)).norm();
      far = std::max(far, d);
      near = std::min(near, d);
    }
    if (settings.kernel == RbfKernel::GaussianPaper) b.widths_(i) = far;  // eq. 3, as printed
    if (settings.kernel == RbfKernel::GaussianNearest) {
      const double s = settings.width_scale * near;
      b.widths_(i) = s * s;
    }
    if (!(b.widths_(i) > 0) || !std::isfinite(b.widths_(i)))
      return Error{"key '" + b.key_name_ + "': point " + std::string(control_point_label(i)) +
                   " gives a kernel width of zero (it coincides with another point)"};
  }
  const int m = b.system_size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  for (int r = 0; r < n; ++r) {
    for (int i = 0; i < n; ++i)
      a(r, i) = b.kernel(i, (b.centres_.row(r) - b.centres_.row(i)).squaredNorm());
    a(r, r) += settings.lambda;
  }
  if (b.affine_) {
    for (int r = 0; r < n; ++r) {
      const double row[3] = {1.0, b.centres_(r, 0), b.centres_(r, 1)};
      for (int k = 0; k < 3; ++k) {
        a(r, n + k) = row[k];
        a(n + k, r) = row[k];
      }
    }
  }
  // Equilibrate (D A D with D from the row sizes) so that the condition number judges the
  // placement of the points, not the units: thin-plate values in pixels are ~1e6 against the
  // affine block's 1, which alone would look singular.
  b.equil_.resize(m);
  for (int r = 0; r < m; ++r) {
    const double mx = a.row(r).cwiseAbs().maxCoeff();
    b.equil_(r) = mx > 0 ? 1.0 / std::sqrt(mx) : 1.0;
  }
  a = b.equil_.asDiagonal() * a * b.equil_.asDiagonal();
  b.lu_.compute(a);
  const double rcond = b.lu_.rcond();
  if (!(rcond > kMinRcond) || !b.lu_.isInvertible()) {
    // Name the point that carries most of the near-null direction: it is the one whose value
    // the system cannot tell from the others'.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
    const Eigen::VectorXd v = svd.matrixV().col(m - 1);
    int worst = 0;
    for (int i = 1; i < n; ++i)
      if (std::abs(v(i)) > std::abs(v(worst))) worst = i;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.1e", rcond);
    return Error{"key '" + b.key_name_ + "': the RBF system is singular (reciprocal condition " +
                 buf + "); point " + std::string(control_point_label(worst)) +
                 " cannot be told apart from the others"};
  }
  return b;
}

double RbfBasis::kernel(int i, double r2) const {
  switch (kernel_) {
    case RbfKernel::GaussianPaper:
    case RbfKernel::GaussianNearest: return std::exp(-r2 / widths_(i));
    case RbfKernel::ThinPlate: return r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0;  // r^2 log r
  }
  return 0;
}

Result<Eigen::MatrixXd> RbfBasis::solve(const Eigen::MatrixXd& targets) const {
  const int n = centre_count();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(system_size(), targets.cols());
  rhs.topRows(n) = targets;
  // A x = t  <=>  (D A D) y = D t, x = D y.
  Eigen::MatrixXd c = equil_.asDiagonal() * lu_.solve(equil_.asDiagonal() * rhs);
  if (!c.allFinite())
    return Error{"key '" + key_name_ + "': the RBF solve gave non-finite coefficients"};
  return c;
}

void RbfBasis::design_row(Vec2 p, double* row) const {
  const double x = p.x * scale_, y = p.y * scale_;
  const int n = centre_count();
  for (int i = 0; i < n; ++i) {
    const double dx = x - centres_(i, 0), dy = y - centres_(i, 1);
    row[i] = kernel(i, dx * dx + dy * dy);
  }
  if (affine_) {
    row[n] = 1.0;
    row[n + 1] = x;
    row[n + 2] = y;
  }
}

Eigen::MatrixXd RbfBasis::design(std::span<const Vec2> points) const {
  const int m = system_size();
  // Row-major scratch so that design_row writes contiguous values.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> d(
      static_cast<Eigen::Index>(points.size()), m);
  for (std::size_t r = 0; r < points.size(); ++r)
    design_row(points[r], d.data() + static_cast<std::ptrdiff_t>(r) * m);
  return d;
}

Result<RbfWarp> RbfWarp::solve(const FaceModel& face, int key_a, int key_b, const WarpSettings& s) {
  const int w = face.width(), h = face.height();
  const FaceKey& a = face.keys[static_cast<std::size_t>(key_a)];
  const FaceKey& b = face.keys[static_cast<std::size_t>(key_b)];
  const auto src = control_points(a.points, w, h);
  const auto dst = control_points(b.points, w, h);
  auto basis = RbfBasis::create(src, w, h, s, a.name);
  if (!basis) return basis.error();
  Eigen::MatrixXd targets(kControlPointCount, 2);
  for (int i = 0; i < kControlPointCount; ++i) {
    targets(i, 0) = double(dst[i].x) - double(src[i].x);
    targets(i, 1) = double(dst[i].y) - double(src[i].y);
  }
  auto coeffs = basis.value().solve(targets);
  if (!coeffs) return coeffs.error();
  RbfWarp warp;
  warp.basis_ = std::move(basis).value();
  warp.coeffs_ = std::move(coeffs).value();
  return warp;
}

Vec2 RbfWarp::displacement(Vec2 p) const {
  double row[kControlPointCount + 3];
  basis_.design_row(p, row);
  double dx = 0, dy = 0;
  for (int i = 0; i < basis_.system_size(); ++i) {
    dx += row[i] * coeffs_(i, 0);
    dy += row[i] * coeffs_(i, 1);
  }
  return {static_cast<float>(dx), static_cast<float>(dy)};
}

}  // namespace talkface::core
