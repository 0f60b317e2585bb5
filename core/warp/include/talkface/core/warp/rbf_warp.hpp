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
#include "talkface/core/warp/warp_settings.hpp"

namespace talkface::core {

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
