#pragma once
/// \file warp_settings.hpp
/// How a transition's RBF warp is made (WarpSettings), the control points it interpolates (the
/// 17 feature points and the 4 image corners) and the checks every face must pass before a warp.
/// Apart from rbf_warp.hpp so that the many files that only pass settings along (the bank, the
/// fold check, the face loader and all that include them) do not parse Eigen: Eigen/Dense is
/// about a third of a typical translation unit's compile time here.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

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

}  // namespace talkface::core
