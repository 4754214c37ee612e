#include "cbfnav/core/barriers/visual_locking_cbf.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cbfnav/frames/format.h"

namespace cbfnav::core {

std::string VisualLockingCbfParams::Validate() const {
  if (!p_D_C.allFinite()) return "p_D_C = " + FormatVector(p_D_C) + " must be finite";
  if (!(theta_f_rad > 0.0 && theta_f_rad < std::numbers::pi)) {
    return "theta_f_rad = " + FormatNumber(theta_f_rad) + " must be in (0, pi)";
  }
  if (!(min_horizontal_distance_m > 0.0 && std::isfinite(min_horizontal_distance_m))) {
    return "min_horizontal_distance_m = " + FormatNumber(min_horizontal_distance_m) +
           " must be finite and > 0";
  }
  return {};
}

VisualLockingCbf::VisualLockingCbf(const VisualLockingCbfParams& params) : params_(params) {
  if (const std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("VisualLockingCbf: " + why);
  }
}

BarrierEvaluation VisualLockingCbf::Evaluate(const Eigen::Vector3d& p_D_W) const {
  // The base seen from the camera, in body axes (eq. body_camera: p_C^W = p_D^W - p_D^C).
  const Eigen::Vector3d d = p_D_W - params_.p_D_C;
  const double l = d.x() * d.x() + d.y() * d.y();  // l_D^W
  const double r = std::sqrt(l);
  const double dz = d.z();

  BarrierEvaluation out;
  // eq. (vcbf); atan2 equals atan(dz / r) for r > 0 and stays defined on the axis.
  out.h = std::atan2(dz, r) - std::numbers::pi / 2.0 + params_.theta_f_rad / 2.0;

  // eq. (hv_derivative), with the floors documented in VisualLockingCbfParams.
  const double r_floor = params_.min_horizontal_distance_m;
  const double rho2 = std::max(dz * dz + l, r_floor * r_floor);
  const double horizontal = -dz / (rho2 * std::max(r, r_floor));
  out.dh_dp = Eigen::Vector3d(horizontal * d.x(), horizontal * d.y(), r / rho2);
  return out;
}

}  // namespace cbfnav::core
