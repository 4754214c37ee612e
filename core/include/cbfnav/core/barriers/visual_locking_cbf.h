#pragma once

#include <numbers>
#include <string>

#include "cbfnav/core/barriers/barrier_function.h"

namespace cbfnav::core {

struct VisualLockingCbfParams {
  /// The camera's origin in the body frame D, m (paper: [-0.1, 0, 0.1]: 0.1 m behind, 0.1 m below).
  Eigen::Vector3d p_D_C{-0.1, 0.0, 0.1};
  /// The constrained field of view theta^f: the full apex angle of the cone, rad (paper: 50 deg).
  double theta_f_rad = 50.0 * std::numbers::pi / 180.0;
  /// Floor on the horizontal distance sqrt(l_D^W) in the gradient, m: eq. (hv_derivative) divides
  /// by it, and straight above the base its direction is undefined. Below the floor the
  /// horizontal gradient fades linearly to zero, which is also its limit on the cone's axis.
  double min_horizontal_distance_m = 1e-6;

  /// Empty when valid, otherwise which field is wrong, its value and the expected range.
  std::string Validate() const;
};

/// The visual-locking CBF h_v of eq. (vcbf): the base stays inside a cone of apex angle theta_f
/// around the camera's downward axis. Its argument is p_D^W, the base frame's origin in the body
/// frame D (z-down: the base below the drone has z > 0). Since p_D^W moves opposite to the drone,
/// p_D^W' = -u for the drone's body-frame velocity u (rotation neglected, as in the paper):
/// kinematics_sign() is -1, although the paper writes p_D^W' = u_1.
class VisualLockingCbf final : public BarrierFunction {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit VisualLockingCbf(const VisualLockingCbfParams& params = {});

  std::string_view name() const override { return "visual_locking"; }
  BarrierEvaluation Evaluate(const Eigen::Vector3d& p_D_W) const override;
  double kinematics_sign() const override { return -1.0; }

  const VisualLockingCbfParams& params() const { return params_; }

 private:
  VisualLockingCbfParams params_;
};

}  // namespace cbfnav::core
