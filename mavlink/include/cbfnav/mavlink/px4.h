#pragma once

// PX4's side of the boundary: the MAVLink enums of the offboard protocol, PX4's custom modes,
// and every frame and unit conversion between PX4 (local NED, body FRD, normalized thrust) and
// cbfnav (N, W, T, D; newtons), one function each (docs/hardware.md, "Frames").

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/mavlink/messages.h"

namespace cbfnav::mavlink::px4 {

// MAVLink enum values (minimal.xml, common.xml) the offboard protocol uses.
inline constexpr std::uint8_t kTypeQuadrotor = 2;            ///< MAV_TYPE_QUADROTOR
inline constexpr std::uint8_t kTypeOnboardController = 18;   ///< MAV_TYPE_ONBOARD_CONTROLLER
inline constexpr std::uint8_t kAutopilotPx4 = 12;            ///< MAV_AUTOPILOT_PX4
inline constexpr std::uint8_t kAutopilotInvalid = 8;         ///< MAV_AUTOPILOT_INVALID
inline constexpr std::uint8_t kModeFlagCustomModeEnabled = 1;
inline constexpr std::uint8_t kModeFlagSafetyArmed = 128;
inline constexpr std::uint8_t kStateStandby = 3;             ///< MAV_STATE_STANDBY
inline constexpr std::uint8_t kStateActive = 4;              ///< MAV_STATE_ACTIVE
inline constexpr std::uint8_t kStateCritical = 5;            ///< MAV_STATE_CRITICAL (failsafe)
inline constexpr std::uint8_t kComponentAutopilot = 1;       ///< MAV_COMP_ID_AUTOPILOT1
inline constexpr std::uint8_t kComponentOnboardComputer = 191;  ///< MAV_COMP_ID_ONBOARD_COMPUTER
inline constexpr std::uint16_t kCmdDoSetMode = 176;          ///< MAV_CMD_DO_SET_MODE
inline constexpr std::uint16_t kCmdComponentArmDisarm = 400;  ///< MAV_CMD_COMPONENT_ARM_DISARM
inline constexpr std::uint8_t kResultAccepted = 0;           ///< MAV_RESULT_ACCEPTED
inline constexpr std::uint8_t kResultTemporarilyRejected = 1;
inline constexpr std::uint8_t kResultDenied = 2;
inline constexpr std::uint8_t kResultUnsupported = 3;
/// ATTITUDE_TARGET_TYPEMASK: ignore the three body rates (we send attitude and thrust).
inline constexpr std::uint8_t kIgnoreBodyRates = 1 | 2 | 4;

/// PX4's main modes (px4_custom_mode.h); the custom_mode of HEARTBEAT and of DO_SET_MODE's
/// param2/param3 carries main << 16 | sub << 24.
enum class MainMode : std::uint8_t {
  kManual = 1, kAltitude = 2, kPosition = 3, kAuto = 4, kAcro = 5, kOffboard = 6, kStabilized = 7,
};
/// PX4's sub modes of AUTO.
enum class AutoSubMode : std::uint8_t {
  kNone = 0, kReady = 1, kTakeoff = 2, kLoiter = 3, kMission = 4, kRtl = 5, kLand = 6,
};

std::uint32_t CustomMode(MainMode main, AutoSubMode sub = AutoSubMode::kNone);
std::uint8_t MainModeOf(std::uint32_t custom_mode);
std::uint8_t SubModeOf(std::uint32_t custom_mode);
/// "OFFBOARD", "AUTO.LOITER", "AUTO.LAND", "POSCTL", ... ("mode 9.0" for others).
std::string ModeName(std::uint32_t custom_mode);

/// COMMAND_LONG MAV_CMD_DO_SET_MODE with PX4's custom mode: param1 = MAV_MODE_FLAG_CUSTOM_MODE_
/// ENABLED, param2 = main mode, param3 = sub mode.
CommandLong SetModeCommand(std::uint8_t target_system, std::uint8_t target_component,
                           MainMode main, AutoSubMode sub = AutoSubMode::kNone);
/// COMMAND_LONG MAV_CMD_COMPONENT_ARM_DISARM: param1 = 1 arm, 0 disarm.
CommandLong ArmCommand(std::uint8_t target_system, std::uint8_t target_component, bool arm);

// ---- Frames ---------------------------------------------------------------------------------
// PX4's local frame is NED: x north, y east, z down, origin where its estimator started. Its
// body frame is FRD. cbfnav's frames are all z-down too, and D is FRD, so no axis flips: the only
// difference is the heading. NED's x axis points north, cbfnav's W points along the base robot
// and T along the target robot. The onboard app uses PX4's NED as the navigator's frame N (level,
// z-down, any heading) and finds R_W^N and R_T^N from the markers; only the vehicle simulator
// knows where W lies in NED.

/// The IMU-like state the autopilot reads, from PX4's telemetry: q_N_D = ATTITUDE_QUATERNION's
/// (q1, q2, q3, q4) = (w, x, y, z) of FRD in NED, omega_D = its (rollspeed, pitchspeed, yawspeed),
/// v_N = LOCAL_POSITION_NED's (vx, vy, vz), all in N = NED and D = FRD as they are.
struct InertialSample {
  double stamp_s = 0.0;
  Eigen::Quaterniond q_N_D = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();
};
InertialSample InertialFromPx4(const AttitudeQuaternion& attitude, const Eigen::Vector3d& v_ned_mps,
                               double stamp_s);

/// LOCAL_POSITION_NED's velocity, m/s, in N = NED.
Eigen::Vector3d VelocityFromPx4(const LocalPositionNed& position);

/// HIGHRES_IMU_UPDATED_FLAGS's bit for pressure_alt.
inline constexpr std::uint16_t kHighresImuUpdatedPressureAlt = 2048;

/// HIGHRES_IMU's specific force (m/s^2) and rate (rad/s), both in D = FRD, and its pressure
/// altitude (m, up; PX4's barometric altitude above sea level) when this message updates it.
struct ImuReading {
  Eigen::Vector3d specific_force_D = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();
  std::optional<double> pressure_altitude_m;
};
ImuReading ImuFromPx4(const HighresImu& imu);

/// The velocity change over dt_s from a specific force f_D at attitude R_N^D: v' = R_N^D f_D + g_N
/// with g_N = [0, 0, +9.81] (z-down); an accelerometer at rest reads f_D = R_D^N [0, 0, -9.81].
Eigen::Vector3d VelocityIncrement(const Eigen::Quaterniond& q_N_D,
                                  const Eigen::Vector3d& specific_force_D, double dt_s);

/// SET_ATTITUDE_TARGET's attitude: q_N_des = (q[0], q[1], q[2], q[3]) = (w, x, y, z), normalized;
/// nullopt when not finite or far from unit length (a receiver must not fly it).
std::optional<Eigen::Quaterniond> AttitudeSetpointFromPx4(const SetAttitudeTarget& setpoint);

/// Where cbfnav's base frame W lies in PX4's local NED (the vehicle simulator's knowledge):
/// R_NED^W = a yaw by heading_W_rad (W's x axis seen from north, toward east), origin p_NED^W.
struct WorldInNed {
  double heading_W_rad = 0.0;
  Eigen::Vector3d p_NED_W = Eigen::Vector3d::Zero();

  Eigen::Matrix3d R_NED_W() const;
  /// p_NED = R_NED^W p_W + p_NED^W.
  Eigen::Vector3d PositionToNed(const Eigen::Vector3d& p_W) const;
  /// v_NED = R_NED^W v_W (any free vector).
  Eigen::Vector3d VectorToNed(const Eigen::Vector3d& v_W) const;
  /// R_NED^D = R_NED^W R_W^D.
  Eigen::Quaterniond AttitudeToNed(const Eigen::Quaterniond& q_W_D) const;
  /// R_W^D = (R_NED^W)^T R_NED^D.
  Eigen::Quaterniond AttitudeFromNed(const Eigen::Quaterniond& q_NED_D) const;
};

// ---- Thrust ---------------------------------------------------------------------------------

/// How PX4's normalized collective thrust u in [0, 1] maps to newtons:
///   F(u) = F_max ((1 - k) u + k u^2),
/// k the curve factor (PX4's THR_MDL_FAC when the vehicle does not linearize its motors; 0 when
/// it does, F = u F_max). Give F_max, or the hover thrust u_h of a vehicle of mass m, from which
/// F_max = m g / ((1 - k) u_h + k u_h^2) (docs/hardware.md, "Thrust").
struct ThrustModel {
  double max_thrust_N = 34.194;  ///< 4 x 8.5486 N: the X500's rotors at 1000 rad/s
  double curve_factor = 0.0;

  static ThrustModel FromHoverThrust(double hover_thrust, double mass_kg, double curve_factor);
  /// Empty when valid, otherwise the field, its value and the range.
  std::string Validate() const;
};

/// F(u) for u clamped to [0, 1], N.
double ThrustToNewtons(double normalized, const ThrustModel& model);
/// The u in [0, 1] with F(u) = thrust_N (clamped to the model's range); 0 for a non-finite input.
double NewtonsToThrust(double thrust_N, const ThrustModel& model);

}  // namespace cbfnav::mavlink::px4
