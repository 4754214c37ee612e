#include "cbfnav/mavlink/px4.h"

#include <algorithm>
#include <cmath>

namespace cbfnav::mavlink::px4 {
namespace {

constexpr double kGravity_mps2 = 9.81;  // as core::kGravity_mps2

}  // namespace

std::uint32_t CustomMode(MainMode main, AutoSubMode sub) {
  return (std::uint32_t{static_cast<std::uint8_t>(main)} << 16) |
         (std::uint32_t{static_cast<std::uint8_t>(sub)} << 24);
}

std::uint8_t MainModeOf(std::uint32_t custom_mode) {
  return static_cast<std::uint8_t>((custom_mode >> 16) & 0xFF);
}

std::uint8_t SubModeOf(std::uint32_t custom_mode) {
  return static_cast<std::uint8_t>((custom_mode >> 24) & 0xFF);
}

std::string ModeName(std::uint32_t custom_mode) {
  const std::uint8_t main = MainModeOf(custom_mode);
  const std::uint8_t sub = SubModeOf(custom_mode);
  switch (static_cast<MainMode>(main)) {
    case MainMode::kManual: return "MANUAL";
    case MainMode::kAltitude: return "ALTCTL";
    case MainMode::kPosition: return "POSCTL";
    case MainMode::kAcro: return "ACRO";
    case MainMode::kOffboard: return "OFFBOARD";
    case MainMode::kStabilized: return "STABILIZED";
    case MainMode::kAuto:
      switch (static_cast<AutoSubMode>(sub)) {
        case AutoSubMode::kReady: return "AUTO.READY";
        case AutoSubMode::kTakeoff: return "AUTO.TAKEOFF";
        case AutoSubMode::kLoiter: return "AUTO.LOITER";
        case AutoSubMode::kMission: return "AUTO.MISSION";
        case AutoSubMode::kRtl: return "AUTO.RTL";
        case AutoSubMode::kLand: return "AUTO.LAND";
        default: break;
      }
      break;
    default: break;
  }
  return "mode " + std::to_string(main) + "." + std::to_string(sub);
}

CommandLong SetModeCommand(std::uint8_t target_system, std::uint8_t target_component,
                           MainMode main, AutoSubMode sub) {
  CommandLong command;
  command.command = kCmdDoSetMode;
  command.target_system = target_system;
  command.target_component = target_component;
  command.param[0] = kModeFlagCustomModeEnabled;
  command.param[1] = static_cast<float>(static_cast<std::uint8_t>(main));
  command.param[2] = static_cast<float>(static_cast<std::uint8_t>(sub));
  return command;
}

CommandLong ArmCommand(std::uint8_t target_system, std::uint8_t target_component, bool arm) {
  CommandLong command;
  command.command = kCmdComponentArmDisarm;
  command.target_system = target_system;
  command.target_component = target_component;
  command.param[0] = arm ? 1.0f : 0.0f;
  return command;
}

InertialSample InertialFromPx4(const AttitudeQuaternion& a, const Eigen::Vector3d& v_ned_mps,
                               double stamp_s) {
  InertialSample sample;
  sample.stamp_s = stamp_s;
  sample.q_N_D = Eigen::Quaterniond(a.q1, a.q2, a.q3, a.q4);
  sample.omega_D = Eigen::Vector3d(a.rollspeed, a.pitchspeed, a.yawspeed);
  sample.v_N = v_ned_mps;
  return sample;
}

Eigen::Vector3d VelocityFromPx4(const LocalPositionNed& p) { return {p.vx, p.vy, p.vz}; }

ImuReading ImuFromPx4(const HighresImu& imu) {
  ImuReading reading{Eigen::Vector3d(imu.xacc, imu.yacc, imu.zacc),
                     Eigen::Vector3d(imu.xgyro, imu.ygyro, imu.zgyro), std::nullopt};
  // Only a fresh reading: PX4 repeats the last value in messages between barometer samples.
  if ((imu.fields_updated & kHighresImuUpdatedPressureAlt) != 0 &&
      std::isfinite(imu.pressure_alt)) {
    reading.pressure_altitude_m = imu.pressure_alt;
  }
  return reading;
}

Eigen::Vector3d VelocityIncrement(const Eigen::Quaterniond& q_N_D,
                                  const Eigen::Vector3d& specific_force_D, double dt_s) {
  return dt_s * (q_N_D * specific_force_D + Eigen::Vector3d(0.0, 0.0, kGravity_mps2));
}

std::optional<Eigen::Quaterniond> AttitudeSetpointFromPx4(const SetAttitudeTarget& s) {
  const Eigen::Quaterniond q(s.q[0], s.q[1], s.q[2], s.q[3]);
  const double n2 = q.coeffs().squaredNorm();
  if (!q.coeffs().allFinite() || n2 < 0.25 || n2 > 4.0) return std::nullopt;
  return q.normalized();
}

Eigen::Matrix3d WorldInNed::R_NED_W() const {
  return Eigen::AngleAxisd(heading_W_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Vector3d WorldInNed::PositionToNed(const Eigen::Vector3d& p_W) const {
  return R_NED_W() * p_W + p_NED_W;
}

Eigen::Vector3d WorldInNed::VectorToNed(const Eigen::Vector3d& v_W) const {
  return R_NED_W() * v_W;
}

Eigen::Quaterniond WorldInNed::AttitudeToNed(const Eigen::Quaterniond& q_W_D) const {
  return Eigen::Quaterniond(R_NED_W()) * q_W_D;
}

Eigen::Quaterniond WorldInNed::AttitudeFromNed(const Eigen::Quaterniond& q_NED_D) const {
  return Eigen::Quaterniond(R_NED_W()).conjugate() * q_NED_D;
}

ThrustModel ThrustModel::FromHoverThrust(double hover_thrust, double mass_kg,
                                         double curve_factor) {
  ThrustModel model;
  model.curve_factor = curve_factor;
  const double relative = (1.0 - curve_factor) * hover_thrust + curve_factor * hover_thrust *
                                                                    hover_thrust;
  model.max_thrust_N = relative > 0.0 ? mass_kg * kGravity_mps2 / relative : 0.0;
  return model;
}

std::string ThrustModel::Validate() const {
  if (!(std::isfinite(max_thrust_N) && max_thrust_N > 0.0 && max_thrust_N <= 1e4)) {
    return "max_thrust_N = " + std::to_string(max_thrust_N) + ": expected a number in (0, 10000]";
  }
  if (!(std::isfinite(curve_factor) && curve_factor >= 0.0 && curve_factor <= 1.0)) {
    return "curve_factor = " + std::to_string(curve_factor) + ": expected a number in [0, 1]";
  }
  return {};
}

double ThrustToNewtons(double normalized, const ThrustModel& m) {
  const double u = std::isfinite(normalized) ? std::clamp(normalized, 0.0, 1.0) : 0.0;
  return m.max_thrust_N * ((1.0 - m.curve_factor) * u + m.curve_factor * u * u);
}

double NewtonsToThrust(double thrust_N, const ThrustModel& m) {
  if (!std::isfinite(thrust_N) || thrust_N <= 0.0) return 0.0;
  const double relative = std::min(thrust_N / m.max_thrust_N, 1.0);
  const double k = m.curve_factor;
  if (k < 1e-9) return relative;
  // k u^2 + (1 - k) u - relative = 0, the root in [0, 1].
  const double b = 1.0 - k;
  const double u = (-b + std::sqrt(b * b + 4.0 * k * relative)) / (2.0 * k);
  return std::clamp(u, 0.0, 1.0);
}

}  // namespace cbfnav::mavlink::px4
