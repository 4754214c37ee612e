#include "cbfnav/core/control/quad_x_mixer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include "cbfnav/config/param_check.h"

namespace cbfnav::core {
namespace {

double Span(const Eigen::Vector4d& u) { return u.maxCoeff() - u.minCoeff(); }

}  // namespace

Eigen::Matrix4d QuadXAllocation(double arm_m, double torque_per_thrust_m) {
  const double r = arm_m / std::sqrt(2.0);
  const double c = torque_per_thrust_m;
  // Columns: rotors 0..3 at (x, y) = (r, r), (-r, -r), (r, -r), (-r, r); spin CCW, CCW, CW, CW.
  // tau = p x (0, 0, -f) = (-y f, x f, 0), plus the drag reaction +-c f about Z_D.
  Eigen::Matrix4d A;
  A << 1.0, 1.0, 1.0, 1.0,  //
      -r, r, r, -r,         //
      r, -r, r, -r,         //
      c, c, -c, -c;
  return A;
}

std::string QuadXMixerParams::Validate() const {
  return config::ParamCheck()
      .Positive("arm_m", arm_m)
      .Positive("thrust_coefficient_N_per_radps2", thrust_coefficient_N_per_radps2)
      .Positive("torque_coefficient_Nm_per_radps2", torque_coefficient_Nm_per_radps2)
      .NonNegative("min_speed_radps", min_speed_radps)
      .Positive("max_speed_radps", max_speed_radps)
      .Require(min_speed_radps < max_speed_radps, "min_speed_radps < max_speed_radps")
      .message();
}

QuadXMixer::QuadXMixer(const QuadXMixerParams& params) : params_(params) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("QuadXMixerParams: " + why);
  }
  const double k_f = params.thrust_coefficient_N_per_radps2;
  allocation_ = QuadXAllocation(params.arm_m, params.torque_coefficient_Nm_per_radps2 / k_f);
  inverse_ = allocation_.inverse();
  f_min_ = k_f * params.min_speed_radps * params.min_speed_radps;
  f_max_ = k_f * params.max_speed_radps * params.max_speed_radps;
}

RotorCommand QuadXMixer::Mix(double thrust_N, const Eigen::Vector3d& torque_D) const noexcept {
  RotorCommand out;
  if (!std::isfinite(thrust_N) || !torque_D.allFinite()) {
    out.input_invalid = true;
    thrust_N = 0.0;
  }
  const Eigen::Vector3d torque = out.input_invalid ? Eigen::Vector3d::Zero() : torque_D;
  const double range = f_max_ - f_min_;
  Eigen::Vector4d roll_pitch = inverse_.col(1) * torque.x() + inverse_.col(2) * torque.y();
  const Eigen::Vector4d yaw = inverse_.col(3) * torque.z();

  // 1. Roll/pitch: scaled down only if their spread alone exceeds the rotor range.
  if (const double span = Span(roll_pitch); span > range) {
    roll_pitch *= range / span;
    out.saturated = true;
  }
  // 2. Thrust: shifted only as far as keeping roll/pitch needs. min(max()) rather than clamp:
  //    rounding may leave the bounds a hair out of order.
  const double collective_wanted = thrust_N / 4.0;  // inverse_.col(0) is 1/4 on every rotor
  const double collective = std::min(std::max(collective_wanted, f_min_ - roll_pitch.minCoeff()),
                                     f_max_ - roll_pitch.maxCoeff());
  out.saturated = out.saturated || collective != collective_wanted;
  // 3. Yaw: the largest fraction s in [0, 1] that keeps every rotor in range.
  double yaw_scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double base = collective + roll_pitch[i];
    if (yaw[i] > 0.0) yaw_scale = std::min(yaw_scale, (f_max_ - base) / yaw[i]);
    if (yaw[i] < 0.0) yaw_scale = std::min(yaw_scale, (f_min_ - base) / yaw[i]);
  }
  yaw_scale = std::max(yaw_scale, 0.0);
  out.saturated = out.saturated || yaw_scale < 1.0;
  const Eigen::Vector4d differential = roll_pitch + yaw_scale * yaw;

  const Eigen::Vector4d f = (differential.array() + collective).cwiseMax(f_min_).cwiseMin(f_max_);
  out.speed_radps = (f / params_.thrust_coefficient_N_per_radps2).cwiseSqrt();
  out.wrench = allocation_ * f;
  return out;
}

}  // namespace cbfnav::core
