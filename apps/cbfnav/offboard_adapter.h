#pragma once

// The thin adapter between PX4's telemetry and setpoints (mavlink::px4) and the onboard step
// (core::Autopilot): PX4's local NED is the navigator's frame N and FRD is D, so the IMU input is
// the telemetry as it is; the autopilot's force in frame i (W or T) and heading become an
// attitude in NED and a normalized thrust.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "cbfnav/core/autopilot/autopilot.h"
#include "cbfnav/mavlink/messages.h"
#include "cbfnav/mavlink/px4.h"

namespace cbfnav::app {

/// PX4's IMU (HIGHRES_IMU), attitude (ATTITUDE_QUATERNION) and, when given, velocity and the
/// barometer's height above the boot point as the autopilot's IMU sample: frame N = NED, D = FRD,
/// so the values pass as they are.
core::ImuSample ToAutopilotImu(const mavlink::px4::ImuReading& imu, const Eigen::Quaterniond& q_N_D,
                               double stamp_s, const std::optional<Eigen::Vector3d>& v_N,
                               double v_N_sigma_mps,
                               const std::optional<double>& baro_height_m = std::nullopt,
                               double baro_sigma_m = 0.1);

/// The barometer's zero. PX4's pressure altitude is above sea level and the navigator's height is
/// above its first IMU sample, so the mean of the first `samples` readings (on the ground, during
/// the navigator's ground alignment) is taken as the boot altitude: averaged, because a single
/// reading's 0.1 m of noise would stay in every height as an offset the filter believes is zero.
class BarometerZero {
 public:
  /// Throws std::invalid_argument unless samples >= 1.
  explicit BarometerZero(int samples);

  /// The reading as a height above the boot point, m, up; none while the zero is being formed
  /// or for a non-finite reading.
  std::optional<double> HeightAboveBoot(double pressure_altitude_m);

  bool ready() const { return count_ >= samples_; }
  /// The boot altitude, m above sea level (the mean so far while forming).
  double boot_altitude_m() const { return boot_altitude_m_; }

 private:
  int samples_;
  int count_ = 0;
  double boot_altitude_m_ = 0.0;  // the running mean while forming
};

/// What the autopilot asks of the vehicle this position step.
struct AttitudeSetpoint {
  Eigen::Quaterniond q_N_des = Eigen::Quaterniond::Identity();  ///< R_N^des, N = NED
  double thrust_N = 0.0;     ///< collective thrust, N
  double normalized = 0.0;   ///< PX4's thrust in [0, 1] through the thrust model
};

/// The autopilot's output as an attitude setpoint: R_i^des = DesiredRotation(tau_p_i, psi) of
/// eq. (att_control)'s construction, R_N^des = R_N^i R_i^des with R_N^i = R_N^D (R_i^D)^T from
/// the navigator's latest state in i and N, thrust |tau_p| times the mission's thrust scale
/// (0 once landed).
AttitudeSetpoint SetpointFromAutopilot(const core::Autopilot& autopilot,
                                       const core::AutopilotOutput& output,
                                       const Eigen::Quaterniond& q_N_D,
                                       const mavlink::px4::ThrustModel& thrust_model);

/// A level, zero-thrust setpoint at heading `yaw_N_rad`: what is streamed before the autopilot
/// flies (PX4 needs setpoints before it enters OFFBOARD; zero thrust keeps a disarmed vehicle
/// down).
AttitudeSetpoint IdleSetpoint(double yaw_N_rad);

/// SET_ATTITUDE_TARGET for a setpoint: attitude and thrust, body rates ignored.
mavlink::SetAttitudeTarget ToSetAttitudeTarget(const AttitudeSetpoint& setpoint,
                                               double vehicle_time_s, std::uint8_t target_system,
                                               std::uint8_t target_component);

}  // namespace cbfnav::app
