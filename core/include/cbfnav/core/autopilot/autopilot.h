#pragma once

#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "cbfnav/core/control/flight_controller.h"
#include "cbfnav/core/mission/mission.h"
#include "cbfnav/core/navigation/relative_navigator.h"

namespace cbfnav::core {

/// Where the drone stands on the base before it flies: its place on the base's pad, known to
/// the operator who put it there. A camera 0.1 m above the pad sees no whole marker, so without
/// it the take-off climbs blind and the wind carries the drone off the base before the markers
/// fit in the image (docs/deviations.md, "The start on the base").
struct StartOnBase {
  bool enabled = false;
  Eigen::Vector3d p_W_D_m = Eigen::Vector3d::Zero();  ///< the body's origin, resting, in W
  double yaw_rad = 0.0;                                ///< the body's heading in W
  double position_sigma_m = 0.05;                      ///< 1 sigma per axis
  double heading_sigma_rad = 0.087;                    ///< 1 sigma (5 degrees)

  std::string Validate() const;
};

struct AutopilotParams {
  MissionParams mission;
  FlightControllerParams flight = FlightControllerParams::Tuned();
  RelativeNavigatorParams navigation;
  /// The position loop (mission, safety filter, adaptive velocity tracker), Hz. 100 Hz: more
  /// than ten times the velocity loop's bandwidth (~4 rad/s), three steps per 30 Hz camera
  /// frame, and a 10 ms budget that even the slowest backend meets (docs/mission.md).
  double position_rate_hz = 100.0;
  /// The heading setpoint turns toward the mission's at most this fast, rad/s, so that the
  /// target stays in view while the drone yaws over it.
  double max_yaw_rate_radps = 30.0 * std::numbers::pi / 180.0;
  /// The mission sees the robots from the body frame with its attitude low-passed over this
  /// time, s (0: the instantaneous body frame, as the paper): the steady tilt into the wind
  /// counts, the attitude loop's fast tilting does not feed back into the barriers.
  double body_frame_time_constant_s = 1.0;
  /// Before the motors start the drone stands on the base this long, from its first IMU sample,
  /// while the navigator fuses zero velocity (a flight controller's alignment on the ground), s:
  /// the accelerometer's bias is learned before the first marker is seen.
  double ground_alignment_s = 2.0;
  /// If enabled and the base has not been seen when the alignment ends, the navigator starts
  /// the base's frame from this (RelativeNavigator::AssumeFrame): the take-off then centres on
  /// the dead-reckoned place it lifted off from until the camera sees the base, instead of
  /// climbing blind.
  StartOnBase start_on_base;

  std::string Validate() const;
};

/// What one Autopilot::Step() decided, for the rotors and for the log.
struct AutopilotOutput {
  Eigen::Vector4d rotor_speed_radps = Eigen::Vector4d::Zero();
  bool position_step = false;          ///< the position loop ran this step
  RobotFrame frame = RobotFrame::kBase;  ///< frame i of the velocity and attitude loops
  Eigen::Vector3d v_des_i = Eigen::Vector3d::Zero();  ///< eq. (des_vel), m/s
  VelocityCommand velocity;            ///< the adaptive tracker's last output
  AttitudeCommand attitude;            ///< this step's attitude output
  double yaw_setpoint_rad = 0.0;       ///< rate-limited heading in frame i
  /// Position steps whose filter time exceeded the position period (a backend too slow for the
  /// rate is reported, not hidden).
  int overruns = 0;
  /// The mixer's rotor speeds were not usable (non-finite, or its own zero-thrust answer to a
  /// non-finite request) and a safe airborne command was sent instead: this step, and so far.
  bool rotor_command_replaced = false;
  int rotor_command_replacements = 0;
};

/// The rotor speeds to send when the mixer's are not usable: the last usable ones, or, before any,
/// `hover_radps` (a level hover at the mass estimate). All motors off in the air is a fall.
Eigen::Vector4d SafeRotorSpeeds(const RotorCommand& mixed, const Eigen::Vector4d* last_radps,
                                const Eigen::Vector4d& hover_radps);

/// The drone's onboard software, as the paper's block diagram (Fig. 4) draws it: relative
/// navigation from the markers and the IMU, the switched-CBF mission and its safety filter, the
/// adaptive velocity tracker at the position rate, and the attitude PID and mixer at the IMU
/// rate (one FlightController, the stack the closed-loop tests fly). Middleware-free: a
/// simulator, a ROS 2 node or a MAVLink bridge feeds it IMU samples and pose measurements and
/// calls Step() at the attitude rate. No allocation per step, never throws.
class Autopilot {
 public:
  /// Throws std::invalid_argument when a part's params are invalid (FlightController's checks
  /// included) or `filter` is null.
  Autopilot(const AutopilotParams& params, std::unique_ptr<SafetyFilter> filter);

  void Reset();

  void OnImu(const ImuSample& imu);
  bool OnPose(const RelativePoseMeasurement& measurement) {
    return navigator_.AddPose(measurement);
  }

  /// Runs the position loop when it is due and the attitude loop always; dt_s is the time since
  /// the previous call.
  const AutopilotOutput& Step(double t_s, double dt_s) noexcept;

  const Mission& mission() const { return mission_; }
  const MissionCommand& mission_command() const { return mission_command_; }
  const RelativeNavigator& navigator() const { return navigator_; }
  const AdaptiveVelocityController& velocity_controller() const { return flight_.velocity(); }
  const AutopilotParams& params() const { return params_; }
  int overruns() const { return output_.overruns; }
  const AutopilotOutput& output() const { return output_; }
  int rotor_command_replacements() const { return output_.rotor_command_replacements; }

 private:
  void PositionStep(double t_s);
  void AssumeStartOnBase(const ImuSample& imu);

  AutopilotParams params_;
  RelativeNavigator navigator_;
  Mission mission_;
  FlightController flight_;
  AutopilotOutput output_;
  MissionCommand mission_command_;
  double position_period_s_;
  double next_position_s_ = 0.0;
  double last_position_s_ = 0.0;
  Eigen::Quaterniond q_N_Dbar_ = Eigen::Quaterniond::Identity();  // smoothed attitude
  Eigen::Vector4d last_rotor_speed_radps_ = Eigen::Vector4d::Zero();  // last usable mixer output
  bool has_last_rotor_speed_ = false;
  bool started_ = false;
  std::optional<double> first_imu_s_;  // the ground alignment ends ground_alignment_s after
  bool aligned_ = false;               // the first sample after the alignment has come
};

}  // namespace cbfnav::core
