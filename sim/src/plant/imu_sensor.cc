#include "cbfnav/sim/sensors/imu_sensor.h"

#include <stdexcept>

#include "cbfnav/core/common/param_check.h"

namespace cbfnav::sim {
std::string ImuParams::Validate() const {
  return core::ParamCheck()
      .InRange("rate_hz", rate_hz, 1.0, 100000.0)
      .NonNegative("velocity_noise_mps", velocity_noise_mps)
      .Finite("velocity_bias_mps", velocity_bias_mps)
      .NonNegative("attitude_noise_rad", attitude_noise_rad)
      .Finite("attitude_bias_rad", attitude_bias_rad)
      .NonNegative("gyro_noise_radps", gyro_noise_radps)
      .Finite("gyro_bias_radps", gyro_bias_radps)
      .message();
}

ImuSensor::ImuSensor(const ImuParams& params) : params_(params), clock_(params.rate_hz) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("ImuParams: " + why);
  }
  Reset();
}

void ImuSensor::Reset() {
  clock_.Reset();
  noise_.Reset(params_.seed);
}

std::optional<core::InertialState> ImuSensor::Poll(double t_s, const PlantState& truth) {
  if (!clock_.Due(t_s)) return std::nullopt;
  core::InertialState out;
  out.stamp_s = t_s;
  out.v_i = truth.v_W + params_.velocity_bias_mps + noise_.Draw(params_.velocity_noise_mps);
  const Eigen::Vector3d attitude_error =
      params_.attitude_bias_rad + noise_.Draw(params_.attitude_noise_rad);
  out.q_i_D = (truth.q_W_D * RotationFromVector(attitude_error)).normalized();
  out.omega_D = truth.omega_D + params_.gyro_bias_radps + noise_.Draw(params_.gyro_noise_radps);
  return out;
}

}  // namespace cbfnav::sim
