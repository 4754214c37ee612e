#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/core/control/adaptive_velocity_controller.h"
#include "cbfnav/core/control/attitude_controller.h"
#include "cbfnav/core/control/quad_x_mixer.h"
#include "cbfnav/mavlink/codec.h"
#include "cbfnav/mavlink/px4.h"
#include "cbfnav/sim/mission/mission_simulation.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/imu_sensor.h"
#include "cbfnav/sim/wind/dryden_wind.h"
#include "px4_link_config.h"

namespace cbfnav::app {

/// What the simulated flight controller is doing.
enum class VehicleMode { kHold, kOffboard, kLand };
const char* ToString(VehicleMode mode);

/// A failsafe or mode event, for the log and truth.json.
struct VehicleEvent {
  double t_s = 0.0;
  std::string what;
  double setpoint_age_s = 0.0;  ///< time since the last setpoint then, s (capped at 1e6)
};

/// The simulator as a PX4-like vehicle: the plant, wind and IMU, and a flight controller that
/// flies offboard attitude setpoints (SET_ATTITUDE_TARGET through the attitude controller's
/// setpoint entry and the mixer), answers DO_SET_MODE and ARM_DISARM with COMMAND_ACK, publishes
/// PX4's telemetry, and keeps PX4's offboard failsafe: setpoints older than COM_OF_LOSS_T while
/// in OFFBOARD -> hold position (AUTO.LOITER), after hold_before_land_s -> AUTO.LAND, landed ->
/// disarm. Its own position hold knows the true state (PX4's estimator would). No I/O: the sitl
/// command moves the messages.
class SitlVehicle {
 public:
  /// Throws std::invalid_argument for an invalid scenario or config.
  SitlVehicle(const sim::MissionScenario& scenario, const Px4LinkConfig& config);

  /// Handles one received frame; replies (COMMAND_ACK) are appended to `replies`.
  void Receive(const mavlink::Decoded& frame, std::vector<mavlink::Message>* replies);

  /// Advances one plant step; the telemetry due is appended to `telemetry`.
  void Step(std::vector<mavlink::Message>* telemetry);

  double time_s() const { return plant_.time_s(); }
  double dt_s() const { return plant_.dt_s(); }
  const sim::PlantState& truth() const { return plant_.state(); }
  const sim::QuadrotorPlant& plant() const { return plant_; }
  const sim::World& world() const { return world_; }
  const mavlink::px4::WorldInNed& ned() const { return ned_; }
  VehicleMode mode() const { return mode_; }
  bool armed() const { return armed_; }
  bool failsafe() const { return failsafe_; }
  /// Time since the last valid attitude setpoint, s (infinite before the first).
  double setpoint_age_s() const;
  /// Disarmed for `settle_s` after having been armed (on the ground: the vehicle disarms only
  /// there, unless forced).
  bool FlightOver(double settle_s) const;
  /// The landing's touchdown: the first contact after the vehicle flew (more than 0.25 m above
  /// its start), as `cbfnav fly` reports the first contact of its landing.
  const std::optional<sim::Touchdown>& landing_touchdown() const { return landing_touchdown_; }
  /// What the feet stood on when the vehicle disarmed.
  sim::Surface disarmed_on() const { return disarmed_on_; }
  const std::vector<VehicleEvent>& events() const { return events_; }
  /// Arrival times of the setpoints, vehicle clock, s.
  const std::vector<double>& setpoint_times_s() const { return setpoint_times_; }
  long setpoints_received() const { return static_cast<long>(setpoint_times_.size()); }
  long commands_received() const { return commands_; }
  long invalid_setpoints() const { return invalid_setpoints_; }
  std::uint32_t custom_mode() const;

 private:
  mavlink::CommandAck Command(const mavlink::CommandLong& command);
  void SetMode(VehicleMode mode, bool failsafe, const std::string& why);
  Eigen::Vector4d Control();
  Eigen::Vector4d HoldOrLand(const core::InertialState& imu_W);
  void Publish(std::vector<mavlink::Message>* telemetry);
  bool OnGround() const;
  void Disarm(const std::string& why);

  Px4LinkConfig config_;
  sim::World world_;
  sim::QuadrotorPlant plant_;
  sim::DrydenWind wind_;
  sim::ImuSensor imu_;
  core::AttitudeController attitude_;
  core::QuadXMixer mixer_;
  mavlink::px4::WorldInNed ned_;
  double mass_kg_ = 2.0;  // the vehicle's belief (PX4's hover thrust)
  std::optional<core::ImuSample> imu_sample_;  // the IMU's latest, as published
  std::optional<double> unsent_baro_m_;  // the barometer's newest reading not yet published
  std::optional<core::InertialState> imu_W_;   // what the vehicle's own loops fly on, in W
  // The offboard setpoint, in W.
  std::optional<Eigen::Quaterniond> q_W_des_;
  double setpoint_thrust_N_ = 0.0;
  double last_setpoint_s_ = -1e9;
  std::vector<double> setpoint_times_;
  long commands_ = 0;
  long invalid_setpoints_ = 0;
  VehicleMode mode_ = VehicleMode::kHold;
  bool armed_ = false;
  bool was_armed_ = false;
  bool failsafe_ = false;
  double mode_since_s_ = 0.0;
  double disarmed_since_s_ = 0.0;
  sim::Surface disarmed_on_ = sim::Surface::kNone;
  double start_z_W_ = 0.0;
  bool flew_ = false;
  int touchdowns_seen_ = 0;
  std::optional<sim::Touchdown> landing_touchdown_;
  double still_since_s_ = -1.0;
  Eigen::Vector3d hold_p_W_ = Eigen::Vector3d::Zero();
  double hold_yaw_rad_ = 0.0;
  Eigen::Vector3d velocity_integral_ = Eigen::Vector3d::Zero();
  double next_position_loop_s_ = 0.0;
  Eigen::Vector3d hold_tau_W_ = Eigen::Vector3d::Zero();
  std::vector<VehicleEvent> events_;
  // Publication schedule (vehicle clock).
  double next_attitude_s_ = 0.0, next_imu_s_ = 0.0, next_position_s_ = 0.0;
  double next_heartbeat_s_ = 0.0;
};

}  // namespace cbfnav::app
