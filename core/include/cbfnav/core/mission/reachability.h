#pragma once

#include <string>

#include <Eigen/Core>

#include "cbfnav/core/barriers/visual_locking_cbf.h"

namespace cbfnav::core {

/// What bounds how far away a target can be found (docs/mission.md, "When the target is out of
/// reach"): the visual lock on the base, the ceiling, and how the camera sees the target.
struct ReachParams {
  VisualLockingCbfParams vcbf;     ///< the lock on the base while ascending
  double takeoff_altitude_m = 1.0; ///< where the ascent starts, above the base
  double max_altitude_m = 2.5;     ///< the ceiling
  /// The target is seen when its origin lies within this angle of Z_D ...
  double detection_half_angle_rad = 0.558;
  double detection_range_m = 3.0;  ///< ... and this close, m
  double target_height_m = 0.07;   ///< the target frame's origin above the base's, m
};

/// The farthest the drone can be from the base along the horizontal unit direction `u_W` at
/// altitude `altitude_m` above it with h_v >= 0 (eq. vcbf), level and heading along W's x (as
/// while ascending): the base seen from the camera, -r u - c (c the camera's horizontal offset
/// p_D^C), within the cone's radius (altitude - z_C) tan(theta_f / 2). 0 when even straight
/// above the base is outside the cone.
double VcbfHorizontalReach(const VisualLockingCbfParams& vcbf, const Eigen::Vector2d& u_W,
                           double altitude_m);

/// Whether the target at p_W_T_xy (its horizontal position from the base) comes within
/// `half_angle_rad` of the camera axis and the detection range at some point of the ascent along
/// u_W: horizontally at the take-off altitude out to the cone's edge, then up the edge to the
/// ceiling. `margin_m` shrinks the detection radius (the path is the model's, not the flown one).
bool TargetSeenOnAscent(const ReachParams& params, const Eigen::Vector2d& p_W_T_xy,
                        const Eigen::Vector2d& u_W, double half_angle_rad, double margin_m = 0.0);

/// The farthest target distance straight along u_W that the ascent sees within
/// `half_angle_rad`, m (by bisection on TargetSeenOnAscent, to 1 mm).
double ReachableTargetDistance(const ReachParams& params, const Eigen::Vector2d& u_W,
                               double half_angle_rad);

}  // namespace cbfnav::core
