#pragma once
/// \file rbf_warp.hpp
/// RbfWarp: the radial basis function warp of the paper (section 2) between the feature points of
/// two keys, and the candidate kernels the project measures against it (docs/warp.md).
///
/// What is interpolated is the DISPLACEMENT of each control point (target - source), not its
/// position, so an identity transition gives exactly zero and the regulariser only softens motion
/// instead of shrinking the face towards the origin. The control points are the 17 labelled
/// feature points plus the 4 image corners (displacement 0, the paper's "convexity" points).
///
/// Precomputation only: float/double and Eigen, allocation allowed. Not thread-safe per object;
/// distinct objects may be used from distinct threads.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "talkface/core/result.hpp"
#include "talkface/core/warp/face_model.hpp"

namespace talkface::core {

/// The radial function family.
enum class RbfKernel : std::uint8_t {
  /// The paper exactly: h_i(r) = exp(-r^2 / s_i), s_i = max_{j != i} |x_j - x_i| (eq. 3), in the
  /// coordinate units of WarpSettings::units. Note r^2 / s_i mixes units, so the units set the
  /// width.
  GaussianPaper,
  /// Gaussian with a per-centre width from the nearest-neighbour spacing:
  /// h_i(r) = exp(-r^2 / (k d_i)^2), d_i = min_{j != i} |x_j - x_i|, k = WarpSettings::width_scale.
  /// Unit-free: scaling the image scales every width with it.
  GaussianNearest,
  /// Thin-plate spline h(r) = r^2 log r; always with the affine term (it needs it).
  ThinPlate,
};

/// Coordinates the kernel sees (the displacements themselves are always pixels).
enum class RbfUnits : std::uint8_t {
  Pixels,      ///< image pixels
  Normalized,  ///< pixels / max(width, height): the image spans [0, 1]
};

/// How a transition's warp is made. The default is the kernel chosen by measurement in
/// docs/warp.md; WarpSettings::paper() is the paper exactly.
struct WarpSettings {
  RbfKernel kernel = RbfKernel::GaussianNearest;
  RbfUnits units = RbfUnits::Pixels;
  bool affine = true;        ///< add an affine term a0 + a1 x + a2 y with the usual side conditions
  double lambda = 0.01;      ///< Tikhonov term of eq. 5: (H + lambda I) c = target
  double width_scale = 1.0;  ///< k of GaussianNearest
  bool repair_folds = true;  ///< relax mesh node displacements of inverting triangles (fold_check)
  int repair_iterations = 200;  ///< bound on the relaxation sweeps

  /// The paper's RBF exactly (Gaussian, eq. 3 stiffness, lambda 0.01, pixel units, no affine
  /// term, no repair), with displacements interpolated.
  static WarpSettings paper() {
    WarpSettings s;
    s.kernel = RbfKernel::GaussianPaper;
    s.units = RbfUnits::Pixels;
    s.affine = false;
    s.repair_folds = false;
    return s;
  }
};

/// A short name for tables and logs ("paper/px", "tps+affine/norm+repair", ...).
std::string describe(const WarpSettings& s);

inline constexpr int kControlPointCount = kFeaturePointCount + 4;  ///< 17 features + 4 corners

/// The control points of a key: its 17 feature points, then the corners (0,0), (w,0), (0,h), (w,h).
std::array<Vec2, kControlPointCount> control_points(const FeaturePoints& points, int width,
                                                    int height);

/// The label of control point i: a feature point label, or "corner_top_left" etc.
std::string_view control_point_label(int i);

/// Checks what every warp needs: at least one key, all keys of one size (sizes named when not),
/// a size the Q12.4 formats can hold (1..2047 px), every feature point finite and inside the
/// image, no two control points of a key closer than kMinPointSeparation (key and points named).
Status validate_face(const FaceModel& face);

/// Control points closer than this (pixels) count as coinciding: the interpolant would have to
/// give two different displacements at one place.
inline constexpr float kMinPointSeparation = 1.0f;

/// The radial basis of one source key: its centres, widths and the factorised system matrix.
/// Solving for many targets (every B for one A) reuses one factorisation.
class RbfBasis {
 public:
  /// Builds and factorises the system for these centres (pixels). Fails, naming key_name and
  /// the offending point, when the system is singular or not finite.
  static Result<RbfBasis> create(std::span<const Vec2> centres, int width, int height,
                                 const WarpSettings& settings, std::string_view key_name);

  int centre_count() const { return static_cast<int>(centres_.rows()); }
  /// Unknowns per coordinate: centres, plus 3 with the affine term.
  int system_size() const { return centre_count() + (affine_ ? 3 : 0); }

  /// Coefficients (system_size x columns) for displacement targets (centre_count x columns,
  /// pixels). Columns are independent targets, e.g. dx and dy of several keys B.
  Result<Eigen::MatrixXd> solve(const Eigen::MatrixXd& targets) const;

  /// The design matrix at points (pixels): row r holds the basis values at points[r], so that
  /// design(points) * coefficients is the interpolated displacement there.
  Eigen::MatrixXd design(std::span<const Vec2> points) const;

  /// One row of design() for one point, into row (system_size() values).
  void design_row(Vec2 p, double* row) const;

  /// The parts, for evaluators elsewhere (the dense baseline of the benchmark, a shader).
  const Eigen::MatrixX2d& centres() const { return centres_; }  ///< kernel units
  const Eigen::VectorXd& widths() const { return widths_; }
  double scale() const { return scale_; }  ///< pixels -> kernel units
  RbfKernel kernel_kind() const { return kernel_; }
  bool has_affine() const { return affine_; }

 private:
  double kernel(int i, double r2) const;

  Eigen::MatrixX2d centres_;  ///< in kernel units
  Eigen::VectorXd widths_;    ///< per centre: s_i (paper) or (k d_i)^2 (nearest); unused for TPS
  Eigen::FullPivLU<Eigen::MatrixXd> lu_;  ///< of the equilibrated matrix D A D
  Eigen::VectorXd equil_;                 ///< D
  RbfKernel kernel_ = RbfKernel::GaussianPaper;
  bool affine_ = false;
  double scale_ = 1.0;  ///< pixels -> kernel units
  std::string key_name_;
};

/// The warp of one ordered pair of keys A -> B: displacement (pixels) of any point of A's image
/// towards B's geometry. Owns its basis and coefficients.
class RbfWarp {
 public:
  /// Solves for the displacements target[i] - source[i] of the control points of the two keys.
  static Result<RbfWarp> solve(const FaceModel& face, int key_a, int key_b, const WarpSettings& s);

  /// The displacement at p (pixels).
  Vec2 displacement(Vec2 p) const;

  const RbfBasis& basis() const { return basis_; }
  const Eigen::MatrixXd& coefficients() const { return coeffs_; }  ///< system_size x 2

 private:
  RbfBasis basis_;
  Eigen::MatrixXd coeffs_;
};

}  // namespace talkface::core
