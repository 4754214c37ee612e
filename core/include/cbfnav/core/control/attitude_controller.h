#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/core/control/vehicle_state.h"

namespace cbfnav::core {

/// What the tuned attitude gains are derived from: the inertia the controller assumes and the
/// closed loop asked of it, per body axis (roll, pitch, yaw).
struct AttitudeTuning {
  /// Principal inertia, kg m^2: the X500's nominal, as configs/plant/x500.yaml.
  Eigen::Vector3d inertia_kgm2{0.0217, 0.0217, 0.040};
  /// Closed-loop bandwidth w, rad/s: roll and pitch well above the velocity loop's, yaw slower.
  Eigen::Vector3d bandwidth_radps{15.0, 15.0, 5.0};
  double damping_ratio = 0.7;

  /// Empty when valid, otherwise the first field out of range, its value and the range.
  std::string Validate() const;
};

/// Gains of the attitude PID of eq. (att_control), diagonal, per body axis (roll, pitch, yaw).
struct AttitudeParams {
  Eigen::Vector3d K_p_Nm_per_rad{0.1, 0.1, 0.1};
  Eigen::Vector3d K_d_Nms_per_rad{0.03, 0.03, 0.03};
  Eigen::Vector3d K_i_Nm_per_rad_s{0.01, 0.01, 0.01};
  /// Anti-windup: the integral term's torque K_i int(e_R) is kept within this per axis, N m.
  Eigen::Vector3d max_integral_torque_Nm{0.3, 0.3, 0.1};
  /// The integral runs only while ||e_R|| <= this (||e_R|| <= 1 always, so 1 means always, as
  /// in the paper): a large transient (a tilted start, a heading change) winds it up and leaves
  /// a slow tail; steady offsets (CoM, motor mismatch) live well inside the band.
  double integral_band = 1.0;
  /// Torque command limit per axis, N m (the mixer desaturates what remains).
  Eigen::Vector3d max_torque_Nm{4.0, 4.0, 1.0};
  /// Steps longer than this (s) are treated as invalid input.
  double max_dt_s = 0.1;

  /// The paper's gains (K_p 0.1, K_d 0.03, K_i 0.01). In N m they give the X500
  /// (J_xx = 0.0217 kg m^2) an attitude bandwidth of sqrt(0.1 / 0.0217) = 2.1 rad/s at a damping
  /// ratio of 0.32: slower than the velocity loop it serves (see docs/deviations.md).
  static AttitudeParams Paper();
  /// The gains that give inertia J the bandwidth w and damping ratio zeta of `tuning`:
  /// K_p = J w^2, K_d = 2 zeta w J, K_i = K_p w / 10, integrating within 0.05 (3 deg). The
  /// default tuning (the X500: roll/pitch 15 rad/s, yaw 5 rad/s, zeta 0.7) is what cbfnav flies.
  /// Throws std::invalid_argument when tuning.Validate() fails.
  static AttitudeParams Tuned(const AttitudeTuning& tuning = AttitudeTuning{});

  /// Empty when valid, otherwise the first field out of range, its value and the range.
  std::string Validate() const;
};

/// One attitude step's input, frame i in {W, T} (z-down, level).
struct AttitudeInput {
  Eigen::Quaterniond q_i_D = Eigen::Quaterniond::Identity();  ///< measured attitude R_i^D
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();         ///< measured body rate, rad/s
  Eigen::Vector3d tau_p_i = Eigen::Vector3d::Zero();  ///< force of eq. (pos_control), N
  /// Desired heading psi: the paper's X' = [cos psi, sin psi, 0] in i (the paper fixes psi = 0).
  double yaw_des_rad = 0.0;
  /// Desired body rate in the desired body frame, rad/s (feed-forward; zero when not known).
  Eigen::Vector3d omega_des_D = Eigen::Vector3d::Zero();
  double dt_s = 0.0;  ///< time since the previous step, s
};

/// The attitude input for a measured state and the velocity loop's force, all in frame i.
AttitudeInput MakeAttitudeInput(const InertialState& state_i, const Eigen::Vector3d& tau_p_i,
                                double yaw_des_rad, double dt_s);

/// One step's input of the attitude-setpoint entry: the attitude and thrust to fly are given
/// (a flight controller's offboard attitude setpoint: MAVLink's SET_ATTITUDE_TARGET), instead of
/// the force they would be derived from.
struct AttitudeSetpointInput {
  Eigen::Quaterniond q_i_D = Eigen::Quaterniond::Identity();    ///< measured attitude R_i^D
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();           ///< measured body rate, rad/s
  Eigen::Quaterniond q_i_des = Eigen::Quaterniond::Identity();  ///< attitude to fly, R_i^des
  double thrust_N = 0.0;  ///< collective thrust along -Z_D, N (applied as given, >= 0)
  /// Desired body rate in the desired body frame, rad/s (feed-forward; zero when not known).
  Eigen::Vector3d omega_des_D = Eigen::Vector3d::Zero();
  double dt_s = 0.0;  ///< time since the previous step, s
};

/// One attitude step's output.
struct AttitudeCommand {
  double thrust_N = 0.0;  ///< collective thrust along -Z_D: tau_p projected on the current axis
  Eigen::Vector3d torque_D = Eigen::Vector3d::Zero();  ///< body torque tau_q, N m
  Eigen::Quaterniond q_i_des = Eigen::Quaterniond::Identity();  ///< R_i^des
  Eigen::Vector3d e_R = Eigen::Vector3d::Zero();      ///< SO(3) attitude error, rad (~ angle)
  Eigen::Vector3d e_omega = Eigen::Vector3d::Zero();  ///< rate error, rad/s
  bool input_invalid = false;  ///< a non-finite input or a bad dt (see AttitudeController)
};

/// The attitude PID of eq. (att_control) on the SO(3) error, with the errors signed as in Lee et
/// al. (2010): e_R = 1/2 (R_des^T R - R^T R_des)^v, e_omega = omega - R^T R_des omega_des,
///   tau_q = -K_p e_R - K_d e_omega - K_i int(e_R) dt.
/// The paper's epsilon = 1/2 (R^T R_des - R_des^T R)^v is -e_R and its epsilon_dot is -e_omega,
/// so with its printed "-K_p epsilon - K_d epsilon_dot" the loop would push away from R_des: we
/// keep the paper's gains and errors with the stabilizing sign (docs/deviations.md).
/// Step() does not allocate and never throws. On a non-finite attitude or rate it returns zero
/// torque and the last valid thrust; on a non-finite tau_p it keeps the last valid R_des and
/// thrust; on a bad dt it does not integrate. Each case sets input_invalid.
class AttitudeController {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  /// No default: the gains flown are named (Paper() or Tuned(); see AdaptiveVelocityParams).
  explicit AttitudeController(const AttitudeParams& params);

  AttitudeCommand Step(const AttitudeInput& input) noexcept;

  /// The attitude-setpoint entry: the same PID of eq. (att_control) on the SO(3) error to a given
  /// R_des, with the given thrust passed through (as PX4's attitude controller does with an
  /// offboard attitude setpoint). On a non-finite attitude or rate: zero torque and the last
  /// valid thrust; on a setpoint quaternion that is not finite or not near unit length, or a
  /// thrust that is not finite or negative: the last valid R_des and thrust. Each sets
  /// input_invalid. Shares the integral and the remembered setpoint with Step().
  AttitudeCommand StepSetpoint(const AttitudeSetpointInput& input) noexcept;

  /// Clears the integral and the remembered R_des and thrust.
  void Reset();

  const Eigen::Vector3d& integral_rad_s() const { return integral_; }
  const AttitudeParams& params() const { return params_; }

 private:
  // False (and `out` set to zero torque with the last valid thrust and R_des) for an attitude
  // or rate that cannot be flown on.
  bool UsableState(const Eigen::Quaterniond& q_i_D, const Eigen::Vector3d& omega_D,
                   AttitudeCommand* out) const;
  // The PID toward last_R_des_ from a valid attitude R and rate; fills e_R, e_omega, torque_D,
  // thrust_N and q_i_des of `out`.
  void Track(const Eigen::Matrix3d& R, const Eigen::Vector3d& omega_D,
             const Eigen::Vector3d& omega_des, double dt_s, bool dt_valid, AttitudeCommand* out);

  AttitudeParams params_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d last_R_des_ = Eigen::Matrix3d::Identity();
  double last_thrust_N_ = 0.0;
  double heading_yaw_rad_ = 0.0;
  double heading_cos_ = 1.0;
  double heading_sin_ = 0.0;
};

/// The desired rotation R_i^des = [X Y Z] of section con_arc: Z = -tau/||tau|| (the body's
/// down axis opposes the force), Y = Z x X' / ||Z x X'||, X = Y x Z, X' = [cos psi, sin psi, 0].
/// A force with no upward part is treated as straight up; when Z is parallel to X' (a horizontal
/// force along the heading) Y' = [-sin psi, cos psi, 0] fixes the heading instead.
Eigen::Matrix3d DesiredRotation(const Eigen::Vector3d& tau_p_i, double yaw_des_rad);

/// The same with X' given as cos(psi), sin(psi).
Eigen::Matrix3d DesiredRotationForHeading(const Eigen::Vector3d& tau_p_i, double cos_yaw,
                                          double sin_yaw);

/// e_R = 1/2 (R_des^T R - R^T R_des)^v; ||e_R|| = sin(angle between R and R_des).
Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R_i_D, const Eigen::Matrix3d& R_i_des);

/// The vee map of a 3x3 matrix's skew part: [S]_x -> s.
Eigen::Vector3d Vee(const Eigen::Matrix3d& skew);

}  // namespace cbfnav::core
