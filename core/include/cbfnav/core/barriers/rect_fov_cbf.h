#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "cbfnav/core/barriers/barrier_function.h"

namespace cbfnav::core {

/// The camera's rectangular field of view and the rectangle that must stay in it
/// (docs/rect_fov.md). Defaults: the default camera (configs/camera/d455_640x400.yaml: fx = fy =
/// 320 px, 640 x 400 px, the principal point centred) and the base's array
/// (configs/layouts/base_array.yaml) in W.
struct RectFovCbfParams {
  /// The camera's origin in the body frame D, m; the camera's axes are D's (forward-right-down,
  /// docs/deviations.md: the paper's frame C), its optical axis D's z.
  Eigen::Vector3d p_D_C{-0.1, 0.0, 0.1};
  /// Half-angle of the image along the camera's x axis (the body's forward: the image's height
  /// with the default mount, x_Copt = y_D, y_Copt = -x_D): atan(200 px / 320 px), rad.
  double half_angle_x_rad = std::atan(200.0 / 320.0);
  /// Half-angle along the camera's y axis (the body's right: the image's width), rad.
  double half_angle_y_rad = std::atan(320.0 / 320.0);
  /// Taken off both half-angles: calibration error, distortion, the mount's error, rad.
  double angle_margin_rad = 2.0 * std::numbers::pi / 180.0;
  /// The protected rectangle in the argument frame F's plane z_F = 0, m: its four corners
  /// (x_min or x_max, y_min or y_max, 0) must stay in the image. Default: the base array's outer
  /// marker corners in W.
  double x_min_m = -0.33;
  double x_max_m = 0.13;
  double y_min_m = -0.23;
  double y_max_m = 0.23;
  /// Evaluate in the camera's actual attitude (BarrierContext::R_D_B), rather than in the
  /// mission's frame B (the smoothed body frame, as the paper's cone): the comparison of
  /// docs/rect_fov.md.
  bool true_attitude = true;
  /// Include the rotation term -omega_D x p of the measured body rate as the rows' drift.
  bool body_rate = true;

  /// Empty when valid, otherwise which field is wrong, its value and the expected range.
  std::string Validate() const;
};

/// The rectangular field-of-view CBF: sixteen rows, one per image edge e and protected corner k,
///   h_ek = n_e . p_C^k,   p_C^k = R_D^B (p + R_B^F c_k) - p_D^C,
/// with p = p_B^F the argument (F's origin in the mission's frame B), c_k the corner in F, and
/// n_e the unit inward normal of edge e's plane through the camera's centre: for the edge x = z
/// tan(a), n = (-1, 0, tan a) / sqrt(1 + tan^2 a), and likewise for -x, +y, -y, with a and b the
/// half-angles less the margin. h_ek (m) is the corner's distance inside the edge's plane: all
/// sixteen >= 0 is the rectangle inside the image (the image's region is the convex pyramid the
/// four planes bound, so the corners' convex hull is in it too). Each row is linear in p for a
/// given camera attitude. With p' = -u (as the VCBF: s = -1) and the camera turning at omega_D,
///   h_ek' = -(R_B^D n_e) . u - n_e . (omega_D x p_D^k),   p_D^k = p_C^k + p_D^C,
/// so dh/dp = R_B^D n_e (unit length) and drift = -n_e . (omega_D x p_D^k) (docs/rect_fov.md,
/// eq. rect_fov_dot). margin_scale = |p_D^k|: turning the body by phi moves the corner by at most
/// |p_D^k| phi.
class RectFovCbf final : public BarrierFunction {
 public:
  static constexpr int kCorners = 4;
  static constexpr int kEdges = 4;

  /// Throws std::invalid_argument when params.Validate() fails.
  explicit RectFovCbf(const RectFovCbfParams& params = {});

  std::string_view name() const override { return "rect_fov"; }
  /// The smallest row's value and gradient with the default context (camera axes = B's = F's).
  BarrierEvaluation Evaluate(const Eigen::Vector3d& p_B_F) const override;
  int num_rows() const override { return kCorners * kEdges; }
  /// Row 4 k + e: corner k (x_min y_min, x_max y_min, x_min y_max, x_max y_max), edge e (+x, -x,
  /// +y, -y).
  void EvaluateRows(const Eigen::Vector3d& p_B_F, const BarrierContext& context,
                    BarrierRows* rows) const override;
  double kinematics_sign() const override { return -1.0; }

  const RectFovCbfParams& params() const { return params_; }
  /// The edges' unit inward normals in the camera frame C, in row order.
  const std::array<Eigen::Vector3d, kEdges>& normals_C() const { return normals_C_; }
  /// The protected corners in F, in row order.
  const std::array<Eigen::Vector3d, kCorners>& corners_F() const { return corners_F_; }

 private:
  RectFovCbfParams params_;
  std::array<Eigen::Vector3d, kEdges> normals_C_;
  std::array<Eigen::Vector3d, kCorners> corners_F_;
};

}  // namespace cbfnav::core
