#include "cbfnav/core/mission/reachability.h"

#include <algorithm>
#include <cmath>

namespace cbfnav::core {

double VcbfHorizontalReach(const VisualLockingCbfParams& vcbf, const Eigen::Vector2d& u_W,
                           double altitude_m) {
  const double radius = (altitude_m - vcbf.p_D_C.z()) * std::tan(0.5 * vcbf.theta_f_rad);
  if (radius <= 0.0) return 0.0;
  // |r u + c| = radius, the larger root: r = -u.c + sqrt((u.c)^2 - |c|^2 + radius^2).
  const Eigen::Vector2d c = vcbf.p_D_C.head<2>();
  const double uc = u_W.dot(c);
  const double discriminant = uc * uc - c.squaredNorm() + radius * radius;
  return discriminant <= 0.0 ? 0.0 : std::max(0.0, -uc + std::sqrt(discriminant));
}

bool TargetSeenOnAscent(const ReachParams& params, const Eigen::Vector2d& p_W_T_xy,
                        const Eigen::Vector2d& u_W, double half_angle_rad, double margin_m) {
  const auto seen_from = [&](double r_m, double altitude_m) {
    const double height = altitude_m - params.target_height_m;
    if (height <= 0.0) return false;
    const double offset = (p_W_T_xy - r_m * u_W).norm();
    const double radius = std::min(height * std::tan(half_angle_rad),
                                   std::sqrt(std::max(0.0, params.detection_range_m *
                                                               params.detection_range_m -
                                                           height * height)));
    return offset <= radius - margin_m;
  };
  constexpr double kStep_m = 1e-3;  // the path's sampling, along and up
  const double a0 = params.takeoff_altitude_m;
  const double r0 = VcbfHorizontalReach(params.vcbf, u_W, a0);
  const int out_steps = static_cast<int>(std::ceil(r0 / kStep_m));
  for (int k = 0; k <= out_steps; ++k) {  // out at the take-off altitude
    if (seen_from(r0 * k / std::max(out_steps, 1), a0)) return true;
  }
  const int up_steps = static_cast<int>(std::ceil((params.max_altitude_m - a0) / kStep_m));
  for (int k = 0; k <= up_steps; ++k) {  // up the cone's edge to the ceiling
    const double a = a0 + (params.max_altitude_m - a0) * k / std::max(up_steps, 1);
    if (seen_from(VcbfHorizontalReach(params.vcbf, u_W, a), a)) return true;
  }
  return false;
}

double ReachableTargetDistance(const ReachParams& params, const Eigen::Vector2d& u_W,
                               double half_angle_rad) {
  double seen = 0.0, unseen = 100.0;
  if (!TargetSeenOnAscent(params, seen * u_W, u_W, half_angle_rad)) return 0.0;
  while (unseen - seen > 1e-3) {
    const double d = 0.5 * (seen + unseen);
    (TargetSeenOnAscent(params, d * u_W, u_W, half_angle_rad) ? seen : unseen) = d;
  }
  return seen;
}

}  // namespace cbfnav::core
