#include "offboard_adapter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cbfnav/core/control/attitude_controller.h"

namespace cbfnav::app {

core::ImuSample ToAutopilotImu(const mavlink::px4::ImuReading& imu, const Eigen::Quaterniond& q_N_D,
                               double stamp_s, const std::optional<Eigen::Vector3d>& v_N,
                               double v_N_sigma_mps, const std::optional<double>& baro_height_m,
                               double baro_sigma_m) {
  core::ImuSample sample;
  sample.stamp_s = stamp_s;
  sample.specific_force_D = imu.specific_force_D;
  sample.omega_D = imu.omega_D;
  sample.q_N_D = q_N_D;
  sample.v_N = v_N;
  sample.v_N_sigma_mps = v_N_sigma_mps;
  sample.baro_altitude_m = baro_height_m;
  sample.baro_sigma_m = baro_sigma_m;
  return sample;
}

BarometerZero::BarometerZero(int samples) : samples_(samples) {
  if (samples < 1) {
    throw std::invalid_argument("BarometerZero: samples = " + std::to_string(samples) +
                                ", expected >= 1");
  }
}

std::optional<double> BarometerZero::HeightAboveBoot(double pressure_altitude_m) {
  if (!std::isfinite(pressure_altitude_m)) return std::nullopt;
  if (!ready()) {
    ++count_;
    boot_altitude_m_ += (pressure_altitude_m - boot_altitude_m_) / count_;
    return std::nullopt;
  }
  return pressure_altitude_m - boot_altitude_m_;
}

AttitudeSetpoint SetpointFromAutopilot(const core::Autopilot& autopilot,
                                       const core::AutopilotOutput& output,
                                       const Eigen::Quaterniond& q_N_D,
                                       const mavlink::px4::ThrustModel& thrust_model) {
  const core::InertialState state_i = autopilot.navigator().StateIn(output.frame);
  const Eigen::Matrix3d R_N_i = q_N_D.normalized().toRotationMatrix() * state_i.R_i_D().transpose();
  const Eigen::Matrix3d R_i_des =
      core::DesiredRotation(output.velocity.tau_p_i, output.yaw_setpoint_rad);
  AttitudeSetpoint s;
  s.q_N_des = Eigen::Quaterniond(R_N_i * R_i_des).normalized();
  const core::MissionCommand& command = autopilot.mission_command();
  const double scale = command.phase == core::MissionPhase::kLanded
                           ? 0.0
                           : std::clamp(command.thrust_scale, 0.0, 1.0);
  const double thrust = scale * output.velocity.tau_p_i.norm();
  s.thrust_N = std::isfinite(thrust) ? thrust : 0.0;
  if (!s.q_N_des.coeffs().allFinite()) {
    s = IdleSetpoint(0.0);  // never a non-finite setpoint to the vehicle
  }
  s.normalized = mavlink::px4::NewtonsToThrust(s.thrust_N, thrust_model);
  return s;
}

AttitudeSetpoint IdleSetpoint(double yaw_N_rad) {
  AttitudeSetpoint s;
  s.q_N_des = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_N_rad, Eigen::Vector3d::UnitZ()));
  return s;
}

mavlink::SetAttitudeTarget ToSetAttitudeTarget(const AttitudeSetpoint& s, double vehicle_time_s,
                                               std::uint8_t target_system,
                                               std::uint8_t target_component) {
  mavlink::SetAttitudeTarget m;
  m.time_boot_ms = static_cast<std::uint32_t>(std::llround(std::max(vehicle_time_s, 0.0) * 1e3));
  m.q = {static_cast<float>(s.q_N_des.w()), static_cast<float>(s.q_N_des.x()),
         static_cast<float>(s.q_N_des.y()), static_cast<float>(s.q_N_des.z())};
  m.thrust = static_cast<float>(s.normalized);
  m.type_mask = mavlink::px4::kIgnoreBodyRates;
  m.target_system = target_system;
  m.target_component = target_component;
  return m;
}

}  // namespace cbfnav::app
